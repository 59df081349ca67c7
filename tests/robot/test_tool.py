"""The tool on the flange (weld_robot.robot.tool): the TCP is the model frame composed with its
offset, and the payload's gravity torque is the virtual work of its weight (finite differences of
its centre of mass's position, computed here from the kinematics alone)."""
import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from weld_robot.robot.dynamics import arm_dynamics
from weld_robot.robot.tool import Tool
from weld_robot.scenario.schema import DriveDefaults, DriveSpec

from conftest import ROOT

URDF = ROOT / "tests" / "data" / "six_r_arm.urdf"
DEFAULTS = DriveDefaults(gear_ratio=100.0, rotor_inertia=1e-4, motor_damping=0.1, servo_stiffness=100.0,
                         reducer_stiffness=1e5, reducer_damping=50.0)
TOOL = Tool(2.5, (0.01, -0.02, 0.08), (0.012, 0.010, 0.004, 0.0, 0.0, 0.0), (0.0, 0.03, 0.2, 0.1, -0.2, 0.3))


def test_the_tcp_is_the_model_frame_times_its_offset(rng):
    bare = arm_dynamics(URDF, "tool0", 9.81, DEFAULTS)
    tooled = arm_dynamics(URDF, "tool0", 9.81, DEFAULTS, tool=TOOL)
    X_FT = RigidTransform(RollPitchYaw(TOOL.tcp[3:]), np.array(TOOL.tcp[:3]))
    for _ in range(3):
        q = rng.uniform(-1.5, 1.5, 6)
        X = tooled.arm.pose(tooled.context(q))
        expected = bare.arm.pose(bare.context(q)).multiply(X_FT)
        np.testing.assert_allclose(X.GetAsMatrix4(), expected.GetAsMatrix4(), atol=1e-12)


def test_the_payload_adds_its_weights_virtual_work(rng):
    """tau_tool(q) = -m g^T d p_com / dq, with p_com from the bare arm's FK (central differences)."""
    bare = arm_dynamics(URDF, "tool0", 9.81, DEFAULTS)
    tooled = arm_dynamics(URDF, "tool0", 9.81, DEFAULTS, tool=TOOL)
    com = np.array(TOOL.centre_of_mass)

    def p_com(q):
        return bare.arm.plant.GetFrameByName("tool0").CalcPoseInWorld(bare.context(q)).multiply(com)

    g = np.array([0.0, 0.0, -9.81])
    for _ in range(3):
        q = rng.uniform(-1.5, 1.5, 6)
        h = 1e-6
        grad = np.array([(p_com(q + h * e) - p_com(q - h * e)) / (2 * h) for e in np.eye(6)])   # (6, 3)
        extra = tooled.joint_torques(tooled.context(q), np.zeros(6)) - bare.joint_torques(bare.context(q), np.zeros(6))
        np.testing.assert_allclose(extra, -TOOL.mass * grad @ g, rtol=1e-6, atol=1e-8)


def test_a_bad_tool_is_refused_naming_the_field():
    with pytest.raises(ValueError, match=r"robot.tool.inertia = \[1.0, 1.0, 5.0, 0.0, 0.0, 0.0\] kg m\^2 .* not a physical"):
        Tool(1.0, (0, 0, 0), (1.0, 1.0, 5.0, 0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match=r"robot.tool.mass = -1.0 kg must be"):
        Tool(-1.0)


def test_a_joints_drive_entry_overrides_the_defaults():
    """drives: per joint; the joints left out keep drive_defaults (motor damping reflected: C_m i^2)."""
    wrist = DriveSpec(joint="j5", gear_ratio=50.0, rotor_inertia=2e-5)
    dyn = arm_dynamics(URDF, "tool0", 9.81, DEFAULTS, drives=(wrist,))
    names = [dyn.plant.get_joint_actuator(a).joint().name() for a in dyn.plant.GetJointActuatorIndices()]
    k = names.index("j5")
    assert dyn.ratio[k] == 50.0 and dyn.drives.rotor_inertia[k] == 2e-5
    assert dyn.damping[k, k] == pytest.approx(0.1 * 50.0**2)            # motor damping from the defaults
    others = [i for i in range(6) if i != k]
    assert np.all(dyn.ratio[others] == 100.0)
    with pytest.raises(ValueError, match=r"drives\[0\].joint = 'elbow' is not an actuated joint"):
        arm_dynamics(URDF, "tool0", 9.81, DEFAULTS, drives=(DriveSpec(joint="elbow"),))

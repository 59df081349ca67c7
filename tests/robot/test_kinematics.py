import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from weld_robot.robot.kinematics import Arm, IKError, pose_error, rotation_log

from conftest import P0, random_configuration


def u(a):
    return np.array([np.cos(a), 0.0, np.sin(a)])


def hand_tip(params, q):
    """Torch tip by hand for q4 = q6 = 0: a planar chain in the waist plane, turned by q1."""
    L, g = params.links, params.geometry
    S = np.array([g.shoulder_forward, 0, g.shoulder_height])
    psi = q[1] + q[2] - np.pi / 2          # absolute angle of the rotating arm
    p = (S + L.rear_arm.length * u(q[1]) + (L.rotating_arm_front.length + L.forearm.length) * u(psi)
         + (L.wrist.length + g.torch_length) * u(psi + q[4]))
    c, s = np.cos(q[0]), np.sin(q[0])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ p, psi + q[4]


@pytest.mark.parametrize("q_deg", [
    [0, 0, 0, 0, 0, 0], [0, 90, 0, 0, 0, 0], [0, 60, 0, 0, -60, 0], [30, 45, -20, 0, 35, 0],
    [-120, 100, 60, 0, -80, 0]])
def test_forward_kinematics_by_hand(params, dyn, q_deg):
    q = np.radians(q_deg)
    p, tool_angle = hand_tip(params, q)
    X = dyn.arm.pose(dyn.arm.context(q))
    np.testing.assert_allclose(X.translation(), p, atol=1e-12)
    # the torch's z axis (approach direction) lies along the wrist, at tool_angle in the waist plane
    c, s = np.cos(q[0]), np.sin(q[0])
    np.testing.assert_allclose(X.rotation().matrix()[:, 2],
                               [c * np.cos(tool_angle), s * np.cos(tool_angle), np.sin(tool_angle)],
                               atol=1e-12)


def test_P0_points_the_torch_straight_down(params, dyn):
    R = dyn.arm.pose(dyn.arm.context(P0)).rotation().matrix()
    np.testing.assert_allclose(R[:, 2], [0, 0, -1], atol=1e-12)


def pose(arm, q):
    return arm.pose(arm.context(q))


def test_jacobian_against_finite_differences(dyn, rng):
    arm, h = dyn.arm, 1e-6
    for _ in range(5):
        q = random_configuration(rng, dyn)
        v = rng.normal(size=6)
        X_p, X_m = pose(arm, q + h * v), pose(arm, q - h * v)
        R = pose(arm, q).rotation().matrix()
        Rdot = (X_p.rotation().matrix() - X_m.rotation().matrix()) / (2 * h)
        W = Rdot @ R.T
        twist_fd = np.r_[W[2, 1], W[0, 2], W[1, 0], (X_p.translation() - X_m.translation()) / (2 * h)]
        np.testing.assert_allclose(arm.jacobian(arm.context(q)) @ v, twist_fd, atol=1e-7)


def test_bias_against_finite_differences(dyn, rng):
    arm, h = dyn.arm, 1e-6
    for _ in range(5):
        q = random_configuration(rng, dyn)
        v = rng.normal(size=6)
        fd = (arm.jacobian(arm.context(q + h * v)) @ v - arm.jacobian(arm.context(q - h * v)) @ v) / (2 * h)
        np.testing.assert_allclose(arm.bias(arm.context(q, v)), fd, atol=1e-6)


def test_ik_round_trip(dyn, rng):
    arm = dyn.arm
    for _ in range(20):
        q = random_configuration(rng, dyn, scale=0.6)
        X = pose(arm, q)
        q_ik = arm.ik(X, q + rng.normal(scale=0.05, size=6))
        assert np.linalg.norm(pose_error(X, pose(arm, q_ik))) < 1e-9
        np.testing.assert_allclose(q_ik, q, atol=1e-6)  # the branch near the seed


def test_ik_unreachable_pose_is_refused(dyn):
    far = RigidTransform(RotationMatrix(), [3.0, 0.0, 0.5])
    with pytest.raises(IKError, match="not reachable"):
        dyn.arm.ik(far, np.radians([0, 60, 0, 0, -60, 0]))


def test_ik_pose_outside_joint_limits_is_refused(dyn):
    q = np.radians([0, 60, 80, 0, -60, 0])   # joint 3 beyond its 70 deg limit
    with pytest.raises(IKError, match=r"joint 3 = 1.3963 rad \(80.00 deg\) outside its limits \[-?\d\.\d{4}, 1.2217\] rad"):
        dyn.arm.ik(pose(dyn.arm, q), q + 0.01)


def test_rotation_log_near_pi():
    R = RotationMatrix.MakeXRotation(np.pi - 1e-9).matrix()
    np.testing.assert_allclose(np.abs(rotation_log(R)), [np.pi - 1e-9, 0, 0], atol=1e-7)


def test_any_serial_arm_file(tmp_path):
    """Nothing is wired to our robot: a two-link planar URDF with a tip frame works."""
    urdf = tmp_path / "two_link.urdf"
    urdf.write_text("""<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="jt" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
</robot>""")
    arm = Arm(urdf, "tip")
    q = np.array([0.3, 0.4])
    np.testing.assert_allclose(pose(arm, q).translation(), [np.cos(0.3) + 0.5 * np.cos(0.7),
                                                            np.sin(0.3) + 0.5 * np.sin(0.7), 0], atol=1e-12)
    assert arm.jacobian(arm.context(q)).shape == (6, 2)
    with pytest.raises(ValueError, match="frame 'nope' is not in"):
        Arm(urdf, "nope")


def test_queries_depend_only_on_their_context(dyn, rng):
    """No state is shared between calls: two contexts queried in any order give their own poses."""
    arm = dyn.arm
    qa, qb = random_configuration(rng, dyn), random_configuration(rng, dyn)
    ca, cb = arm.context(qa), arm.context(qb)
    pa = arm.pose(ca).translation().copy()
    arm.ik(arm.pose(cb), qb)                           # IK uses its own scratch context
    np.testing.assert_array_equal(arm.pose(ca).translation(), pa)
    assert np.linalg.norm(arm.pose(cb).translation() - pa) > 1e-3

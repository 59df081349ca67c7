"""DriveTorques in a diagram: its inputs reach the dynamics the right way round."""
import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from weld_robot.systems.drive_torques import DriveTorques

from conftest import random_configuration


def test_outputs_are_the_drives_of_the_given_motion(dyn, rng):
    """Distinct q, v, a: the motor power sums to the joint power tau . v of the inverse dynamics
    (a wiring check that cannot pass with the inputs swapped), and equals RobotDynamics'."""
    q, v, a = random_configuration(rng, dyn), rng.normal(size=6) * 0.3, rng.normal(size=6)
    b = DiagramBuilder()
    sys = b.AddSystem(DriveTorques(dyn))
    for name, value in (("q", q), ("v", v), ("a", a)):
        b.Connect(b.AddSystem(ConstantVectorSource(value)).get_output_port(), sys.GetInputPort(name))
    diagram = b.Build()
    ctx = sys.GetMyContextFromRoot(Simulator(diagram).get_context())
    power = sys.GetOutputPort("motor_power").Eval(ctx)
    torque = sys.GetOutputPort("motor_torque").Eval(ctx)
    tau = dyn.joint_torques(dyn.context(q, v), a)
    assert power.sum() == pytest.approx(tau @ v, rel=1e-12)
    np.testing.assert_allclose(torque, dyn.drive_torques(q, v, a).motor, rtol=1e-12)

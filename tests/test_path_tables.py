import numpy as np
import pytest

from weld_robot.path_tables import PathTables
from weld_robot.profiles import DoubleS
from weld_robot.report import task_arc


@pytest.fixture(scope="module")
def tables(dyn):
    return PathTables(dyn, task_arc(dyn), dyn.params.task.q_start, flex_step=None)


def test_q_of_s_follows_the_arc(dyn, tables):
    path = tables.path
    for s in np.linspace(0, path.length, 7):
        q = tables.rigid(s, 0.0, 0.0)["q"][0]
        np.testing.assert_allclose(dyn.arm.position(q), path.position(s), atol=1e-6)


def test_path_projected_torques_equal_inverse_dynamics(dyn, tables):
    """tau_m = a s'' + b s'^2 + d s' + g against RobotDynamics at the same (q, qdot, qddot), and
    the joint motion against the arc's twist and acceleration (J qdot = V, J qddot + Jdot qdot = A)."""
    law = DoubleS(0, tables.path.length, 0.044, 0.037, 0.045)
    t = np.array([0.7, 2.0, 4.5, 6.3])
    s, sd, sdd, _ = law.evaluate(t)
    r = tables.rigid(s, sd, sdd)
    for k in range(len(t)):
        ref = dyn.drive_torques(r["q"][k], r["v"][k], r["a"][k])
        np.testing.assert_allclose(r["tau_motor"][k], ref.motor, atol=1e-6 * np.abs(ref.motor).max())
        np.testing.assert_allclose(r["power"][k], ref.power, atol=1e-6 * np.abs(ref.power).max() + 1e-12)
    _, _, V, A = tables.path.evaluate(s, sd, sdd)
    for k in range(len(t)):
        q, v, a = r["q"][k], r["v"][k], r["a"][k]
        J = dyn.arm.jacobian(q)
        np.testing.assert_allclose(J @ v, V[k], atol=1e-6 * np.abs(V[k]).max())
        np.testing.assert_allclose(J @ a + dyn.arm.bias(q, v), A[k], atol=1e-5 * np.abs(A[k]).max())
    scalar = tables.rigid_signals(s[1], sd[1], sdd[1])
    np.testing.assert_allclose(scalar, np.concatenate([r[k][1] for k in ("q", "v", "a", "tau_motor", "power")]))

"""A joint-space line's torch motion against finite differences of the arm's forward kinematics."""
from pathlib import Path

import numpy as np
import pytest

from weld_robot.robot.kinematics import Arm
from weld_robot.trajectory.joint_path import JoinedPath, JointLine
from weld_robot.trajectory.path import Line, PosePath

URDF = Path(__file__).resolve().parents[1] / "data" / "six_r_arm.urdf"


@pytest.fixture(scope="module")
def arm():
    return Arm(URDF, "tool0", gravity=9.81)


def test_twist_and_acceleration_are_the_derivatives_of_the_pose(arm):
    q_a = np.array([0.0, -1.2, 1.4, -1.8, -1.57, 0.0])
    line = JointLine(arm, q_a, q_a + np.array([0.3, -0.2, 0.1, 0.2, 0.1, -0.3]))
    s, sd, sdd, h = 0.2, 0.7, -1.3, 1e-5
    # s(t) = s + sd t + sdd t^2 / 2 around t = 0: the pose's central differences in t
    at = lambda t: line.evaluate(np.array(s + sd * t + 0.5 * sdd * t * t), np.array(0.0), np.array(0.0))[0]
    p, R, V, A = line.evaluate(np.array(s), np.array(sd), np.array(sdd))
    assert np.allclose(V[3:], (at(h) - at(-h)) / (2 * h), atol=1e-8)
    assert np.allclose(A[3:], (at(h) - 2 * at(0.0) + at(-h)) / h**2, atol=1e-4)
    assert np.allclose(line.joints(line.length), line.q_b)
    q, q1, q2 = line.derivatives(np.array([0.0, line.length]))
    assert np.allclose(q1, line.direction) and np.allclose(q2, 0.0)


def test_joined_path_runs_one_then_the_next(arm):
    q_a = np.array([0.0, -1.2, 1.4, -1.8, -1.57, 0.0])
    line = JointLine(arm, q_a, q_a + 0.1)
    X = line.pose(line.length)
    p0 = X.translation()
    approach = PosePath([Line(p0, p0 + np.array([-0.02, 0.0, 0.0]))], X.rotation().matrix())
    joined = JoinedPath([line, approach])
    assert joined.length == pytest.approx(line.length + 0.02)
    before = joined.evaluate(np.array(line.length - 1e-12), np.array(0.0), np.array(0.0))[0]
    after = joined.evaluate(np.array(line.length + 1e-12), np.array(0.0), np.array(0.0))[0]
    assert np.allclose(before, after, atol=1e-9)
    assert np.allclose(joined.pose(joined.length).translation(), p0 + [-0.02, 0.0, 0.0])


def test_a_line_needs_two_configurations(arm):
    q = np.zeros(6)
    with pytest.raises(ValueError, match="no length"):
        JointLine(arm, q, q)

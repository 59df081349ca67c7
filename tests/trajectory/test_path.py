import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from weld_robot.robot.kinematics import rotation_log
from weld_robot.trajectory.path import ArcPath


@pytest.fixture
def arc():
    X0 = RigidTransform(RollPitchYaw(np.pi, 0, 0), [0.8, 0.0, 0.3])
    X1 = RigidTransform(RollPitchYaw(-2.9, 0.2, 0.1), [0.9, 0.18, 0.2])
    return ArcPath(X0, X1, 0.6, [0.3, 0.495, 0.554])


def test_endpoints_radius_and_attitudes(arc):
    s = np.linspace(0, arc.length, 101)
    p = arc.position(s)
    np.testing.assert_allclose(p[0], arc.X_start.translation(), atol=1e-12)
    np.testing.assert_allclose(p[-1], arc.X_end.translation(), atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(p - arc.centre, axis=1), 0.6, atol=1e-12)
    normal = np.cross(p[0] - arc.centre, p[-1] - arc.centre)
    np.testing.assert_allclose((p - arc.centre) @ normal, 0, atol=1e-12)   # planar
    # arc length by summing chords, and the centre on the hint's side of the chord
    assert np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)) == pytest.approx(arc.length, rel=1e-4)
    R = arc.rotation(s)
    np.testing.assert_allclose(R[0], arc.X_start.rotation().matrix(), atol=1e-12)
    np.testing.assert_allclose(R[-1], arc.X_end.rotation().matrix(), atol=1e-12)
    # attitude and position advance together: the rotation angle grows linearly with s
    angles = [np.linalg.norm(rotation_log(R[0].T @ Ri)) for Ri in R]
    np.testing.assert_allclose(angles, arc.rotation_angle * s / arc.length, atol=1e-9)


def test_centre_on_the_hint_side(arc):
    mid = 0.5 * (arc.X_start.translation() + arc.X_end.translation())
    hint = np.array([0.3, 0.495, 0.554])
    assert (arc.centre - mid) @ (hint - mid) > 0


def test_twist_and_acceleration_against_finite_differences(arc):
    h = 1e-6
    for s, sd, sdd in [(0.05, 0.03, 0.01), (0.12, 0.04, -0.02), (0.0, 0.0, 0.036)]:
        # states along s(t) = s + sd t + sdd t^2 / 2 around t = 0
        traj = lambda t: (s + sd * t + sdd * t * t / 2, sd + sdd * t, sdd)
        p, R, V, A = arc.evaluate(*traj(0.0))
        pp, Rp, Vp, _ = arc.evaluate(*traj(h))
        pm, Rm, Vm, _ = arc.evaluate(*traj(-h))
        W = (Rp - Rm) / (2 * h) @ R.T
        np.testing.assert_allclose(V[:3], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)
        np.testing.assert_allclose(V[3:], (pp - pm) / (2 * h), atol=1e-8)
        np.testing.assert_allclose(A, (Vp - Vm) / (2 * h), atol=1e-7)


def test_vectorised(arc):
    s = np.linspace(0, arc.length, 7)
    p, R, V, A = arc.evaluate(s, 0.02 + 0 * s, 0 * s)
    assert p.shape == (7, 3) and R.shape == (7, 3, 3) and V.shape == (7, 6) and A.shape == (7, 6)
    np.testing.assert_allclose(np.linalg.norm(V[:, 3:], axis=1), 0.02)
    np.testing.assert_allclose(np.linalg.norm(A[:, 3:], axis=1), 0.02**2 / 0.6)  # centripetal


def test_refusals():
    X0 = RigidTransform([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="no arc of radius 0.1 m joins points 0.5000 m apart"):
        ArcPath(X0, RigidTransform([0.5, 0, 0]), 0.1, [0, 1, 0])
    with pytest.raises(ValueError, match="lies on the line through the two positions"):
        ArcPath(X0, RigidTransform([0.5, 0, 0]), 1.0, [2.0, 0, 0])
    with pytest.raises(ValueError, match="radius -1.0 m must be finite and > 0"):
        ArcPath(X0, RigidTransform([0.5, 0, 0]), -1.0, [0, 1, 0])
    with pytest.raises(ValueError, match="coincide"):
        ArcPath(X0, X0, 1.0, [0, 1, 0])

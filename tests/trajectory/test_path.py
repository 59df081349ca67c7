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


# -- seams -------------------------------------------------------------------------------------
from weld_robot.trajectory.path import Circle, Line, PosePath, round_corners  # noqa: E402

P_START = np.array([0.6, 0.1, 0.3])
SEAM = [Line(P_START, [0.6, 0.16, 0.3]), Circle.through([0.6, 0.16, 0.3], [0.6, 0.19, 0.287], [0.6, 0.205, 0.26])]


def test_circle_through_three_points():
    p0, via, p1 = np.array([0.1, 0.0, 0.2]), np.array([0.2, 0.05, 0.25]), np.array([0.25, 0.15, 0.2])
    c = Circle.through(p0, via, p1)
    u = np.linspace(0, c.length, 2001)
    pts = np.array([c.frame(x)[0] for x in u])
    np.testing.assert_allclose(pts[0], p0, atol=1e-12)
    np.testing.assert_allclose(pts[-1], p1, atol=1e-12)
    assert np.min(np.linalg.norm(pts - via, axis=1)) < 1e-4          # passes through via
    np.testing.assert_allclose(np.linalg.norm(pts - c.centre, axis=1), c.radius, rtol=1e-12)
    with pytest.raises(ValueError, match="lie on one line"):
        Circle.through(p0, 2 * p0, 3 * p0)


def test_rounded_corners_are_curvature_continuous_and_arc_length_parametrised():
    segs = round_corners(SEAM, 0.005)
    assert [s.kind for s in segs] == ["line", "blend", "arc"]
    for a, b in zip(segs[:-1], segs[1:]):
        pa, ta, ka, _ = a.frame(a.length)
        pb, tb, kb, _ = b.frame(0.0)
        np.testing.assert_allclose(pa, pb, atol=1e-12)
        np.testing.assert_allclose(ta, tb, atol=1e-9)
        np.testing.assert_allclose(ka, kb, atol=1e-6 * max(1.0, np.abs(ka).max()))
    blend = segs[1]
    h = 1e-6
    for u in np.linspace(h, blend.length - h, 7):
        dp = (blend.frame(u + h)[0] - blend.frame(u - h)[0]) / (2 * h)
        assert np.linalg.norm(dp) == pytest.approx(1.0, abs=1e-8)       # unit speed in its parameter


def test_seam_derivatives_against_finite_differences():
    """p'(s) and p''(s) of a seam with a blend, a weave and an interpolated attitude, from
    evaluate(s, 1, 0), against central differences of its positions (same segment)."""
    R0 = RollPitchYaw(0.1, -1.4, 0.2).ToRotationMatrix().matrix()
    R1 = RollPitchYaw(0.3, -1.3, 0.1).ToRotationMatrix().matrix()
    path = PosePath(round_corners(SEAM, 0.005), R0, R1, weave=(0.002, 0.01))
    h, hv = 2e-5, 1e-6          # (the weave's derivatives grow as (2 pi / 0.01 m)^k)
    for s in np.r_[np.linspace(0.004, 0.052, 5), np.linspace(0.06, path.length - 0.004, 5)]:
        _, _, V, A = path.evaluate(np.array(s), np.array(1.0), np.array(0.0))
        p = path.position(np.array([s - h, s, s + h]))
        pv = path.position(np.array([s - hv, s + hv]))
        np.testing.assert_allclose(V[3:], (pv[1] - pv[0]) / (2 * hv), atol=1e-6)
        np.testing.assert_allclose(A[3:], (p[2] - 2 * p[1] + p[0]) / h**2, atol=2e-3 * max(1, np.abs(A[3:]).max()))
        # the angular part is the attitude's rate: R' R^T
        Rp, Rm = path.rotation(s + h), path.rotation(s - h)
        W = (Rp - Rm) / (2 * h) @ path.rotation(s).T
        np.testing.assert_allclose(V[:3], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)


def test_the_weave_is_a_sine_across_the_seam():
    path = PosePath([Line(P_START, P_START + [0, 0.1, 0])], np.diag([1.0, -1.0, -1.0]), weave=(0.002, 0.02))
    s = np.linspace(0, 0.1, 41)
    d = path.position(s) - (P_START + np.outer(s, [0, 1, 0]))      # torch axis -z, seam along +y
    np.testing.assert_allclose(np.abs(d[:, 0]), np.abs(0.002 * np.sin(2 * np.pi * s / 0.02)), atol=1e-15)
    np.testing.assert_allclose(d[:, 1:], 0, atol=1e-15)


def test_corners_that_cannot_be_rounded_are_refused():
    with pytest.raises(ValueError, match=r"seam.blend_radius = 0.0: the corner at .* needs a blend radius > 0"):
        round_corners(SEAM, 0.0)
    with pytest.raises(ValueError, match=r"seam.blend_radius = 0.07 m is longer than segment 1 \(a line of 0.06 m\)"):
        round_corners(SEAM, 0.07)


def test_the_paper_length_arc(dyn):
    """--task paper-length: from P_0's torch pose on the reconstructed task's circle (R = 0.6 m,
    same plane and direction) for 0.2913 m, the attitude ending at P_f's."""
    from weld_robot.task import build_task
    from weld_robot.scenario import PAPER_LENGTH_TASK, PAPER_TASK
    long, short = build_task(PAPER_LENGTH_TASK).path, build_task(PAPER_TASK).path
    assert long.length == pytest.approx(0.2913, abs=1e-12) and long.radius == 0.6
    np.testing.assert_allclose(long.centre, short.centre, atol=1e-12)
    s = np.linspace(0, long.length, 9)
    np.testing.assert_allclose(np.linalg.norm(long.position(s) - long.centre, axis=1), 0.6, atol=1e-12)
    np.testing.assert_allclose(long.position(s[:3] * short.length / long.length), short.position(s[:3] * short.length / long.length), atol=1e-12)
    np.testing.assert_allclose(long.rotation(long.length), short.rotation(short.length), atol=1e-12)   # P_f's attitude
    np.testing.assert_allclose(long.rotation(0.0), short.rotation(0.0), atol=1e-12)

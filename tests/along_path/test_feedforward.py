"""The joint feed-forward of the dynamic compensation (weld_robot.along_path.feedforward) against
closed forms: one mode seen at the torch, driven by dual-S laws, and the time derivatives of the
commanded joints and pose against finite differences."""
import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from scipy.linalg import expm

from weld_robot.along_path.feedforward import Feedforward, joint_feedforward, law_derivatives
from weld_robot.along_path.reduced import ReducedPath
from weld_robot.along_path.stepping import tabulate
from weld_robot.trajectory.corrected import FeedforwardPath
from weld_robot.trajectory.path import ArcPath
from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.polynomial import Quintic

F_HZ, C, PSI = 5.66, 0.7, 0.45      # the mode, its load per unit sddot, the joint's rigid field on it


def single_mode(zeta: float, feedforward: bool, step: float = 0.08, length: float = 0.4):
    """FlexTables of one mode x'' + 2 zeta w x' + w^2 x = -c sddot - psi dq'' (the torch's dx is x,
    the joint's rigid field psi on the mode, so that the torch's rigid Jacobian is psi), with or
    without the feed-forward D = -J^+ Q; and D."""
    w = 2 * np.pi * F_HZ
    k = 3
    one = np.ones((k, 1, 1))
    red = ReducedPath(s=np.linspace(0.0, length, k), M=one, C=2 * zeta * w * one, K=w * w * one,
                      inertial=np.concatenate([-C * one, 0 * one], axis=1), gravity=np.zeros((k, 1)),
                      torch=np.tile(np.eye(6, 1)[None], (k, 1, 1)), static_full=np.zeros((k, 6)),
                      frequencies_hz=np.full((k, 1), F_HZ), basis=np.eye(1), first_mode_hz=F_HZ,
                      first_mode_damping=zeta, rigid_field=PSI * one, jacobian=PSI * np.tile(np.eye(6, 1)[None], (k, 1, 1)))
    quasi = tabulate(red, step).quasi_static
    D = joint_feedforward(red.jacobian, quasi)
    return tabulate(red.with_feedforward(D) if feedforward else red, step), D


def torch_error(ft, D, law, samples: int = 16):
    """(t, e) the torch's position error dx + J dq at the samples of every step to the law's end
    plus 1 s, stepped exactly (tables ft) with the commanded joint correction dq = D u."""
    batch = LawBatch([law])
    x = ft.initial_state(np.array([0.0]), np.array([0.0]), np.array([0.0]))
    h, ts, es = ft.step, [], []
    for k in range(int(np.ceil((law.duration + 1.0) / h))):
        times = k * h + h * np.arange(1, samples + 1)[None, :] / samples
        x, y, _ = ft.advance(x, k * h, (k + 1) * h, batch, times)
        s, sd, sdd = batch.evaluate_many(times)
        dx = ft.torch_array(y[0], s[0], sd[0], sdd[0])[:, 0, 0]
        ts.append(times[0]); es.append(dx + PSI * D[0, 0, 0] * sdd[0])
    return np.concatenate(ts), np.concatenate(es)


def damped_error(law, zeta: float, times: np.ndarray) -> np.ndarray:
    """The closed form of that error: with x_r = x_seam - x_qs the mode's error e obeys
    e'' + 2 zeta w e' + w^2 e = 2 zeta (c / w) sddot''' (zero for zeta = 0), the jerk piecewise
    constant: the matrix exponential of [e, e', jerk] piece by piece."""
    w = 2 * np.pi * F_HZ
    A = np.array([[0, 1, 0], [-w * w, -2 * zeta * w, 2 * zeta * C / w], [0, 0, 0]], float)
    cuts = np.unique(np.r_[0.0, law.breaks[law.breaks > 0], times])
    xi, t_prev, out = np.zeros(3), 0.0, {}
    for t in cuts:
        if t > t_prev:
            xi = expm(A * (t - t_prev)) @ xi
        t_prev = t
        xi[2] = float(law.evaluate(t + 1e-9)[3]) if t < law.duration else 0.0
        out[t] = xi[0]
    return np.array([out[t] for t in times])


LAWS = {"paper": DoubleS(0.0, 0.4, 0.035, 0.036, 0.016), "fast": DoubleS(0.0, 0.4, 0.18, 0.8, 8.0),
        "fast-odd": DoubleS(0.0, 0.4, 0.23, 1.7, 13.0)}


@pytest.mark.parametrize("name", sorted(LAWS))
def test_one_mode_seen_at_the_torch_stays_on_the_seam_with_the_feedforward(name):
    """Undamped, the feed-forward cancels the mode's whole response at the torch, ringing included
    (not only its quasi-static part), at an 80 ms step; damped, what is left is the closed form's
    small forcing 2 zeta (c / w) jerk.  Without it the same law rings by c dj / w^3."""
    law = LAWS[name]
    ft0, D = single_mode(0.0, feedforward=False)
    t, e0 = torch_error(ft0, D * 0.0, law)
    scale = np.abs(e0).max()
    ft, D = single_mode(0.0, feedforward=True)
    _, e = torch_error(ft, D, law)
    assert np.abs(e).max() <= 1e-9 * scale
    ftd, Dd = single_mode(0.02, feedforward=True)
    _, ed = torch_error(ftd, Dd, law)
    np.testing.assert_allclose(ed, damped_error(law, 0.02, t), rtol=0, atol=1e-9 * scale)
    assert np.abs(ed).max() < 0.2 * scale


@pytest.fixture(scope="module")
def feedforward(dyn):
    """A feed-forward on the welding robot's start pose along 0.4 m, D smooth in s."""
    s = np.linspace(0.0, 0.4, 9)
    D = np.stack([np.outer(np.cos(3 * s + j), [1e-3, 2e-3, -5e-4]) for j in range(6)], axis=1)   # (k, 6, 3)
    q = np.tile(np.radians([0.0, 60.0, 0.0, 0.0, -60.0, 0.0]), (len(s), 1))
    return Feedforward(s, D, dyn, q)


def test_the_joint_correction_rates_are_its_time_derivatives(feedforward):
    """dq' and dq'' against central differences of dq along a quintic (smooth inside), and the
    steps of dq' where a dual-S's jerk jumps against dq' just after minus just before."""
    law = Quintic(0.0, 0.4, 1.2)
    t = np.linspace(0.05, 1.15, 23)
    h = 1e-4
    dq = lambda tt: feedforward.motion(law_derivatives(law, tt))[0]
    _, dqd, dqdd = feedforward.motion(law_derivatives(law, t))
    np.testing.assert_allclose(dqd, (dq(t + h) - dq(t - h)) / (2 * h), atol=1e-7 * np.abs(dqd).max())
    np.testing.assert_allclose(dqdd, (dq(t + h) - 2 * dq(t) + dq(t - h)) / h ** 2, atol=1e-4 * np.abs(dqdd).max())
    ds = DoubleS(0.0, 0.4, 0.18, 0.8, 8.0)
    b = ds.breaks[1:-1]
    eps = 1e-7
    jump = (feedforward.motion(law_derivatives(ds, b + eps))[1] - feedforward.motion(law_derivatives(ds, b - eps))[1])
    np.testing.assert_allclose(feedforward.velocity_steps(ds)[1:-1], jump, atol=1e-6 * np.abs(jump).max())


def test_the_feedforward_torques_are_the_arms_inverse_dynamics(feedforward, dyn):
    """What the correction adds to the joint torques: M dq'' is the arm's inverse dynamics at rest
    (M symmetric positive definite), and dg/dq dq the gravity torque at q + dq minus at q for a
    dq 100 times the gradient's own difference step (second-order terms 1e-4 of it)."""
    q = np.radians([0.0, 60.0, 0.0, 0.0, -60.0, 0.0])
    ctx = dyn.plant.CreateDefaultContext()
    rng = np.random.default_rng(3)
    dq, dqdd = 1e-4 * rng.normal(size=6), rng.normal(size=6)
    M, dG = feedforward.mass[0], feedforward.gravity_gradient[0]
    np.testing.assert_allclose(M, M.T, atol=1e-9 * np.abs(M).max())
    assert np.linalg.eigvalsh(M).min() > 0
    dyn.set_state(ctx, q)
    np.testing.assert_allclose(dyn.joint_torques(ctx, dqdd, gravity=False, damping=False), M @ dqdd, rtol=1e-9)
    base = dyn.joint_torques(ctx, np.zeros(6), gravity=True, damping=False)
    dyn.set_state(ctx, q + dq)
    moved = dyn.joint_torques(ctx, np.zeros(6), gravity=True, damping=False)
    np.testing.assert_allclose(moved - base, dG @ dq, atol=1e-3 * np.abs(dG @ dq).max())


def test_the_commanded_pose_moves_as_its_twist_says():
    """FeedforwardPath: the position's time derivative along a quintic is the twist's v, and the
    twist's derivative the acceleration (central differences, the law's jerk given)."""
    X0 = RigidTransform(RotationMatrix(), [0.6, 0.0, 0.5])
    X1 = RigidTransform(RotationMatrix.MakeZRotation(0.3), [0.8, 0.0, 0.5])
    arc = ArcPath(X0, X1, 0.3, np.array([0.7, -0.2, 0.5]))
    s = np.linspace(0.0, arc.length, 7)
    table = np.stack([np.outer(np.sin(20 * s + j), [2e-3, -1e-3, 4e-4]) for j in range(6)], axis=1)   # (k, 6, 3)
    path = FeedforwardPath(arc, s, table)
    law = Quintic(0.0, arc.length, 1.0)
    t, h = np.linspace(0.1, 0.9, 9), 1e-5

    def at(tt):
        d = law_derivatives(law, tt)
        return path.evaluate(*d)
    p, _, V, A = at(t)
    pp, _, Vp, _ = at(t + h)
    pm, _, Vm, _ = at(t - h)
    np.testing.assert_allclose(V[:, 3:], (pp - pm) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(A, (Vp - Vm) / (2 * h), atol=1e-5 * np.abs(A).max())


def test_the_law_a_feedforward_follows_is_jerk_and_snap_continuous():
    """A dual-S averaged twice over W/2: the same peak speed, acceleration and jerk or less (a
    moving average of them), W longer, the same travel, and its jerk and snap continuous at every
    breakpoint (right minus left limits), where the dual-S's jerk jumps by up to 2 j_max; a law
    already smooth enough is left as it is."""
    from weld_robot.along_path.feedforward import jerk_continuous
    ds, W = DoubleS(0.0, 0.2, 0.18, 0.8, 8.0), 0.04
    law = jerk_continuous(ds, W)
    assert law.duration == pytest.approx(ds.duration + W, abs=1e-12)
    assert law.evaluate(law.duration)[0] == pytest.approx(0.2, abs=1e-12)
    for got, base in zip(law.peak(), ds.peak()):
        assert got <= base * (1 + 1e-9)
    b = law.breaks[1:-1]
    eps = 1e-9
    after, before = law_derivatives(law, b + eps), law_derivatives(law, b - eps)
    assert np.abs(after[3] - before[3]).max() < 1e-5 * 8.0            # jerk: continuous
    assert np.abs(after[4] - before[4]).max() < 1e-3 * 8.0 / W         # snap: continuous
    jumps = law_derivatives(ds, ds.breaks[1:-1] + eps)[3] - law_derivatives(ds, ds.breaks[1:-1] - eps)[3]
    assert np.abs(jumps).max() == pytest.approx(8.0)
    smooth = jerk_continuous(law, W)
    assert smooth is law


def test_the_averaged_law_is_stepped_exactly_with_the_feedforward():
    """The fast dual-S averaged as a dynamically compensated plan follows it (degree-5 pieces on
    twice the breakpoints): undamped, the feed-forward still cancels the mode's whole response at
    the torch to 1e-9 of what it rings without, so the structure's load under the averaged law is
    stepped as exactly as under the dual-S; and without the feed-forward the averaged law rings
    no more than the dual-S (its spectrum is the dual-S's times two sincs)."""
    from weld_robot.along_path.feedforward import jerk_continuous
    law = jerk_continuous(LAWS["fast"], 0.04)
    assert law.coeffs.shape[1] == 6
    ft0, D = single_mode(0.0, feedforward=False)
    _, e0 = torch_error(ft0, D * 0.0, law)
    _, e_ds = torch_error(ft0, D * 0.0, LAWS["fast"])
    ft, D = single_mode(0.0, feedforward=True)
    _, e = torch_error(ft, D, law)
    assert np.abs(e).max() <= 1e-9 * np.abs(e0).max()
    assert np.abs(e0).max() <= np.abs(e_ds).max() * (1 + 1e-9)

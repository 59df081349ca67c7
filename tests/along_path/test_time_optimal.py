"""The time-optimal bound of the seam against closed forms, an independent ODE integration, an
independent phase-plane integration and, on the paper's task, an independent check of every limit.

Grid tolerances (h = L / (N - 1) the grid step):

* Constant path acceleration (bang-coast-bang, triangular): the discrete profile passes through
  the exact x = sdot^2 at every grid point and is linear in between, so only the segments holding
  a kink of x(s) lose time; their gap in x is at most a h, which costs at most a h^2 / (2 v^3) at
  speed v.  The tolerance a h^2 / v_peak^3 (factor 2 for the speed's drop within the segment)
  is then absolute, plus 1e-9 s of solver round-off.
* Viscous torque: the torque limit moves with speed, and TOPP-RA, holding sddot constant on each
  segment, meets it at the segment's tighter end, so the profile lags the exact one.  The lag is
  worst near rest, where sqrt(x) is singular; the time it costs is ~ h ln(L / h) / (2 v_t) for a
  terminal speed v_t (what 401 to 1601 points measure here).  The tolerance is twice that,
  relative h ln(L / h) / (v_t T).  The discrete profile is feasible between grid points too (x is
  monotone on a segment), so it can never undercut the continuous optimum: the error has a sign.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from weld_robot.along_path.time_optimal import TimeOptimalBound, time_optimal_bound

N = 401
BIG = 1e6     # a limit that never binds



# ----------------------------------------------------------------------------- closed forms

def straight_line(L: float, kappa: float, kind: str, v: float, limit: float, m: float = 0.4, n_pts: int = N):
    """Joint 1 moves q = kappa s, joint 2 stands still; the limit on sddot is either joint 1's
    acceleration (``kind="acceleration"``, limit rad/s^2) or its torque tau_m = m qddot, so
    tau_a = m kappa (``kind="torque"``, limit N m).  Returns the arguments of
    time_optimal_bound and the path's speed and acceleration limits [m/s, m/s^2]."""
    s = np.linspace(0.0, L, n_pts)
    z = np.zeros((n_pts, 2))
    q1 = z.copy()
    q1[:, 0] = kappa
    tau_a = z.copy()
    if kind == "torque":
        tau_a[:, 0] = m * kappa
        acc, tq, a_path = np.array([BIG, 1.0]), np.array([limit, 1.0]), limit / (m * kappa)
    else:
        acc, tq, a_path = np.array([limit, 1.0]), np.array([BIG, 1.0]), limit / kappa
    args = (s, q1, z, tau_a, z, z, z, np.array([v, 1.0]), acc, tq)
    return args, v / kappa, a_path


def kink_tolerance(a: float, h: float, v_peak: float) -> float:
    """Absolute time tolerance [s] of a constant-acceleration profile on a grid of step h."""
    return a * h * h / v_peak**3 + 1e-9


@pytest.mark.parametrize("kind", ["acceleration", "torque"])
@pytest.mark.parametrize("kappa", [1.0, 2.5])
def test_bang_coast_bang(kind, kappa):
    L = 0.8317                                             # switches fall inside segments
    args, v, a = straight_line(L, kappa, kind, v=0.5, limit=2.0)
    assert L > v * v / a                                   # the speed limit is reached
    expected = L / v + v / a
    r = time_optimal_bound(*args)
    assert isinstance(r, TimeOptimalBound)
    assert abs(r.duration_s - expected) <= kink_tolerance(a, L / (N - 1), v)
    assert r.sdot[0] == 0 and r.sdot[-1] == 0
    assert r.sdot.max() <= v * (1 + 1e-9)
    assert r.iterations == 0 and r.viscous.startswith("none")
    quantity = "torque" if kind == "torque" else "acceleration"
    assert r.binding[0].startswith("joint 1 speed")
    assert any(line.startswith(f"joint 1 {quantity}") for line in r.binding)


@pytest.mark.parametrize("kind", ["acceleration", "torque"])
@pytest.mark.parametrize("kappa", [1.0, 2.5])
def test_triangular(kind, kappa):
    L = 0.0137
    args, v, a = straight_line(L, kappa, kind, v=0.5, limit=2.0)
    assert L < v * v / a                                   # the speed limit is never reached
    expected = 2 * np.sqrt(L / a)
    r = time_optimal_bound(*args)
    assert abs(r.duration_s - expected) <= kink_tolerance(a, L / (N - 1), np.sqrt(a * L))
    assert r.sdot.max() <= np.sqrt(a * L) * (1 + 1e-9)


# ----------------------------------------------------------------------------- viscous torque

def viscous_line(L: float, m: float, damping: np.ndarray, torque: float):
    """One joint, q = s: tau_m = m sddot + damping(s) sdot, only the torque limit binding."""
    k = len(damping)
    one, zero = np.ones((k, 1)), np.zeros((k, 1))
    s = np.linspace(0.0, L, k)
    return (s, one, zero, m * one, zero, damping[:, None], zero,
            np.array([BIG]), np.array([BIG]), np.array([torque]))


def viscous_tolerance(L: float, n_pts: int, v_t: float, T: float) -> float:
    h = L / (n_pts - 1)
    return h * np.log(L / h) / (v_t * T)


M, C, TAU, LENGTH = 0.5, 4.0, 1.0, 0.2      # kg m, N m s/m, N m, m: terminal speed 0.25 m/s


def closed_form_viscous(braking: bool) -> float:
    """Minimum time [s] of m sddot + c sdot in [-tau, tau] over LENGTH from rest to rest: full
    torque forward until the braking curve, full reverse torque after (viscous braking helps;
    ``braking=False`` leaves that help out, m sddot >= -tau).  Phase-plane curves in closed form."""
    vt, tc = TAU / C, M / C
    s_acc = lambda v: tc * (-v - vt * np.log1p(-v / vt))          # distance to reach v from rest
    if braking:
        s_brk = lambda v: LENGTH - tc * (v - vt * np.log1p(v / vt))
        t_brk = lambda v: tc * np.log1p(v / vt)
    else:
        s_brk = lambda v: LENGTH - M * v * v / (2 * TAU)
        t_brk = lambda v: M * v / TAU
    v = brentq(lambda v: s_acc(v) - s_brk(v), 1e-12, vt * (1 - 1e-15), xtol=1e-15)
    return -tc * np.log1p(-v / vt) + t_brk(v)


@pytest.mark.parametrize("viscous, braking", [("exact", True), ("conservative", False)])
def test_constant_viscous_against_closed_form(viscous, braking):
    n_pts = 801
    args = viscous_line(LENGTH, M, np.full(n_pts, C), TAU)
    r = time_optimal_bound(*args, viscous=viscous)
    expected = closed_form_viscous(braking)
    error = r.duration_s / expected - 1
    assert -1e-6 <= error <= viscous_tolerance(LENGTH, n_pts, TAU / C, expected), error
    assert r.iterations >= 2 and viscous in r.viscous
    assert r.max_limit_ratio <= 1 + 1e-6
    assert r.binding[0].startswith("joint 1 torque")
    # without the viscous torque, the triangular bang-bang of m sddot = +-tau
    a = TAU / M
    assert abs(r.duration_without_viscous_s - 2 * np.sqrt(LENGTH / a)) <= kink_tolerance(
        a, LENGTH / (n_pts - 1), np.sqrt(a * LENGTH))


def test_conservative_never_faster_than_exact():
    args = viscous_line(LENGTH, M, np.full(N, C), TAU)
    exact = time_optimal_bound(*args).duration_s
    conservative = time_optimal_bound(*args, viscous="conservative").duration_s
    assert conservative >= exact
    # the closed forms differ by more than the grid's error: the two modes are told apart
    gap = closed_form_viscous(False) / closed_form_viscous(True) - 1
    assert conservative / exact - 1 > 0.5 * gap


def ode_viscous_duration(damping, L: float) -> float:
    """Minimum time [s] of m sddot + damping(s) sdot in [-tau, tau] over L by integrating the
    phase-plane curves with solve_ivp: the braking curve backwards in time from (L, 0), then full
    torque forwards from (0, 0) until it meets that curve."""
    def brake(t, y):                          # reversed time: ds/dtau = -v, dv/dtau = (tau + d v) / m
        return [-y[1], (TAU + damping(y[0]) * y[1]) / M]

    def accelerate(t, y):
        return [y[1], (TAU - damping(y[0]) * y[1]) / M]

    def at_start(t, y):
        return y[0]
    at_start.terminal = True
    back = solve_ivp(brake, (0, 100), [L, 0.0], events=at_start, dense_output=True,
                     rtol=1e-11, atol=1e-13, max_step=1e-3)
    tau = np.linspace(0.0, back.t[-1], 20001)
    s_b, v_b = back.sol(tau)
    order = np.argsort(s_b)
    v_brake, t_brake = CubicSpline(s_b[order], v_b[order]), CubicSpline(s_b[order], tau[order])

    def meets(t, y):
        return y[1] - v_brake(y[0])
    meets.terminal, meets.direction = True, 1
    fwd = solve_ivp(accelerate, (0, 100), [0.0, 0.0], events=meets, rtol=1e-11, atol=1e-13, max_step=1e-3)
    s_meet = fwd.y_events[0][0][0]
    return float(fwd.t_events[0][0] + t_brake(s_meet))


def test_varying_viscous_against_ode():
    n_pts = 801
    damping = lambda s: C * (1 + s / LENGTH)              # doubles along the path
    s = np.linspace(0.0, LENGTH, n_pts)
    r = time_optimal_bound(*viscous_line(LENGTH, M, damping(s), TAU))
    expected = ode_viscous_duration(damping, LENGTH)
    error = r.duration_s / expected - 1
    assert -1e-6 <= error <= viscous_tolerance(LENGTH, n_pts, TAU / (2 * C), expected), error
    assert r.max_limit_ratio <= 1 + 1e-6


# ----------------------------------------------------------------------------- inputs

def _good_args():
    return list(straight_line(0.3, 1.0, "acceleration", v=0.5, limit=2.0, n_pts=11)[0])


NAMES = ["s", "q1", "q2", "tau_a", "tau_b", "tau_d", "tau_g", "velocity", "acceleration", "torque"]


@pytest.mark.parametrize("name, bad", [
    ("s", lambda a: a[::-1].copy()),                        # decreasing
    ("s", lambda a: a[:2]),                                 # too short (and shapes disagree)
    ("q1", lambda a: a[:-1]),                               # one row short
    ("q2", lambda a: np.zeros((len(a), 3))),                # joints disagree with q1
    ("tau_d", lambda a: a[:, 0]),                           # 1-D
    ("tau_g", lambda a: np.where(np.ones_like(a, bool), np.nan, a)),
    ("velocity", lambda a: -a),
    ("acceleration", lambda a: np.r_[a, 1.0]),              # n + 1 limits
    ("torque", lambda a: np.zeros_like(a)),
    ("torque", lambda a: np.array([np.inf, 1.0])),
])
def test_bad_input_names_the_argument(name, bad):
    args = _good_args()
    i = NAMES.index(name)
    args[i] = bad(args[i])
    with pytest.raises(ValueError, match=rf"^{name}: expected"):
        time_optimal_bound(*args)


@pytest.mark.parametrize("kwargs, name", [
    (dict(jerk=np.array([0.0, 1.0])), "jerk"), (dict(viscous="approximate"), "viscous"),
    (dict(tol_s=0.0), "tol_s"), (dict(max_iterations=0), "max_iterations")])
def test_bad_options_name_the_option(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name}: expected"):
        time_optimal_bound(*_good_args(), **kwargs)


def test_jerk_limit_is_not_faked():
    args = _good_args()
    plain = time_optimal_bound(*args)
    r = time_optimal_bound(*args, jerk=np.array([10.0, 10.0]))
    assert r.jerk_limited_duration_s is None and "jerk" in r.jerk_note
    assert plain.jerk_limited_duration_s is None and plain.jerk_note == ""
    assert r.duration_s == plain.duration_s


def test_gravity_beyond_the_torque_limit_has_no_timing():
    args = _good_args()
    args[6] = np.full_like(args[6], 2.0)                    # tau_g = 2 N m > the torque limit
    args[9] = np.array([1.0, 1.0])
    with pytest.raises(RuntimeError, match="at rest"):
        time_optimal_bound(*args)


def test_importing_the_module_loads_neither_toppra_nor_matplotlib():
    """The project's layering (tests/test_layers.py): physics modules bring no plotting code
    into a process that imports them; toppra (which imports matplotlib.pyplot) loads on first use."""
    code = ("import sys, weld_robot.along_path.time_optimal; "
            "print(','.join(sorted(m for m in sys.modules if m.split('.')[0] in ('matplotlib', 'toppra'))))")
    root = str(Path(__file__).resolve().parents[2])          # this checkout's weld_robot first
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [root, os.environ.get("PYTHONPATH")]))}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == ""


# ----------------------------------------------------------------------------- the paper's task

@pytest.fixture(scope="module")
def paper(paper_plan):
    r, lim = paper_plan.tables.rigid, paper_plan.limits
    tables = (r.s, r.q1, r.q2, r.tau_a, r.tau_b, r.tau_d, r.tau_g)
    limits = tuple(np.asarray(x, float) for x in (lim.velocity, lim.acceleration, lim.torque))
    return tables, limits, time_optimal_bound(*tables, *limits)


@pytest.fixture(scope="module")
def drake_toppra(paper_plan):
    """Drake's own TOPP-RA (pydrake.multibody.optimization.Toppra) on the seam's joint path q(s)
    (a cubic Hermite through the rigid tables' points and slopes), joint speed and acceleration
    limits only: its profile's (t (m,), s (m,), sdot (m,), sddot (m,)) and its duration."""
    from pydrake.multibody.optimization import Toppra
    from pydrake.trajectories import PiecewisePolynomial
    r, lim = paper_plan.tables.rigid, paper_plan.limits
    path = PiecewisePolynomial.CubicHermite(r.s, r.q.T, r.q1.T)
    toppra = Toppra(path, paper_plan.dyn.plant, r.s)
    v, a = np.asarray(lim.velocity, float), np.asarray(lim.acceleration, float)
    toppra.AddJointVelocityLimit(-v, v)
    toppra.AddJointAccelerationLimit(-a, a)
    s_of_t = toppra.SolvePathParameterization()
    assert s_of_t is not None
    t = np.linspace(s_of_t.start_time(), s_of_t.end_time(), 4001)
    s = np.array([s_of_t.value(tk)[0, 0] for tk in t])
    sd = np.array([s_of_t.EvalDerivative(tk, 1)[0, 0] for tk in t])
    sdd = np.array([s_of_t.EvalDerivative(tk, 2)[0, 0] for tk in t])
    return (t, s, sd, sdd), s_of_t.end_time() - s_of_t.start_time()


def stretched_until_the_torques_hold(tables: tuple, torque: np.ndarray, profile: tuple) -> float:
    """The smallest time scale k >= 1 such that the profile (t, s, sdot, sddot) played k times
    slower (sdot / k, sddot / k^2) keeps every motor torque tau_a sddot + tau_b sdot^2 + tau_d
    sdot + tau_g within its limit (bisection): a feasible timing's duration over the profile's."""
    s_grid, _, _, ta, tb, td, tg = tables
    _, s, sd, sdd = profile
    at = lambda X: np.array([np.interp(s, s_grid, X[:, j]) for j in range(X.shape[1])]).T
    A, B, D, G = at(ta), at(tb), at(td), at(tg)
    holds = lambda k: np.all(np.abs(A * (sdd / k**2)[:, None] + B * ((sd / k) ** 2)[:, None]
                                    + D * (sd / k)[:, None] + G) <= torque)
    lo, hi = 1.0, 2.0
    while not holds(hi):
        lo, hi = hi, 2 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if holds(mid) else (mid, hi)
    return hi


def test_paper_bound_between_independent_references(paper, paper_plan, drake_toppra):
    """Drake's TOPP-RA without the torque limits is faster (a relaxation); that profile stretched
    in time until the torques hold, and the fast point's dual-S the simulation finds feasible,
    are slower (feasible timings); and drive 5's motor torque (3 N m, its viscous term) binds."""
    from weld_robot.evaluation.plan import law_on
    from weld_robot.evaluation.simulate import evaluate
    tables, (_, _, torque), r = paper
    profile, drake_s = drake_toppra
    stretched = drake_s * stretched_until_the_torques_hold(tables, torque, profile)
    m, _ = evaluate(paper_plan, [law_on(paper_plan, "double_s", 0.18, 0.8, 8.0)], hold=0.0)[0]
    assert m.feasible
    assert drake_s < r.duration_without_viscous_s * (1 + 1e-3) and r.duration_without_viscous_s < r.duration_s
    assert r.duration_s < stretched and r.duration_s < m.Ob1_s
    assert "joint 5 torque" in r.binding[0]


def test_paper_without_torque_limits_matches_drake_toppra(paper, drake_toppra):
    """Velocity and acceleration limits alone: this module's bound and Drake's own TOPP-RA on the
    same path agree to the grid's resolution."""
    tables, (v, a, _), _ = paper
    r = time_optimal_bound(*tables, v, a, np.full_like(v, 1e9))
    assert r.duration_s == pytest.approx(drake_toppra[1], rel=1e-4)


def test_paper_bound_is_reproducible(paper):
    tables, limits, r = paper
    again = time_optimal_bound(*tables, *limits)
    assert abs(again.duration_s - r.duration_s) <= 1e-3
    np.testing.assert_allclose(again.sdot, r.sdot, rtol=0, atol=1e-9)


def test_paper_profile_respects_every_limit(paper):
    """Recomputed here from sdot and the tables alone: sddot = d(sdot^2)/ds / 2 by central
    differences (the mean of the two segments' constant sddot, so within the limits if both are)."""
    (s, q1, q2, tau_a, tau_b, tau_d, tau_g), (v, a, tq), r = paper
    sd = r.sdot
    assert np.array_equal(r.s, s) and sd[0] == 0 and sd[-1] == 0 and np.all(sd[1:-1] > 0)
    sdd = np.gradient(sd * sd, s) / 2
    qd = q1 * sd[:, None]
    qdd = q1 * sdd[:, None] + q2 * (sd * sd)[:, None]
    tau = tau_a * sdd[:, None] + tau_b * (sd * sd)[:, None] + tau_d * sd[:, None] + tau_g
    tol = 1 + 1e-6
    assert np.all(np.abs(qd) <= v * tol)
    assert np.all(np.abs(qdd) <= a * tol)
    assert np.all(np.abs(tau) <= tq * tol)
    # and it rides a limit (a slower profile would not be time-optimal)
    assert max((np.abs(qd) / v).max(), (np.abs(qdd) / a).max(), (np.abs(tau) / tq).max()) > 1 - 1e-3
    # the duration is that of the profile, with sddot constant between grid points
    assert r.duration_s == pytest.approx(np.sum(2 * np.diff(s) / (sd[:-1] + sd[1:])), rel=1e-12)


def _u_interval(i, x, tables, limits):
    """sddot interval meeting every acceleration and torque limit at grid point i and x = sdot^2,
    exact viscous term (None where empty)."""
    _, q1, q2, tau_a, tau_b, tau_d, tau_g = tables
    _, a, tq = limits
    coef = np.r_[q1[i], tau_a[i]]
    rest = np.r_[q2[i] * x, tau_b[i] * x + tau_d[i] * np.sqrt(x) + tau_g[i]]
    h = np.r_[a, tq]
    if np.any((coef == 0) & (np.abs(rest) > h)):
        return None
    c, r_, hh = coef[coef != 0], rest[coef != 0], h[coef != 0]
    ends = np.stack([(hh - r_) / c, (-hh - r_) / c])
    lo, hi = ends.min(axis=0).max(), ends.max(axis=0).min()
    return (lo, hi) if lo <= hi else None


def test_paper_bound_against_phase_plane_integration(paper):
    """An independent, optimistic bound on the same grid: the maximum velocity curve (bisection on
    the exact constraints), then full acceleration forwards from rest and full braking backwards
    from rest (explicit Euler in x, sddot at the segment's start), each held under that curve.
    Every profile meeting the limits at the grid points lies below their minimum, so its duration
    can only be shorter than the bound's, and by no more than the grid's first-order error."""
    tables, limits, r = paper
    s, q1 = tables[0], tables[1]
    k = len(s)
    with np.errstate(divide="ignore"):
        x_cap = np.min((limits[0] / np.abs(q1)) ** 2, axis=1)
    mvc = np.zeros(k)
    for i in range(k):
        lo, hi = 0.0, np.sqrt(x_cap[i])
        for _ in range(50):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _u_interval(i, mid * mid, tables, limits) else (lo, mid)
        mvc[i] = lo * lo
    ds = np.diff(s)
    fwd, bwd = np.zeros(k), np.zeros(k)
    for i in range(k - 1):
        fwd[i + 1] = min(mvc[i + 1], fwd[i] + 2 * ds[i] * _u_interval(i, fwd[i], tables, limits)[1])
    for i in range(k - 1, 0, -1):
        bwd[i - 1] = min(mvc[i - 1], bwd[i] - 2 * ds[i - 1] * _u_interval(i, bwd[i], tables, limits)[0])
    sd = np.sqrt(np.minimum(fwd, bwd))
    optimistic = np.sum(2 * ds / (sd[:-1] + sd[1:]))
    assert optimistic <= r.duration_s * (1 + 1e-9)
    assert r.duration_s <= optimistic * (1 + 2e-3)

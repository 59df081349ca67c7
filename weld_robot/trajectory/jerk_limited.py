"""The fastest jerk-limited timing of a fixed path: the rest-to-rest s(t) of least duration under
Eq 58 at every s (joint speed, joint acceleration, motor torque with its viscous term) and a path
jerk limit |d3s/dt3| <= j_max.

Method (Verscheure et al. 2009's convex form, then a sequence of convex problems for the jerk, as
Debrouwere et al. and Lee et al. 2024 do).  On a grid s_0 < ... < s_N the unknowns are
x_k = sdot^2, c_k = sdot and u_k = sddot at the nodes; u is linear in s between nodes, so that
x_k+1 - x_k = (u_k + u_k+1) ds_k, and each segment lasts dt_k = 2 ds_k / (c_k + c_k+1):

* the duration sum dt_k is convex: epigraph d_k (c_k + c_k+1) >= 2 ds_k and c_k^2 <= x_k, two
  rotated second-order cones per node;
* the joint speed and acceleration and every torque term but the viscous one are linear in
  (x, u) at each node; the viscous tau_d sqrt(x) is bounded above by its tangent at the last
  iterate's speed sigma (sqrt(x) <= sigma / 2 + x / (2 sigma)) where it pushes towards a limit and
  below by c (c <= sqrt(x)) where it pulls away: both conservative;
* the jerk of segment k is (u_k+1 - u_k) / dt_k, so |u_k+1 - u_k| <= h_k(x) with
  h_k = 2 j_max ds_k / (sqrt(x_k) + sqrt(x_k+1)).  h_k is convex (one over a concave positive
  function), so its tangent plane at the last iterate lies below it: the linearised constraint is
  conservative too.

Each convex problem (a second-order cone programme, solved by Clarabel through Drake's
MathematicalProgram) is therefore an inner approximation exact at the last iterate: every iterate
meets the true constraints at the nodes and the duration never increases (the convex-concave
procedure).  It starts from the time-optimal bound's speed profile (TOPP-RA, given in
``PathLimits.warm``) or, without it, from the speed cap; it stops when the duration changes by
less than ``tol`` of itself.  The grid is uniform with geometrically refined ends (the motion
starts from rest as s ~ t^3, where a uniform grid's first segment loses time in proportion to
sqrt(segment / acceleration) at a high jerk limit).

The law: the nodes' speeds and accelerations timed by dt_k, the acceleration linear in time
between nodes (jerk constant per piece): a piecewise cubic in t with every piece's jerk
(u_k+1 - u_k) / dt_k.  Its speeds and accelerations at the nodes are the programme's exactly; its
positions drift from the nodes' by dt_k^3 jerk / 12 a piece, so the node accelerations get the
least-norm correction (fixed durations) that lands the law at rest exactly at s = L.

Guarantees: every limit carries a relative ``margin``; the returned law is checked directly at
33 samples per piece (:func:`weld_robot.trajectory.path_limits.law_ratios`, the diagram's linear
interpolation of the tables); where a piece breaks a limit, the margins at its nodes grow by the
excess and the programme is solved again (at most ``rounds`` times), and a jerk above j_max (by
round-off) is removed by stretching time by (peak / j_max)^(1/3).  A law that still breaks a
limit raises RuntimeError: what is returned meets Eq 58 at every checked sample and
|d3s/dt3| <= j_max.
"""
from __future__ import annotations

import contextlib
import dataclasses as dc
import logging
import time

import numpy as np
import scipy.sparse as sp

from weld_robot.trajectory.path_limits import PathLimits, law_ratios, piece_ratios
from weld_robot.trajectory.profile import PiecewiseProfile

__all__ = ["JerkLimitedSolution", "solve_jerk_limited", "JerkLimitedOptimum", "graded_grid"]

_SIGMA_FLOOR = 1e-3          # tangent points at least this fraction of the peak speed
_ROUNDS = 4                  # re-solves with grown margins after a failed check
_FALLBACKS = ({}, {"equilibrate_enable": False}, {"static_regularization_enable": False})


@contextlib.contextmanager
def _quiet_drake():
    """Drake's INFO lines (a solver's status it returns anyway) held back while inside."""
    log = logging.getLogger("drake")
    level = log.level
    log.setLevel(max(level, logging.WARNING))
    try:
        yield
    finally:
        log.setLevel(level)


def _options(options: dict):
    from pydrake.solvers import ClarabelSolver, SolverOptions
    out = SolverOptions()
    for name, value in options.items():
        out.SetOption(ClarabelSolver.id(), name, value)
    return out


def graded_grid(length: float, segments: int, smallest: float = 5e-6, ratio: float = 1.6) -> np.ndarray:
    """(k,) m: ``segments`` uniform segments over [0, length] with the first and the last split
    geometrically (each ``ratio`` times the next, down to ``smallest`` of the length)."""
    if not (np.isfinite(length) and length > 0) or segments < 2:
        raise ValueError(f"length = {length} m, segments = {segments}: a length > 0 and >= 2 segments expected")
    g = np.linspace(0.0, length, segments + 1)
    ends, e = [], g[1] / ratio
    while e > smallest * length:
        ends.append(e)
        e /= ratio
    ends = np.array(ends)
    return np.unique(np.concatenate([g, ends, length - ends]))


@dc.dataclass(frozen=True)
class JerkLimitedSolution:
    """The programme's nodes: s, x = sdot^2, u = sddot (k,) in m, (m/s)^2, m/s^2; its duration on
    the grid [s]; the convex solves spent and their durations (history, s)."""
    s: np.ndarray
    x: np.ndarray
    u: np.ndarray
    duration: float
    solves: int
    history: tuple[float, ...]


def _warm(limits: PathLimits, s: np.ndarray) -> np.ndarray:
    """x (k,) to start from: the time-optimal profile when given, else the speed cap."""
    if limits.warm is not None:
        return np.interp(s, limits.s, limits.warm) ** 2
    return 0.25 * np.interp(s, limits.s, np.minimum(limits.speed_cap(), 1.0))


class _Rows:
    """Sparse rows lb <= A z <= ub gathered block by block."""

    def __init__(self) -> None:
        self.r, self.rows, self.cols, self.vals, self.lb, self.ub = 0, [], [], [], [], []

    def add(self, terms, lo, hi) -> None:
        m = len(np.atleast_1d(hi if np.ndim(hi) else lo))
        for cols, vals in terms:
            self.rows.append(self.r + np.arange(m))
            self.cols.append(np.asarray(cols))
            self.vals.append(np.broadcast_to(np.asarray(vals, float), (m,)))
        self.lb.append(np.broadcast_to(np.asarray(lo, float), (m,)))
        self.ub.append(np.broadcast_to(np.asarray(hi, float), (m,)))
        self.r += m

    def matrix(self, nz: int) -> tuple:
        """(A, lb, ub) without the rows that cannot bind (every coefficient below 1e-9 of the
        bound: a joint that does not move; Clarabel stalls on them)."""
        A = sp.csr_matrix((np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols))),
                          shape=(self.r, nz))
        lb, ub = np.concatenate(self.lb), np.concatenate(self.ub)
        big = abs(A).max(axis=1).toarray().ravel()
        bound = np.minimum(np.where(np.isfinite(lb), np.abs(lb), np.inf), np.where(np.isfinite(ub), np.abs(ub), np.inf))
        keep = big > 1e-9 * np.where(np.isfinite(bound), bound, 0.0)
        return A[keep].tocsc(), lb[keep], ub[keep]


def _jerk_rows(R: _Rows, s: np.ndarray, xbar: np.ndarray, J: np.ndarray, ix: int, iu: int) -> None:
    """|u_k+1 - u_k| <= h_k(x), h_k = 2 J_k ds_k / (sqrt(x_k) + sqrt(x_k+1)), by the tangent plane
    of the convex h_k at xbar (k,): conservative (module docstring).  J: (k-1,) m/s^3 per segment."""
    ds, N = np.diff(s), len(s) - 1
    k = np.arange(N)
    root = np.sqrt(np.maximum(xbar, 0.0))
    S = np.maximum(root[:-1] + root[1:], 1e-12)
    h = 2 * J * ds / S
    with np.errstate(divide="ignore", invalid="ignore"):
        g0 = np.where(root[:-1] > 0, -h / S / (2 * root[:-1]), 0.0)
        g1 = np.where(root[1:] > 0, -h / S / (2 * root[1:]), 0.0)
    g0[0], g1[-1] = 0.0, 0.0                                        # x_0 = x_N = 0 are fixed
    rhs = h - g0 * xbar[:-1] - g1 * xbar[1:]
    for sign in (1.0, -1.0):
        R.add([(iu + k + 1, sign), (iu + k, -sign), (ix + k, -g0), (ix + k + 1, -g1)], -np.inf, rhs)


def _solve_once(s, tab, limits: PathLimits, j_max: float, xbar: np.ndarray, margin: np.ndarray, solver,
                scale: np.ndarray):
    """One convex programme linearised at xbar (k,): (x, u) (k,) or None if it failed.  The
    solver sees the unknowns divided by ``scale`` (4,) (x, c, u, dt references), all of order one."""
    from pydrake.solvers import MathematicalProgram
    K, N, n = len(s), len(s) - 1, limits.joints
    ds = np.diff(s)
    ix, ic, iu = 0, K, 2 * K
    k, kk = np.arange(N), np.arange(K)
    keep = (1 - margin)                                             # (K,) per node
    R = _Rows()
    R.add([(ix + k + 1, 1.0), (ix + k, -1.0), (iu + k, -ds), (iu + k + 1, -ds)], 0.0, np.zeros(N))
    R.add([(ix + kk, 1.0)], 0.0, tab["cap"] * keep**2)
    sig = np.sqrt(np.maximum(xbar, 0.0))
    sig = np.maximum(sig, _SIGMA_FLOOR * max(sig.max(), 1e-9))
    for j in range(n):
        A = limits.acceleration[j] * keep
        R.add([(iu + kk, tab["q1"][:, j]), (ix + kk, tab["q2"][:, j])], -A, A)
        d = tab["tau_d"][:, j]
        dp, dm = np.maximum(d, 0.0), np.minimum(d, 0.0)
        a, b, g, T = tab["tau_a"][:, j], tab["tau_b"][:, j], tab["tau_g"][:, j], limits.torque[j] * keep
        R.add([(iu + kk, a), (ix + kk, b + dp / (2 * sig)), (ic + kk, dm)], -np.inf, T - g - dp * sig / 2)
        R.add([(iu + kk, a), (ix + kk, b + dm / (2 * sig)), (ic + kk, dp)], -T - g - dm * sig / 2, np.inf)
    if np.isfinite(j_max):
        _jerk_rows(R, s, xbar, j_max * np.minimum(keep[:-1], keep[1:]), ix, iu)
    vx, vc, vu, vd = scale                                          # vx = vc^2
    prog = MathematicalProgram()
    z = prog.NewContinuousVariables(3 * K + N, "z")
    x, c, u, dt = z[:K], z[K:2 * K], z[2 * K:3 * K], z[3 * K:]
    A, lb, ub = R.matrix(len(z))
    prog.AddLinearConstraint(A @ sp.diags(np.repeat([vx, vc, vu, vd], [K, K, K, N])), lb, ub, z)
    prog.AddBoundingBoxConstraint(0.0, 0.0, np.array([x[0], x[-1], u[0], u[-1], c[0], c[-1]]))
    prog.AddBoundingBoxConstraint(0.0, np.inf, np.concatenate([x, c]))
    cone_x = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]]), np.array([0.0, 1.0, 0.0])
    for i in range(1, K - 1):                                       # x >= c^2
        prog.AddRotatedLorentzConeConstraint(*cone_x, np.array([x[i], c[i]]))
    cone_t = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0], [0.0, 0.0, 0.0]])
    for i in range(N):                                              # dt (c_k + c_k+1) >= 2 ds
        prog.AddRotatedLorentzConeConstraint(cone_t, np.array([0.0, 0.0, np.sqrt(2 * ds[i] / (vd * vc))]),
                                             np.array([dt[i], c[i], c[i + 1]]))
    prog.AddLinearCost(np.ones(N), 0.0, dt)
    for options in _FALLBACKS:                 # Clarabel's defaults, then without its equilibration or
        with _quiet_drake():                                  # regularisation (it can stall at a high
            res = solver.Solve(prog, None, _options(options))     # j_max's first tangents, which Drake
        if res.is_success():                                  # logs at INFO: the next options follow)
            break
    else:
        return None
    xs, us = np.maximum(res.GetSolution(x), 0.0) * vx, res.GetSolution(u) * vu
    xs[[0, -1]], us[[0, -1]] = 0.0, 0.0
    return xs, us


def _grid_duration(s: np.ndarray, x: np.ndarray) -> float:
    c = np.sqrt(x)
    return float(np.sum(2 * np.diff(s) / np.maximum(c[:-1] + c[1:], 1e-300)))


def first_node(limits: PathLimits, j_max: float, xbar: np.ndarray, s: np.ndarray, share: float = 0.01) -> float:
    """m: where the fastest start from rest (jerk j_max, acceleration at most the profile
    xbar's (k,) on s (k,) largest) reaches ``share`` of xbar's peak speed: the graded grid's
    smallest segment (finer would leave its first nodes' speeds below the solver's tolerance;
    coarser would cost time at a high j_max, as sqrt(segment / acceleration))."""
    v_ref = float(np.sqrt(np.max(xbar)))
    a_ref = float(max(np.max(np.abs(np.diff(xbar) / (2 * np.diff(s)))), 1e-9))
    v_t = share * v_ref
    t1 = a_ref / j_max                                   # the jerk phase's end at a_ref
    v1 = j_max * t1 * t1 / 2
    if v_t <= v1:
        t = np.sqrt(2 * v_t / j_max)
        first = j_max * t**3 / 6
    else:
        first = j_max * t1**3 / 6 + v1 * (v_t - v1) / a_ref + (v_t - v1) ** 2 / (2 * a_ref)
    return float(np.clip(first, 1e-7 * limits.length, 1e-2 * limits.length))


def solve_jerk_limited(limits: PathLimits, j_max: float, *, segments: int = 200, margin=1e-3,
                       tol: float = 1e-5, max_solves: int = 40, start: np.ndarray | None = None,
                       s: np.ndarray | None = None) -> JerkLimitedSolution:
    """The sequence of convex programmes of the module docstring on ``segments`` uniform
    segments with graded ends (:func:`first_node`), or on the grid ``s``, every limit (and j_max)
    reduced by ``margin`` (a number or (k,) per node), from ``start`` (x (k,) on that grid) or the
    limits' warm profile; without either, from the same programmes' optimum without the jerk
    limit (j_max = inf: only the viscous tangents iterated, the convex time-optimal problem).  The sequence stops when the duration changes by less than ``tol`` of
    itself, or rises (round-off), after ``max_solves``; the shortest iterate is returned.

    Raises:
        ValueError: j_max not a number > 0, a margin outside [0, 0.5).
        RuntimeError: the first programme fails (no rest-to-rest timing under the limits).
    """
    from pydrake.solvers import ClarabelSolver
    if not (isinstance(j_max, (int, float, np.floating)) and j_max > 0):
        raise ValueError(f"j_max = {j_max!r} must be a number > 0 (m/s^3; inf: no jerk limit)")
    if start is None and limits.warm is None and np.isfinite(j_max):   # no time-optimal profile given:
        rigid = solve_jerk_limited(limits, np.inf, segments=segments, margin=0.0, tol=tol,   # the convex
                                   max_solves=max_solves)                                    # one first
        limits = dc.replace(limits, warm=np.sqrt(np.interp(limits.s, rigid.s, rigid.x)))
    if s is None:
        coarse = np.linspace(0.0, limits.length, segments + 1)
        smallest = first_node(limits, float(j_max), _warm(limits, coarse), coarse) if np.isfinite(j_max) else 1e-6 * limits.length
        s = graded_grid(limits.length, segments, smallest=smallest / limits.length)
    s = np.asarray(s, float)
    m = np.broadcast_to(np.asarray(margin, float), s.shape).copy()
    if np.any(~np.isfinite(m)) or np.any(m < 0) or np.any(m >= 0.5):
        raise ValueError(f"margin = {margin!r}: a relative margin in [0, 0.5) expected")
    tab = limits.at(s)
    with np.errstate(divide="ignore"):
        tab["cap"] = np.minimum(np.min((limits.velocity / np.abs(tab["q1"])) ** 2, axis=1), 1e6)
    xbar = _warm(limits, s) if start is None else np.asarray(start, float)
    xbar = np.minimum(xbar, tab["cap"])
    v_ref = float(np.sqrt(xbar.max()))
    scale = np.array([v_ref**2, v_ref, v_ref**2 / limits.length, limits.length / (len(s) * v_ref)])
    solver, history, best, retried = ClarabelSolver(), [], None, False
    for _ in range(max_solves):
        out = _solve_once(s, tab, limits, float(j_max), xbar, m, solver, scale)
        if out is None and best is None and not retried:           # once more, linearised at a slow
            xbar, retried = 0.01 * xbar, True                      # profile (tangents that admit rest)
            continue
        if out is None:
            if best is None:
                raise RuntimeError(f"no rest-to-rest timing found under the limits at j_max = {j_max:g} m/s^3")
            break                                                  # keep the best iterate
        T = _grid_duration(s, out[0])
        history.append(T)
        if best is None or T < best[0]:
            best = (T, out)
        xbar = out[0]
        if len(history) > 1 and history[-2] - T <= tol * T:
            break
    T, (x, u) = best
    return JerkLimitedSolution(s, x, u, T, len(history), tuple(history))


def _profile(s: np.ndarray, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The nodes as a piecewise cubic in t landing at rest at s[-1]: breaks (K,), coeffs (K-1, 4).

    Each piece lasts dt_k = 2 ds_k / (c_k + c_k+1) and its acceleration runs linearly from u_k to
    u_k+1; speeds and positions are integrated from rest.  The speed and position they reach at
    the end miss 0 and s[-1] by the round-off of the programme and the pieces' drift
    (dt^3 jerk / 12 each); two smooth corrections of the accelerations, sin(pi t / T) and
    sin(2 pi t / T) (zero at both ends), remove both misses exactly, changing the jerk by at
    most 2 pi / T times their amplitude."""
    c = np.sqrt(x)
    dt = 2 * np.diff(s) / (c[:-1] + c[1:])
    t = np.r_[0.0, np.cumsum(dt)]

    def ends(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Node speeds and positions (K,) of node accelerations a (K,), and the jerks (K-1,)."""
        v = np.r_[0.0, np.cumsum((a[:-1] + a[1:]) * dt / 2)]
        q = np.r_[0.0, np.cumsum(v[:-1] * dt + (2 * a[:-1] + a[1:]) * dt**2 / 6)]
        return v, q, np.diff(a) / dt

    basis = np.sin(np.pi * np.outer([1.0, 2.0], t / t[-1]))
    v, q, _ = ends(u)
    M = np.array([[ends(b)[0][-1], ends(b)[1][-1]] for b in basis]).T      # (2 misses, 2 corrections)
    u = u + np.linalg.solve(M, np.array([-v[-1], s[-1] - q[-1]])) @ basis
    v, q, jerk = ends(u)
    coeffs = np.stack([q[:-1], v[:-1], u[:-1] / 2, jerk / 6], axis=1)
    return t, coeffs


def _stretched(breaks: np.ndarray, coeffs: np.ndarray, factor: float) -> tuple[np.ndarray, np.ndarray]:
    """The law played ``factor`` times slower: t -> factor t (speed / factor, jerk / factor^3)."""
    return breaks * factor, coeffs / factor ** np.arange(coeffs.shape[1])


class JerkLimitedOptimum(PiecewiseProfile):
    """The rest-to-rest law from 0 to the path's end of least duration under Eq 58 (``limits``)
    and |d3s/dt3| <= j_max (module docstring), checked directly and backed off until it holds.

    Args:
        limits: Eq 58 along the path (:class:`PathLimits`; its ``warm`` profile, the time-optimal
            bound's, starts the solver).
        j_max: the path jerk limit, m/s^3 (> 0).
        segments: uniform segments of the solver's grid (its ends refined), >= 8.
        margin: the relative margin on every limit and on j_max, in [0, 0.1).
        tol: relative change of the duration that ends the sequence of convex problems.

    Attributes:
        j_max, margin; solution (the last :class:`JerkLimitedSolution`); ratios (the law's largest
        |quantity| / limit, its peak jerk and least speed: :func:`law_ratios`); rounds (solves
        with grown margins, 1 if the first law held); stretch (the time factor that removed a
        jerk above j_max, 1 if none); computed_in_s (wall time, s); v_lim, a_lim (peak speed m/s
        and |acceleration| m/s^2).
    Raises:
        ValueError: a bad j_max, segments, margin or tol (naming the value).
        RuntimeError: no law found that meets the limits.
    """

    def __init__(self, limits: PathLimits, j_max: float, *, segments: int = 200, margin: float = 1e-3,
                 tol: float = 1e-5) -> None:
        begin = time.perf_counter()
        if not isinstance(limits, PathLimits):
            raise ValueError(f"limits: expected a PathLimits, got {type(limits).__name__}")
        if not (isinstance(j_max, (int, float, np.floating)) and np.isfinite(j_max) and j_max > 0):
            raise ValueError(f"j_max = {j_max!r} must be a finite number > 0 (m/s^3)")
        if not (isinstance(segments, (int, np.integer)) and segments >= 8):
            raise ValueError(f"segments = {segments!r} must be an integer >= 8")
        if not (isinstance(margin, (int, float, np.floating)) and 0 <= margin < 0.1):
            raise ValueError(f"margin = {margin!r} must be a number in [0, 0.1)")
        if not (isinstance(tol, (int, float, np.floating)) and 0 < tol < 0.1):
            raise ValueError(f"tol = {tol!r} must be a number in (0, 0.1)")
        self.q0, self.q1, self.v0, self.v1 = 0.0, limits.length, 0.0, 0.0
        self.j_max, self.margin = float(j_max), float(margin)
        s, node_margin, start = None, float(margin), None
        for rounds in range(1, _ROUNDS + 2):
            sol = solve_jerk_limited(limits, self.j_max, segments=int(segments), s=s, margin=node_margin, tol=tol,
                                     start=start)
            s, node_margin = sol.s, np.broadcast_to(node_margin, sol.s.shape).copy()
            breaks, coeffs = _profile(sol.s, sol.x, sol.u)
            peak = float(np.abs(6 * coeffs[:, 3]).max())
            stretch = max(1.0, (peak / self.j_max) ** (1 / 3) * (1 + 1e-12))
            self.breaks, self.coeffs = _stretched(breaks, coeffs, stretch)
            excess = piece_ratios(self, limits)[0].max(axis=1) - 1.0
            if excess.max() <= 0:
                break
            grow = np.maximum(excess, 0.0) + margin                  # at both nodes of each offending piece
            bad = excess > 0
            node_margin[:-1][bad] += grow[bad]
            node_margin[1:][bad] += grow[bad]
            start = sol.x
        else:
            raise RuntimeError(f"the jerk-limited law at j_max = {j_max:g} m/s^3 still breaks a limit by "
                               f"{excess.max():.2e} after {_ROUNDS} re-solves with grown margins")
        self.solution, self.rounds, self.stretch = sol, rounds, stretch
        self.ratios = law_ratios(self, limits)
        self.computed_in_s = time.perf_counter() - begin
        _, v, a, _ = self.evaluate(np.linspace(0.0, self.duration, 2001))
        self.v_lim, self.a_lim = float(v.max()), float(np.abs(a).max())

    def details(self) -> dict:
        """How the law was solved (candidate.json's ``jerk_limited``)."""
        return {"jerk_limited": {"j_max_m_s3": self.j_max, "convex_solves": self.solution.solves,
                                 "grid_points": len(self.solution.s), "margin": self.margin, "rounds": self.rounds,
                                 "time_stretch": self.stretch, "computed_in_s": self.computed_in_s,
                                 "peak_speed_m_s": self.v_lim, "peak_acceleration_m_s2": self.a_lim,
                                 "largest_limit_ratios": {k: self.ratios[k] for k in ("speed", "acceleration", "torque")},
                                 "peak_jerk_m_s3": self.ratios["jerk"]}}


_CACHE: dict = {}          # per process: (path digest, j_max) -> JerkLimitedOptimum
_CACHED = 64


def optimum(limits: PathLimits, j_max: float) -> JerkLimitedOptimum:
    """:class:`JerkLimitedOptimum` on ``limits`` at ``j_max`` m/s^3 with the default settings,
    kept per process (the last 64): an optimiser that meets the same j_max again, or a study
    that times several families at one point, solves it once."""
    key = (limits.key(), float(j_max))
    law = _CACHE.pop(key, None)
    if law is None:
        law = JerkLimitedOptimum(limits, j_max)
        if len(_CACHE) >= _CACHED:
            _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = law
    return law

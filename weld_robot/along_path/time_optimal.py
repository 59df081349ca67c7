"""The time-optimal timing of a fixed path: the shortest duration any timing law along it can have.

Every timing law moves along the same path s in [0, L] (metres along the seam); with the path
tabulated at grid points s_k, a timing is its speed profile sdot(s), and its motion is

    qdot = q'(s) sdot,   qddot = q'(s) sddot + q''(s) sdot^2,
    tau_m = tau_a(s) sddot + tau_b(s) sdot^2 + tau_d(s) sdot + tau_g(s)     (motor side).

In x = sdot^2 and u = sddot (so that dx/ds = 2u) a joint speed limit is a bound on x, and a joint
acceleration limit and every torque term but the viscous one are linear in (u, x): the canonical
form that TOPP-RA (Pham & Pham 2018, the ``toppra`` package) solves on the grid.  The viscous term
tau_d sdot = tau_d sqrt(x) is not linear in x.  It is replaced by its tangent at a reference speed
sigma(s),

    tau_d sqrt(x)  ~  tau_d (sigma / 2 + x / (2 sigma)),

exact in value and slope at x = sigma^2, and sigma is iterated to a fixed point, where the profile
meets the exact constraint.  Where the viscous torque pushes a drive towards the limit it bounds,
the tangent lies above sqrt(x): a conservative replacement for every x.  Where it pulls the drive
away from that limit (viscous braking), the tangent is optimistic away from sigma.  The iteration
first keeps only the conservative part (the braking help dropped, sqrt(x) >= 0): every iterate is
then feasible under the exact limits and under the next tangent, so the profiles rise
monotonically to that problem's optimum; ``viscous="exact"`` then adds the braking side's tangent
and iterates on (Newton's iteration on sqrt(x)) to the exact bound.

Discretisation: TOPP-RA's first-order interpolation scheme, u constant between grid points (x
linear in s) and every limit imposed at both ends of every segment, so the profile is feasible at
every grid point whichever segment's u is taken.  The duration is exact for that profile,
dt = 2 ds / (sdot_k + sdot_k+1) on each segment.  Where a limit moves with speed (the viscous
torque) the profile lags the continuous optimum by about a grid step along each speed transient:
the duration is then above the continuous minimum by O(ds ln(L / ds)) (docs/results.md gives it
on the paper's seam), and never below it.

toppra is imported on first use, not with this module: importing it imports matplotlib.pyplot.
"""
from __future__ import annotations

import dataclasses as dc
import functools
import importlib.metadata
import time
from types import SimpleNamespace

import numpy as np

from weld_robot.trajectory.path_limits import finite_array

__all__ = ["TimeOptimalBound", "time_optimal_bound", "limit_ratios", "max_speed_curve", "speed_cap"]

METHOD = (f"TOPP-RA (toppra {importlib.metadata.version('toppra')}: controllable sets and greedy "
          "forward pass, seidel LP solver, interpolation discretisation)")
_X_CAP = 1e12            # (m/s)^2: the bound on x where no joint moves (toppra needs a finite box)
_SIGMA_FLOOR = 1e-9      # m/s: the tangent point where the reference speed is zero (the ends)
_ROUNDOFF = 1e-10        # (m/s)^2: round-off allowed at the edge of a controllable set
_RETRIES = 10            # forward-pass retries at a stage, each lowering the state by round-off
_JERK_NOTE = ("TOPP-RA cannot impose a jerk limit: jerk involves d(sddot)/ds, outside its canonical "
              "second-order form a u + b x + c; duration_s is a lower bound on the jerk-limited minimum time")


@dc.dataclass(frozen=True)
class TimeOptimalBound:
    """The minimum-time rest-to-rest timing of the path under joint speed, acceleration and
    motor torque limits.

    Attributes:
        duration_s: minimum time from rest to rest [s].
        s: (k,) path positions [m] (the input grid).
        sdot: (k,) the time-optimal path speed at s [m/s]; zero at both ends.  sddot is constant
            between grid points, (sdot_k+1^2 - sdot_k^2) / (2 (s_k+1 - s_k)).
        binding: which limit binds where, longest stretches first, e.g.
            ``"joint 5 torque: s in [0.0047, 0.2024] m (95% of the path)"`` (joints from 1).
        viscous: how the first-order (viscous) torque term was handled.
        iterations: TOPP-RA solves spent on the viscous term (0 when tau_d = 0).
        computed_in_s: wall time of the call [s].
        method: the algorithm and package.
        duration_without_viscous_s: the same bound with tau_d = 0 [s] (the viscous term's effect).
        max_limit_ratio: the largest |quantity| / limit of the returned profile under the exact
            constraints (viscous term included) over every joint, limit and grid point (1: on a
            limit; above 1 by the iteration's residual at most).
        jerk_limited_duration_s: a jerk-limited minimum time [s], or None when not computed.
        jerk_note: why ``jerk_limited_duration_s`` is None (empty when no jerk limit was asked).
    """
    duration_s: float
    s: np.ndarray
    sdot: np.ndarray
    binding: tuple[str, ...]
    viscous: str
    iterations: int
    computed_in_s: float
    method: str
    duration_without_viscous_s: float
    max_limit_ratio: float
    jerk_limited_duration_s: float | None = None
    jerk_note: str = ""


# ----------------------------------------------------------------------------- input checks

def _check_inputs(s, tables: dict, limits: dict, jerk) -> tuple[np.ndarray, dict, dict]:
    """The inputs as float arrays of agreeing shapes, or ValueError naming the bad one."""
    s = finite_array("s", s, "a strictly increasing grid (k,) m, k >= 3")
    if s.ndim != 1 or len(s) < 3:
        raise ValueError(f"s: expected a strictly increasing grid (k,) m with k >= 3 points, got shape {s.shape}")
    if np.any(np.diff(s) <= 0):
        raise ValueError("s: expected a strictly increasing grid (k,) m, got a non-increasing step")
    k = len(s)
    n = np.shape(tables["q1"])[1] if np.ndim(tables["q1"]) == 2 else None
    out = {}
    for name, value in tables.items():
        form = f"an array (k, n) = ({k}, {n if n is not None else 'n'}) matching s and q1"
        arr = finite_array(name, value, form)
        if arr.ndim != 2 or arr.shape[0] != k or arr.shape[1] < 1 or (n is not None and arr.shape[1] != n):
            raise ValueError(f"{name}: expected {form}, got shape {arr.shape}")
        out[name] = arr
    n = out["q1"].shape[1]
    lims = {}
    for name, value in limits.items():
        form = f"positive limits (n,) = ({n},)"
        arr = finite_array(name, value, form)
        if arr.shape != (n,) or np.any(arr <= 0):
            raise ValueError(f"{name}: expected {form}, got {arr.tolist()}")
        lims[name] = arr
    if jerk is not None:
        form = f"None or positive limits (n,) = ({n},) rad/s^3"
        arr = finite_array("jerk", jerk, form)
        if arr.shape != (n,) or np.any(arr <= 0):
            raise ValueError(f"jerk: expected {form}, got {arr.tolist()}")
    return s, out, lims


# ----------------------------------------------------------------------------- TOPP-RA plumbing

@functools.cache
def _toppra() -> SimpleNamespace:
    """toppra's algorithm and this module's three adapters to it, built on first use: importing
    toppra imports matplotlib.pyplot (its plotting helpers), which a physics module should not
    bring into every process that merely imports it (the project's layering)."""
    from toppra.algorithm import TOPPRA
    from toppra.constraint import DiscretizationType, LinearConstraint, canlinear_colloc_to_interpolate
    from toppra.interpolator import AbstractGeometricPath

    class _GridPath(AbstractGeometricPath):
        """The path as TOPP-RA's algorithm sees it: only its interval and dimension (every
        constraint here comes tabulated, so the path is never evaluated)."""

        def __init__(self, s: np.ndarray, dof: int) -> None:
            self._interval = np.array([s[0], s[-1]], float)
            self._dof = dof

        def __call__(self, path_positions, order: int = 0):
            raise NotImplementedError("the path is tabulated: its constraints come grid point by grid point")

        @property
        def dof(self) -> int:
            return self._dof

        @property
        def path_interval(self) -> np.ndarray:
            return self._interval

    class _Tabulated(LinearConstraint):
        """TOPP-RA's canonical linear constraint given grid point by grid point:
        a_i u + b_i x + c_i <= h row-wise, a, b, c (k, m), h (m,)."""

        def __init__(self, a: np.ndarray, b: np.ndarray, c: np.ndarray, h: np.ndarray) -> None:
            super().__init__()
            self.a, self.b, self.c, self.h = a, b, c, h
            self.dof = a.shape[1]
            self.identical = True
            self.set_discretization_type(DiscretizationType.Interpolation)
            self._format_string = f"    Tabulated: {a.shape[1]} rows at {a.shape[0]} grid points\n"

        def compute_constraint_params(self, path, gridpoints):
            if len(gridpoints) != self.a.shape[0]:
                raise ValueError(f"gridpoints: expected the constraint's {self.a.shape[0]} points, "
                                 f"got {len(gridpoints)}")
            return canlinear_colloc_to_interpolate(self.a, self.b, self.c, np.eye(len(self.h)), self.h,
                                                   None, None, gridpoints, identical=True)

    class _SpeedCap(LinearConstraint):
        """TOPP-RA's bound on x = sdot^2 alone, 0 <= x <= x_max_i, x_max (k,) (m/s)^2.  A constraint
        of its own: toppra's seidel wrapper ignores the x bound of a constraint that has rows."""

        def __init__(self, x_max: np.ndarray) -> None:
            super().__init__()
            self.xbound = np.column_stack([np.zeros_like(x_max), x_max])
            self.dof = 1
            self._format_string = f"    Speed cap at {len(x_max)} grid points\n"

        def compute_constraint_params(self, path, gridpoints):
            if len(gridpoints) != len(self.xbound):
                raise ValueError(f"gridpoints: expected the constraint's {len(self.xbound)} points, "
                                 f"got {len(gridpoints)}")
            return None, None, None, None, None, None, self.xbound

    return SimpleNamespace(TOPPRA=TOPPRA, GridPath=_GridPath, Tabulated=_Tabulated, SpeedCap=_SpeedCap)


def _solve(s: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray, h: np.ndarray,
           x_max: np.ndarray) -> np.ndarray:
    """The time-optimal x = sdot^2 (k,) (m/s)^2 from rest to rest under a u + b x + c <= h
    (a, b, c (k, m), h (m,)) and x <= x_max (k,).  RuntimeError if TOPP-RA finds none.

    TOPP-RA's backward pass (its controllable sets K_i) and its greedy forward pass, the largest
    u at each stage whose next state stays controllable.  The forward pass calls toppra's stage
    problem directly: toppra's ``compute_parameterization`` also lowers every next state by 1e-4
    of itself (a guard against its solvers' round-off); here a next state is only clipped into
    K_i+1."""
    tp = _toppra()
    algo = tp.TOPPRA([tp.SpeedCap(x_max), tp.Tabulated(a, b, c, h)], tp.GridPath(s, a.shape[1]), gridpoints=s,
                     solver_wrapper="seidel")
    K = algo.compute_controllable_sets(0.0, 0.0)
    if not np.all(np.isfinite(K)) or K[0, 0] > _ROUNDOFF:
        raise RuntimeError("TOPP-RA found no rest-to-rest timing: the path is not controllable from rest")
    solver, deltas = algo.solver_wrapper, np.diff(s)
    x = np.zeros(len(s))
    g = np.zeros(solver.get_no_vars())
    g[1] = -1.0
    solver.setup_solver()
    try:
        for i in range(len(s) - 1):
            g[0] = -2 * deltas[i]                                   # maximise x_i+1 = x_i + 2 ds u
            xi = x[i]
            for _ in range(_RETRIES):
                u = solver.solve_stagewise_optim(i, None, g, xi, xi, K[i + 1, 0], K[i + 1, 1])[0]
                if np.isfinite(u):
                    break
                xi = max(xi - _ROUNDOFF, (1 - 1e-9) * xi)           # round-off at the edge of K_i
            else:
                raise RuntimeError(f"TOPP-RA's forward pass failed at grid point {i} of {len(s)}")
            x[i] = xi
            x[i + 1] = min(K[i + 1, 1], max(K[i + 1, 0], xi + 2 * deltas[i] * u))
    finally:
        solver.close_solver()
    return x


# ----------------------------------------------------------------------------- the constraints

def speed_cap(q1: np.ndarray, velocity: np.ndarray) -> np.ndarray:
    """The joint speed limits as a bound on x = sdot^2, min_j (v_j / |q'_j|)^2: (k,) (m/s)^2
    (capped at 1e12 where no joint moves).

    q1: (k, n) rad/m; velocity: (n,) rad/s."""
    with np.errstate(divide="ignore"):
        cap = np.min((velocity / np.abs(q1)) ** 2, axis=1)
    return np.minimum(cap, _X_CAP)


def max_speed_curve(q1: np.ndarray, q2: np.ndarray, tau_a: np.ndarray, tau_b: np.ndarray, tau_d: np.ndarray,
                    tau_g: np.ndarray, acceleration: np.ndarray, torque: np.ndarray, x_max: np.ndarray,
                    bisections: int = 60) -> np.ndarray:
    """The largest path speed (k,) m/s at each grid point at which some sddot meets every joint
    acceleration and motor torque limit (the exact constraints, viscous term included) with
    sdot^2 <= x_max (k,) (m/s)^2: the maximum velocity curve, by bisection in sdot.

    The tables are (k, n) and the limits (n,) as in :func:`time_optimal_bound`.  RuntimeError
    if a grid point admits no state at rest (the gravity torque alone beyond a limit)."""
    coef = np.concatenate([q1, tau_a], axis=1)                              # (k, 2n): each row's sddot factor
    h = np.concatenate([acceleration, torque])
    moves = coef != 0

    def feasible(sd: np.ndarray) -> np.ndarray:
        x = (sd * sd)[:, None]
        rest = np.concatenate([q2 * x, tau_b * x + tau_d * sd[:, None] + tau_g], axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            ends = np.stack([(h - rest) / coef, (-h - rest) / coef])       # sddot where each row meets +h, -h
        lo = np.where(moves, ends.min(axis=0), -np.inf).max(axis=1)
        hi = np.where(moves, ends.max(axis=0), np.inf).min(axis=1)
        return np.all(moves | (np.abs(rest) <= h), axis=1) & (lo <= hi)

    rest_ok = feasible(np.zeros(len(x_max)))
    if not np.all(rest_ok):
        bad = np.flatnonzero(~rest_ok)
        raise RuntimeError(f"no state at rest meets the limits at {len(bad)} of {len(x_max)} grid points "
                           f"(first: index {bad[0]}): a torque at rest (gravity) exceeds its limit")
    lo, hi = np.zeros(len(x_max)), np.sqrt(x_max)
    top = feasible(hi)
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        ok = feasible(mid)
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    return np.where(top, np.sqrt(x_max), lo)


def _rows(t: dict, lim: dict, sigma: np.ndarray | None, braking: bool) -> tuple[np.ndarray, ...]:
    """One-sided rows a u + b x + c <= h of the acceleration and torque limits, the viscous term
    replaced by its tangent at sigma (k,) m/s (None: left out).  ``braking``: also where the
    viscous torque pulls away from the limit (else that side drops it, conservatively).

    Returns a, b, c (k, 4n) and h (4n,): rows +qddot, -qddot, +tau_m, -tau_m."""
    d = t["tau_d"] if sigma is not None else np.zeros_like(t["tau_d"])
    sg = np.maximum(sigma, _SIGMA_FLOOR)[:, None] if sigma is not None else np.ones((len(d), 1))
    d_up, d_lo = (d, d) if braking else (np.maximum(d, 0.0), np.minimum(d, 0.0))
    z = np.zeros_like(d)
    a = np.hstack([t["q1"], -t["q1"], t["tau_a"], -t["tau_a"]])
    b = np.hstack([t["q2"], -t["q2"], t["tau_b"] + d_up / (2 * sg), -(t["tau_b"] + d_lo / (2 * sg))])
    c = np.hstack([z, z, t["tau_g"] + d_up * sg / 2, -(t["tau_g"] + d_lo * sg / 2)])
    h = np.concatenate([lim["acceleration"], lim["acceleration"], lim["torque"], lim["torque"]])
    return a, b, c, h


def limit_ratios(s: np.ndarray, sdot: np.ndarray, q1: np.ndarray, q2: np.ndarray, tau_a: np.ndarray,
                 tau_b: np.ndarray, tau_d: np.ndarray, tau_g: np.ndarray, velocity: np.ndarray,
                 acceleration: np.ndarray, torque: np.ndarray) -> np.ndarray:
    """|quantity| / limit (3, k, n) of a speed profile sdot (k,) m/s on the grid s (k,) m, for
    [joint speed, joint acceleration, motor torque] (exact constraints, viscous term included).

    sddot is constant on each segment, (x_k+1 - x_k) / (2 ds) with x = sdot^2; each grid point
    takes the worse of its two segments' values."""
    x = sdot * sdot
    u = np.diff(x) / (2 * np.diff(s))
    out = np.zeros((3,) + q1.shape)
    out[0] = np.abs(q1 * sdot[:, None]) / velocity
    for uu in (np.r_[u, u[-1]], np.r_[u[0], u]):                      # the segment after, before
        acc = np.abs(q1 * uu[:, None] + q2 * x[:, None]) / acceleration
        tau = np.abs(tau_a * uu[:, None] + tau_b * x[:, None] + tau_d * sdot[:, None] + tau_g) / torque
        out[1], out[2] = np.maximum(out[1], acc), np.maximum(out[2], tau)
    return out


def _duration(s: np.ndarray, sdot: np.ndarray) -> float:
    """Time [s] of a profile sdot (k,) m/s on s (k,) m with sddot constant between grid points."""
    return float(np.sum(2 * np.diff(s) / (sdot[:-1] + sdot[1:])))


def _binding(s: np.ndarray, ratios: np.ndarray, tol: float = 1e-3, shown: int = 4) -> tuple[str, ...]:
    """The limits the profile rides (ratio >= 1 - tol) as stretches of the path, longest first,
    at most ``shown`` of them.  ratios: (3, k, n) from :func:`limit_ratios`."""
    names = ("speed", "acceleration", "torque")
    _, k, n = ratios.shape
    flat = ratios.transpose(1, 0, 2).reshape(k, -1)                    # (k, 3n): quantity-major
    best = np.argmax(flat, axis=1)
    label = np.where(flat[np.arange(k), best] >= 1 - tol, best, -1)
    runs = [(r[0], r[-1]) for r in np.split(np.arange(k), np.flatnonzero(np.diff(label)) + 1) if label[r[0]] >= 0]
    runs.sort(key=lambda r: s[r[0]] - s[r[1]])
    lines = []
    for i, j in runs[:shown]:
        quantity, joint = divmod(int(label[i]), n)
        lines.append(f"joint {joint + 1} {names[quantity]}: s in [{s[i]:.4f}, {s[j]:.4f}] m "
                     f"({100 * (s[j] - s[i]) / (s[-1] - s[0]):.0f}% of the path)")
    if len(runs) > shown:
        lines.append(f"... and {len(runs) - shown} shorter stretches")
    return tuple(lines) if lines else (f"no limit within {tol:g} of binding",)


# ----------------------------------------------------------------------------- the bound

def time_optimal_bound(s, q1, q2, tau_a, tau_b, tau_d, tau_g, velocity, acceleration, torque, *,
                       jerk=None, viscous: str = "exact", tol_s: float = 1e-6,
                       max_iterations: int = 60) -> TimeOptimalBound:
    """Minimum time from rest to rest along the tabulated path under the per-joint limits
    |qdot| <= velocity, |qddot| <= acceleration and |tau_m| <= torque.

    Args:
        s: (k,) path positions [m], strictly increasing, k >= 3.
        q1, q2: (k, n) dq/ds [rad/m] and d2q/ds2 [rad/m^2] at s.
        tau_a, tau_b, tau_d, tau_g: (k, n) motor-side torque coefficients at s, so that
            tau_m = tau_a sddot + tau_b sdot^2 + tau_d sdot + tau_g, in N m per m/s^2, per
            (m/s)^2, per m/s, and N m.
        velocity, acceleration, torque: (n,) positive limits [rad/s, rad/s^2, N m].
        jerk: None or (n,) positive joint jerk limits [rad/s^3].  TOPP-RA cannot impose a jerk
            limit (jerk involves d(sddot)/ds, a third-order quantity outside its canonical
            second-order form), so with a jerk limit the result carries
            ``jerk_limited_duration_s=None`` and the reason; ``duration_s`` is then a lower bound
            on the jerk-limited minimum time.
        viscous: "exact" (the viscous term's tangent iterated to a fixed point on both sides: the
            exact constraint at convergence) or "conservative" (only where the viscous torque
            pushes towards a limit, its braking help dropped: every iterate feasible, the
            duration an upper bound of the exact one).
        tol_s: the iteration stops when the duration changes by less than this [s].
        max_iterations: at most this many TOPP-RA solves on the viscous term.

    Returns:
        The bound, its speed profile and what binds where (:class:`TimeOptimalBound`).

    Raises:
        ValueError: an argument of the wrong shape, non-finite, or a non-positive limit.
        RuntimeError: no rest-to-rest timing exists under the limits (e.g. the gravity torque
            alone beyond a torque limit), or the viscous iteration did not settle.
    """
    _toppra()                                   # imported once, outside the timing
    start = time.perf_counter()
    if viscous not in ("exact", "conservative"):
        raise ValueError(f"viscous: expected 'exact' or 'conservative', got {viscous!r}")
    if not (np.isscalar(tol_s) and np.isfinite(tol_s) and tol_s > 0):
        raise ValueError(f"tol_s: expected a positive tolerance in seconds, got {tol_s!r}")
    if not (isinstance(max_iterations, (int, np.integer)) and max_iterations >= 1):
        raise ValueError(f"max_iterations: expected a positive integer, got {max_iterations!r}")
    s, t, lim = _check_inputs(s, dict(q1=q1, q2=q2, tau_a=tau_a, tau_b=tau_b, tau_d=tau_d, tau_g=tau_g),
                              dict(velocity=velocity, acceleration=acceleration, torque=torque), jerk)
    x_max = speed_cap(t["q1"], lim["velocity"])
    cap = max_speed_curve(t["q1"], t["q2"], t["tau_a"], t["tau_b"], t["tau_d"], t["tau_g"],
                          lim["acceleration"], lim["torque"], x_max)

    x = _solve(s, *_rows(t, lim, None, braking=True), x_max)
    rigid = _duration(s, np.sqrt(x))
    duration, iterations, text = rigid, 0, "none: tau_d = 0 along the path"
    if np.any(t["tau_d"] != 0):
        x, duration, iterations, change = _viscous_fixed_point(s, t, lim, x_max, cap, np.sqrt(x), viscous,
                                                               tol_s, int(max_iterations))
        text = (("exact" if viscous == "exact" else "conservative (the viscous torque's braking help dropped)")
                + f": tangent of tau_d sqrt(x) iterated to a fixed point, duration settled to {tol_s:.0e} s "
                  f"(last change {change:.1e} s, {iterations} TOPP-RA solves)")
    sdot = np.sqrt(x)
    ratios = limit_ratios(s, sdot, t["q1"], t["q2"], t["tau_a"], t["tau_b"], t["tau_d"], t["tau_g"],
                          lim["velocity"], lim["acceleration"], lim["torque"])
    return TimeOptimalBound(duration_s=duration, s=s, sdot=sdot, binding=_binding(s, ratios), viscous=text,
                            iterations=iterations, computed_in_s=time.perf_counter() - start, method=METHOD,
                            duration_without_viscous_s=rigid, max_limit_ratio=float(ratios.max()),
                            jerk_limited_duration_s=None, jerk_note="" if jerk is None else _JERK_NOTE)


def _solve_tangent(s: np.ndarray, t: dict, lim: dict, x_max: np.ndarray, sigma: np.ndarray, braking: bool,
                   halvings: int = 40) -> tuple[np.ndarray, int]:
    """TOPP-RA with the viscous tangent at sigma (k,) m/s: (x (k,), solves).  Where the tangent
    point is so high that the tangent's offset tau_d sigma / 2 leaves no state near rest, the
    tangent point is halved (a lower tangent point only narrows the states far from it)."""
    for attempt in range(1, halvings + 1):
        try:
            return _solve(s, *_rows(t, lim, sigma, braking), x_max), attempt
        except RuntimeError:
            sigma = 0.5 * sigma
    raise RuntimeError(f"TOPP-RA found no rest-to-rest timing with the viscous tangent point halved {halvings} times")


def _viscous_fixed_point(s: np.ndarray, t: dict, lim: dict, x_max: np.ndarray, cap: np.ndarray, rigid: np.ndarray,
                         viscous: str, tol_s: float, max_iterations: int) -> tuple[np.ndarray, float, int, float]:
    """Iterate the viscous term's tangent point to a fixed point: (x (k,), duration [s], solves,
    last change [s]).

    First without the braking side, from the viscous-free optimum ``rigid`` (k,) m/s (above that
    problem's optimum, whose constraints are tighter): each profile is feasible under the exact
    limits and under the next tangent, so the profiles rise.  Then, for ``viscous="exact"``, with
    the braking side's tangent too, from that fixed point.  No tangent point exceeds the maximum
    velocity curve ``cap`` (k,) m/s."""
    reference, solves, change, duration = np.minimum(rigid, cap), 0, np.inf, np.inf
    for braking in (False, True)[: 2 if viscous == "exact" else 1]:
        previous = np.inf
        while True:
            x, n = _solve_tangent(s, t, lim, x_max, np.minimum(reference, cap), braking)
            solves += n
            duration = _duration(s, np.sqrt(x))
            change, previous, reference = abs(duration - previous), duration, np.sqrt(x)
            if change < tol_s:
                break
            if solves >= max_iterations:
                raise RuntimeError(f"the viscous fixed point did not settle in {max_iterations} TOPP-RA solves "
                                   f"(last change {change:.2e} s, tolerance {tol_s:.0e} s)")
    return x, duration, solves, change

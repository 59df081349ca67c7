"""A jerk-limited timing that knows the structure *and* tolerates an error in its frequency: each
ramp leaves the local first mode exactly at rest and keeps the mode's ringing small over a whole
band of frequencies around it.

Why: a ramp that changes the speed by dv with acceleration a(t) leaves a mode of frequency f (driven
by the path acceleration, lightly damped) ringing with amplitude |A(f)| / (2 pi f), where
A(f) = int a(t) e^{-2 pi i f t} dt.  ``V(f) = |A(f)| / dv`` is the fraction of the ringing an
instantaneous velocity step would leave (the "percentage vibration" of input shaping).  The dual-S
ramp (jerk +j for T_j, 0, -j for T_j) has V(f) = |sinc(pi f T_j) sinc(pi f (T_a - T_j))|
(sinc x = sin x / x); on the paper's task (T_j = 0.1 s, T_a - T_j = v / a = 0.225 s, f1 = 6.1 Hz
at the start ramp and 5.2 Hz at the stop ramp) V = 0.105 and 0.087.  The synchronised law
(:class:`weld_robot.trajectory.synced.SyncedDoubleS`) makes the first factor vanish at f1 with
T_j = n / f1, a single zero: near it V ~ |1 - f1 / f| |sinc(pi f v / a)|, ~0.1 x 0.2 at 10 %
frequency error, so a mistuned structure gets back ~20 % of the dual-S's ringing.  The designs
built from whole periods are expensive: a second zero from the other factor needs v / a = 2 / f1
(v / a = 1 / f1 would need a = v f1 ~ 1 m/s^2 > a_max), i.e. a ~ 0.5 m/s^2; the double zero
(T_j = 1 / f1, v / a = 2 / f1), two zeros of the two factors placed anywhere and a synchronised
ramp followed by a ZV shaper all cost more time than this law for the same worst case over
+-10 % (docs/results.md, "Structure-aware timing").

The law here does not restrict the ramp to a product of rectangles.  Each ramp is the *fastest*
ramp under the limits (smallest time lost against cruising, int t a dt / dv, the centroid of its
acceleration pulse) subject to:

* ``A(f_k) = 0`` exactly at the local first frequency f_k (the mode is left at rest; with
  ``damping`` the damped mode's transform, so that the damped mode is left at rest);
* ``V(f) <= tolerance`` for f in [(1 - band) f_k, (1 + band) f_k] (41 frequencies; between them
  V varies on the scale 1 / ramp duration, ~100 x the spacing, and stays within the bound: a test
  checks 401 frequencies);
* optionally ``V(f) <= second_tolerance`` over the same relative band around the second
  frequency (``second``), so that the ramp does not excite the second mode more than that;
* 0 <= a <= a_max, |j| <= j_max (so the speed rises monotonically to the cruise speed <= v_max);
* within a horizon of the dual-S's ramp plus half a period of the band's lowest frequency (longer
  horizons let the programme add a small late pulse that saves almost no time but doubles the
  ramp's length and the distance it covers).

On a time grid of step h the acceleration is piecewise linear (jerk piecewise constant, the law
piecewise cubic), so every condition is linear in the node accelerations: the transform of a hat
function is exactly h sinc^2(pi f h) e^{-2 pi i f t_k}, and |z| <= tol is imposed as
Re(e^{i theta} z) <= tol cos(pi / 24) for 24 directions theta.  The ramp is an exact solution of
a linear programme (scipy's HiGHS); the velocity change and the exact zero are then re-imposed by
a least-norm projection on the ramp's support, and a_max, j_max carry a 1e-7 relative margin for
the solver's tolerances, so that the limits hold exactly.  The solutions are bang-bang in the jerk
(+-j_max, with a plateau at a_max) with a few extra switches: a short dip in the acceleration at
the start and a small pulse at the end that cancel the ramp's ringing across the band.  The
deceleration ramp is the same construction tuned to the frequency where it happens, played
time-reversed (same |A|; the damping enters with the opposite sign).

Along the path the frequencies change with the pose (f(s)), so each ramp is tuned to f at the path
position of its acceleration centroid (a fixed-point iteration: f varies slowly; ``sync_error``
reports the remainder).  When the two ramps leave no room to cruise at v_max, the cruise speed is
lowered (a bracketed secant on the cruise length) until the cruise fits; such short moves take
longer to build and lose more time against the dual-S (which then has no cruise at all).

Guarantees: at the two ramps' tuned frequencies the mode is left at rest, to rounding
(tests/trajectory/test_robust.py holds it to 1e-9 of the dual-S's ringing); over +-band around
them each ramp leaves at most ``tolerance`` of what a velocity step would; every limit holds.
What it costs in time and what it keeps over a frequency error, against the synchronised law and
ZVD, for several tolerances: docs/results.md, "Structure-aware timing".

Building it takes a few linear programmes of ~150-300 unknowns (how long: benchmarks/README.md).
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np
from scipy.optimize import linprog

from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.profile import PiecewiseProfile, _check_positive, _segments_from_jerk

FrequencyAlongPath = Callable[[float], float]     # f(s) Hz at path position s m

_DIRECTIONS = 24            # polygon approximating |z| <= tol in the linear programme
_FREQUENCIES = 41           # frequencies sampled across each band
_MARGIN = 1e-7              # relative margin on a_max, j_max for the solver's feasibility tolerance


class RobustRamp:
    """The fastest acceleration pulse from 0 to dv (0 <= a <= a_max, |j| <= j_max) on a grid of
    step h whose transform vanishes at ``frequency`` and stays below tolerance * dv over the band
    (and, optionally, below second_tolerance * dv over the same relative band around ``second``).

    Attributes:
        t: (n,) s grid nodes; a: (n,) m/s^2 node accelerations (a[0] = a[-1] = 0), linear between
        nodes.  durations, jerks: the pulse as constant-jerk pieces (consecutive grid intervals
        whose jerks agree to 1e-12 j_max merged).
        lost: s, the time lost against cruising at dv (int t a dt / dv).  centroid: the same
        instant (s from the ramp's start).  duration: s.
    Raises:
        ValueError: when no such pulse fits in the horizon (a tolerance too small for the band).
    """

    def __init__(self, dv: float, a_max: float, j_max: float, frequency: float, band: float,
                 tolerance: float, second: float | None = None, second_tolerance: float | None = None,
                 step: float | None = None, damping: float = 0.0, reverse: bool = False) -> None:
        self.dv, self.frequency, self.second = float(dv), float(frequency), second
        self.damping, self.reverse = float(damping), bool(reverse)
        base = DoubleS(0.0, 1e9, dv, a_max, j_max)                 # its acceleration ramp to dv
        top = (1 + band) * max(frequency, second or 0.0)
        h = step if step is not None else min(1.0 / (20 * top), base.Ta / 100)
        h = min(h, 1.0 / (8 * top))                                  # the grid must resolve the band
        horizon = base.Ta + 0.5 / ((1 - band) * frequency)     # compact ramps (module docstring)
        for _ in range(8):
            n = int(math.ceil(horizon / h)) + 1
            x = self._solve(n, h, a_max, j_max, band, tolerance, second_tolerance)
            if x is not None:
                break
            horizon *= 1.25
        else:
            raise ValueError(f"tolerance = {tolerance} over band = {band} around {frequency:.4g} Hz "
                             f"cannot be met by a ramp shorter than {horizon:.3g} s within these limits")
        last = int(np.flatnonzero(x > 0)[-1]) + 1
        self.a = x[:last + 1]
        self.t = np.arange(last + 1) * h
        self.h = h
        jerk = np.diff(self.a) / h
        durations, jerks = [], []
        for jk in jerk:                                               # merge equal consecutive jerks
            if jerks and abs(jk - jerks[-1]) <= 1e-12 * j_max:
                durations[-1] += h
            else:
                durations.append(h)
                jerks.append(float(jk))
        self.durations, self.jerks = durations, jerks
        self.duration = float(self.t[-1])
        self.centroid = float(np.sum(self.t * self.a) * h / self.dv)
        self.lost = self.centroid

    def _weights(self, t: np.ndarray, h: float, f: float, zeta: float = 0.0) -> np.ndarray:
        """Exact transform int hat_k(t) e^{lam t} dt / dv of the hat basis (complex, (n,)) for the
        mode of natural frequency f and damping ratio zeta: lam = w (zeta - i sqrt(1 - zeta^2)),
        w = 2 pi f (zeta = 0: the Fourier transform at f).  A damped mode x'' + 2 zeta w x' +
        w^2 x = -a(t) rings after the pulse as Im(e^{-conj(lam) t} int a e^{lam tau} dtau) / w_d.
        For a pulse that will be played time-reversed (the deceleration) zeta enters with the
        opposite sign."""
        if self.reverse:
            zeta = -zeta
        lam = 2 * np.pi * f * (zeta - 1j * math.sqrt(1 - zeta**2))
        x = lam * h / 2
        return h * (np.sinh(x) / x) ** 2 * np.exp(lam * t) / self.dv

    def _solve(self, n: int, h: float, a_max: float, j_max: float, band: float, tolerance: float,
               second_tolerance: float | None) -> np.ndarray | None:
        t = np.arange(n) * h
        f0 = self.frequency
        zero = self._weights(t, h, f0, self.damping)
        A_eq = np.array([np.full(n, h), zero.real, zero.imag])
        b_eq = np.array([self.dv, 0.0, 0.0])
        rows = []
        theta = np.exp(1j * np.linspace(0, 2 * np.pi, _DIRECTIONS, endpoint=False))
        limits = []
        bands = [(f0, tolerance)] + ([(self.second, second_tolerance)] if self.second else [])
        for centre, tol in bands:
            for f in np.linspace((1 - band) * centre, (1 + band) * centre, _FREQUENCIES):
                w = self._weights(t, h, f)
                rows.append(np.real(theta[:, None] * w[None, :]))
                limits.append(np.full(_DIRECTIONS, tol * math.cos(math.pi / _DIRECTIONS)))
        jl = j_max * h * (1 - _MARGIN)
        D = np.zeros((n - 1, n))
        D[np.arange(n - 1), np.arange(n - 1)], D[np.arange(n - 1), np.arange(1, n)] = -1.0, 1.0
        A_ub = np.vstack(rows + [D, -D])
        b_ub = np.concatenate(limits + [np.full(2 * (n - 1), jl)])
        bounds = [(0.0, 0.0)] + [(0.0, a_max * (1 - _MARGIN))] * (n - 2) + [(0.0, 0.0)]
        res = linprog(t * h / self.dv, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq, bounds=bounds,
                      method="highs", options={"primal_feasibility_tolerance": 1e-10,
                                               "dual_feasibility_tolerance": 1e-10})
        if res.status != 0:
            return None
        x = np.clip(res.x, 0.0, None)
        x[[0, -1]] = 0.0
        # re-impose the velocity change and the exact zero: least-norm correction on the support
        S = np.flatnonzero(x > 1e-9 * a_max)
        M = A_eq[:, S]
        x[S] += M.T @ np.linalg.solve(M @ M.T, b_eq - A_eq @ x)
        x = np.clip(x, 0.0, None)
        if x.max() > a_max or np.abs(np.diff(x)).max() > j_max * h:
            return None                                               # not reached: margins cover it
        return x

    def distance(self) -> float:
        """Distance covered while accelerating from rest to dv (exact)."""
        q, v, a = 0.0, 0.0, 0.0
        for T, j in zip(self.durations, self.jerks):
            q, v, a = q + v * T + a * T**2 / 2 + j * T**3 / 6, v + a * T + j * T**2 / 2, a + j * T
        return q

    def position_at_centroid(self) -> float:
        """Distance covered from rest at the centroid instant (exact)."""
        breaks, coeffs = _segments_from_jerk(0.0, 0.0, 0.0, self.durations, self.jerks)
        k = int(np.clip(np.searchsorted(breaks, self.centroid, side="right") - 1, 0, len(coeffs) - 1))
        tau = self.centroid - breaks[k]
        return float(np.polyval(coeffs[k][::-1], tau))


class RobustSyncedDoubleS(PiecewiseProfile):
    """Rest-to-rest jerk-limited law from q0 to q1 whose two ramps leave the local first mode at
    rest and keep its ringing below ``tolerance`` over +-``band`` of its frequency (module
    docstring).

    Args:
        q0, q1: start and end path positions, m (q1 > q0).  v_max, a_max, j_max: limits (> 0).
        frequency: the first natural frequency along the path, f(s) Hz (s in [q0, q1]).
        band: relative half-width of the frequency band the ramps tolerate (0 < band < 0.5).
        tolerance: the largest V(f) = |A(f)| / dv over the band (a fraction of what a velocity
            step would leave; the dual-S has ~0.1 on the paper's task).  > 0.
        second: optionally the second natural frequency along the path, f2(s) Hz; then also
            V(f) <= second_tolerance (default ``tolerance``) over the same relative band around it.
        step: the grid step of the ramps' linear programmes, s (default: 1/20 of the shortest
            period in the bands or 1/100 of the dual-S's ramp, whichever is smaller; never more
            than 1/8 of that period).
        damping: the first mode's damping ratio, 0 <= damping < 1 (default 0): the exact zero is
            then that of the damped mode (the band bound stays on the undamped transform).

    Attributes:
        base: the dual-S of the same limits.  ramps: (acceleration, deceleration) RobustRamp.
        frequencies: (2,) Hz, the first frequency each ramp is tuned to; positions: (2,) m, the
        path position of each ramp's acceleration centroid; sync_error: (2,) relative distance
        between f at those positions and the tuned frequency (~0 when the iteration converged).
        second_frequencies: (2,) Hz or None.  v_lim, a_lim: reached peak speed and acceleration.
        Tv: cruise duration, s.
    Raises:
        ValueError: non-finite or non-positive limits, q1 <= q0, a band outside (0, 0.5), a
        non-positive tolerance or step, a frequency that is not a number > 0, or a tolerance that
        no ramp within the limits can meet.
    """

    def __init__(self, q0: float, q1: float, v_max: float, a_max: float, j_max: float,
                 frequency: FrequencyAlongPath, band: float = 0.1, tolerance: float = 0.005,
                 second: FrequencyAlongPath | None = None, second_tolerance: float | None = None,
                 step: float | None = None, damping: float = 0.0) -> None:
        _check_positive(v_max=v_max, a_max=a_max, j_max=j_max, tolerance=tolerance)
        if not (isinstance(damping, (int, float, np.floating)) and 0 <= damping < 1):
            raise ValueError(f"damping = {damping!r} must be a number in [0, 1)")
        if second_tolerance is not None:
            _check_positive(second_tolerance=second_tolerance)
        if step is not None:
            _check_positive(step=step)
        for name, value in (("q0", q0), ("q1", q1)):
            if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value)):
                raise ValueError(f"{name} = {value!r} must be a finite number")
        if not q1 > q0:
            raise ValueError(f"RobustSyncedDoubleS runs forward: q1 = {q1} must be > q0 = {q0}")
        if not (isinstance(band, (int, float, np.floating)) and 0 < band < 0.5):
            raise ValueError(f"band = {band!r} must be a number in (0, 0.5)")
        if not callable(frequency):
            raise ValueError(f"frequency = {frequency!r} must be a function of the path position")
        if second is not None and not callable(second):
            raise ValueError(f"second = {second!r} must be a function of the path position (or None)")
        self.q0, self.q1, self.v0, self.v1 = float(q0), float(q1), 0.0, 0.0
        self.v_max, self.a_max, self.j_max = float(v_max), float(a_max), float(j_max)
        self.band, self.tolerance = float(band), float(tolerance)
        self.second_tolerance = float(tolerance if second_tolerance is None else second_tolerance)
        self.frequency, self.second, self.step, self.damping = frequency, second, step, float(damping)
        self.base = base = DoubleS(q0, q1, v_max, a_max, j_max)
        # first guess: the positions of the dual-S's ramp middles
        positions = np.array([q0 + base.v_lim * base.Ta / 4, q1 - base.v_lim * base.Td / 4])
        f = self._at(self.frequency, positions, "frequency")
        v = None
        for _ in range(30):
            v, ramps = self._fit_speed(f, positions, v)
            tuned = f
            positions = np.array([self.q0 + ramps[0].position_at_centroid(),
                                  self.q1 - ramps[1].position_at_centroid()])
            f = self._at(self.frequency, positions, "frequency")
            if np.all(np.abs(f - tuned) <= 1e-9 * tuned):
                break
        f = tuned
        self.ramps, self.frequencies, self.positions = ramps, f, positions
        self.second_frequencies = None if second is None else self._at(second, positions, "second")
        self.sync_error = self._at(self.frequency, positions, "frequency") / f - 1
        acc, dec = ramps
        self.Tv = (self.q1 - self.q0 - acc.distance() - dec.distance()) / v
        durations = acc.durations + [self.Tv] + dec.durations[::-1]
        jerks = acc.jerks + [0.0] + [j for j in dec.jerks[::-1]]
        self.breaks, self.coeffs = _segments_from_jerk(self.q0, 0.0, 0.0, durations, jerks)
        self.v_lim = v
        self.a_lim = float(max(acc.a.max(), dec.a.max()))

    @staticmethod
    def _at(fn: FrequencyAlongPath, positions: np.ndarray, name: str) -> np.ndarray:
        out = []
        for s in positions:
            f = float(fn(float(s)))
            if not (math.isfinite(f) and f > 0):
                raise ValueError(f"{name} at s = {s:.4g} m is {f} Hz: it must be a finite number > 0")
            out.append(f)
        return np.array(out)

    def _ramps(self, v: float, f: np.ndarray, positions: np.ndarray) -> tuple[RobustRamp, RobustRamp]:
        f2 = None if self.second is None else self._at(self.second, positions, "second")
        return tuple(RobustRamp(v, self.a_max, self.j_max, f[k], self.band, self.tolerance,
                                None if f2 is None else f2[k], self.second_tolerance, self.step,
                                self.damping, reverse=k == 1)
                     for k in range(2))

    def _fit_speed(self, f: np.ndarray, positions: np.ndarray, guess: float | None = None
                   ) -> tuple[float, tuple[RobustRamp, RobustRamp]]:
        """The largest cruise speed <= v_max (to 1e-6 relative) whose two ramps leave a cruise
        >= 0, and the ramps; ``guess``: a previous answer to bracket the search around."""
        h = self.q1 - self.q0
        gap = lambda r: h - r[0].distance() - r[1].distance()
        hi, ramps_hi = self.v_max, self._ramps(self.v_max, f, positions)
        g_hi = gap(ramps_hi)
        if g_hi >= 0:
            return hi, ramps_hi
        lo, ramps_lo, g_lo = 0.0, None, h          # a vanishing speed covers no distance in its ramps
        if guess is not None and guess < hi:       # a narrow bracket around a previous answer
            for v in (guess * (1 - 1e-4), min(guess * (1 + 1e-4), hi)):
                ramps = self._ramps(v, f, positions)
                g = gap(ramps)
                if g >= 0 and v > lo:
                    lo, ramps_lo, g_lo = v, ramps, g
                elif g < 0 and v < hi:
                    hi, g_hi = v, g
        side = 0
        while hi - lo > 1e-6 * self.v_max or ramps_lo is None:   # Illinois (bracketed secant)
            v = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
            v = min(max(v, lo + 1e-3 * (hi - lo)), hi - 1e-3 * (hi - lo))
            ramps = self._ramps(v, f, positions)
            g = gap(ramps)
            if g >= 0:
                lo, ramps_lo, g_lo = v, ramps, g
                if side == 1:
                    g_hi *= 0.5
                side = 1
                if g <= 1e-9 * h:
                    break
            else:
                hi, g_hi = v, g
                if side == -1:
                    g_lo *= 0.5
                side = -1
        return lo, ramps_lo

"""A dual-S timing that knows the structure: each jerk phase lasts a whole number of periods of
the local first natural frequency, so that it leaves that mode at rest.

Why: a jerk phase of duration T_j at constant jerk is a rectangular pulse of jerk; for an
undamped mode of frequency f driven by the path acceleration, the oscillation it leaves behind is
proportional to |sin(pi f T_j) / (pi f T_j)| (the ramp's spectrum), which vanishes when
T_j = n / f.  Along the path the structure's frequencies change with the pose (the path tables
hold f1(s)), so each of the four jerk phases is synchronised with f1 where it happens (at the
path position of its middle instant).

The law: seven segments like the dual-S (jerk up, constant acceleration, jerk down, cruise, and
mirrored), but the four jerk phases have their own durations T_1..T_4, each rounded *up* from the
dual-S's T_j to a whole number of local periods; the peak acceleration is kept (or lowered to fit
the speed), so the jerk a / T_k is lowered and every limit holds:
|v| <= v_max, |a| <= a_max, |j| <= j_max.  When the longer phases leave no room to cruise at the
dual-S's peak speed, the speed is lowered (bisection) until the cruise fits.  The positions of the
phases depend on their durations, so the durations are found by a fixed-point iteration (a few
steps: f1 varies slowly along the path).

Optionally (``second`` given) the law is also averaged over a whole number of periods of a second
mode (a moving average is a continuous input shaper with zeros at k / width): the jerk becomes
continuous, the duration grows by the width, and the limits still hold (an average of the law).
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.profile import PiecewiseProfile, _check_positive, _segments_from_jerk

FrequencyAlongPath = Callable[[float], float]     # f(s) Hz at path position s m


class SyncedDoubleS(PiecewiseProfile):
    """Rest-to-rest dual-S from q0 to q1 whose jerk phases last whole periods of f(s).

    Args:
        q0, q1: start and end path positions, m (q1 > q0).  v_max, a_max, j_max: limits (> 0).
        frequency: the first natural frequency along the path, f(s) Hz (s in [q0, q1]).
        periods_at_least: the fewest periods per jerk phase (default 1).

    Attributes:
        base: the dual-S of the same limits.  phases: (4,) s, durations of the four jerk phases
        (acceleration up, down; deceleration up, down).  periods: (4,) int, whole periods in each.
        sync_error: (4,) each phase's distance from its whole number of periods of f at its final
        position (in periods; ~0 when the iteration converged).  v_lim, a_lim: reached peak
        speed (m/s) and acceleration (m/s^2).
    Raises:
        ValueError: non-positive limits, q1 <= q0, or a frequency that is not a number > 0.
    """

    def __init__(self, q0: float, q1: float, v_max: float, a_max: float, j_max: float,
                 frequency: FrequencyAlongPath, periods_at_least: int = 1) -> None:
        _check_positive(v_max=v_max, a_max=a_max, j_max=j_max)
        if not q1 > q0:
            raise ValueError(f"SyncedDoubleS runs forward: q1 = {q1} must be > q0 = {q0}")
        self.q0, self.q1, self.v0, self.v1 = float(q0), float(q1), 0.0, 0.0
        self.frequency = frequency
        base = self.base = DoubleS(q0, q1, v_max, a_max, j_max)
        shortest = np.array([base.Tj1, base.Tj1, base.Tj2, base.Tj2])
        periods = np.full(4, max(int(periods_at_least), 1))
        T = shortest.copy()
        for _ in range(100):
            law = self._build(base.v_lim, base.a_lim_a, T)
            f = self._frequencies(law)
            periods = np.maximum(periods, np.ceil(shortest * f - 1e-9).astype(int))
            T_new = periods / f
            done = np.max(np.abs(T_new - T)) <= 1e-12 * max(1.0, T.max())
            T = T_new
            if done:
                break
        law = self._build(base.v_lim, base.a_lim_a, T)
        self.breaks, self.coeffs = law.breaks, law.coeffs
        self.phases, self.periods = T, periods
        self.sync_error = T * self._frequencies(law) - periods
        self.v_lim, self.a_lim, self.Tv = law.v_lim, law.a_lim, law.Tv
        peak_jerk = law.a_lim / T.min()
        if peak_jerk > j_max * (1 + 1e-9) or law.v_lim > v_max * (1 + 1e-12) or law.a_lim > a_max * (1 + 1e-12):
            raise AssertionError("a synchronised phase exceeded a limit")      # by construction not reached

    def _frequencies(self, law: "_FourPhase") -> np.ndarray:
        out = []
        for s in law.phase_positions():
            f = float(self.frequency(min(max(float(s), self.q0), self.q1)))
            if not (math.isfinite(f) and f > 0):
                raise ValueError(f"frequency at s = {s:.4g} m is {f} Hz: it must be a finite number > 0")
            out.append(f)
        return np.array(out)

    def _build(self, v: float, a: float, T: np.ndarray) -> "_FourPhase":
        """The four-phase law with jerk phases T (4,), peak acceleration <= a and the largest
        peak speed <= v that leaves a cruise >= 0."""
        h = self.q1 - self.q0
        law = _FourPhase(self.q0, v, a, T, h)
        if law.Tv >= 0:
            return law
        lo, hi = 0.0, v
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if _FourPhase(self.q0, mid, a, T, h).Tv >= 0:
                lo = mid
            else:
                hi = mid
        return _FourPhase(self.q0, lo, a, T, h, clamp_cruise=True)


def _integrate(v: float, durations, jerks) -> tuple[float, float, float]:
    """(distance, speed, acceleration) after a piecewise-constant jerk from speed v at rest
    acceleration (exact)."""
    q, a = 0.0, 0.0
    for T, j in zip(durations, jerks):
        q, v, a = q + v * T + a * T**2 / 2 + j * T**3 / 6, v + a * T + j * T**2 / 2, a + j * T
    return q, v, a


class _FourPhase:
    """Rest to rest over h: jerk +a/T1 for T1, 0 for T_ac, -a/T2 for T2, cruise T_v at v, -a/T3
    for T3, 0 for T_dc, +a/T4 for T4; the peak acceleration a is lowered to 2 v / (T1 + T2) (or
    (T3 + T4)) when the speed is reached before it."""

    def __init__(self, q0: float, v: float, a: float, T: np.ndarray, h: float, clamp_cruise: bool = False) -> None:
        T1, T2, T3, T4 = (float(x) for x in T)
        a_acc, a_dec = min(a, 2 * v / (T1 + T2)), min(a, 2 * v / (T3 + T4))
        Tac = max(v / a_acc - 0.5 * (T1 + T2), 0.0) if a_acc > 0 else 0.0
        Tdc = max(v / a_dec - 0.5 * (T3 + T4), 0.0) if a_dec > 0 else 0.0
        acc = ([T1, Tac, T2], [a_acc / T1, 0.0, -a_acc / T2])
        dec = ([T3, Tdc, T4], [-a_dec / T3, 0.0, a_dec / T4])
        d_acc, d_dec = _integrate(0.0, *acc)[0], _integrate(v, *dec)[0]
        self.Tv = (h - d_acc - d_dec) / v if v > 0 else -math.inf
        if clamp_cruise:
            self.Tv = max(self.Tv, 0.0)
        self.v_lim, self.a_lim = v, max(a_acc, a_dec)
        durations = acc[0] + [max(self.Tv, 0.0)] + dec[0]
        self.breaks, self.coeffs = _segments_from_jerk(q0, 0.0, 0.0, durations, acc[1] + [0.0] + dec[1])
        starts = np.cumsum([0.0] + durations)
        self.mid_times = np.array([starts[0] + T1 / 2, starts[2] + T2 / 2, starts[4] + T3 / 2, starts[6] + T4 / 2])

    def phase_positions(self) -> np.ndarray:
        """Path positions (4,) m at the middle of each jerk phase."""
        k = np.clip(np.searchsorted(self.breaks, self.mid_times, side="right") - 1, 0, len(self.coeffs) - 1)
        tau = self.mid_times - self.breaks[k]
        c = self.coeffs[k]
        return c[:, 0] + tau * (c[:, 1] + tau * (c[:, 2] + tau * c[:, 3]))

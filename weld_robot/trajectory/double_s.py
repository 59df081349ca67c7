"""The jerk-limited (dual-S, seven-segment) timing law (paper Sec 4.2, Eq 50-54), plain numpy.

``DoubleS`` follows Biagiotti & Melchiorri, *Trajectory Planning for Automatic Machines and Robots*
(2008) Sec 3.4, with the reachability test the right way round (docs/paper.md item 1): a_max is
reached in acceleration iff (v_max - v0) j_max >= a_max^2.  When v_max is not reached (T_v < 0) the
phases are recomputed with T_v = 0; when then a_max cannot be reached either, the textbook shrinks
a_max step by step (a_max <- 0.99 a_max); we shrink it by bisection to the largest value that fits
(to 1e-12 relative), which is the limit of the textbook's steps and gives the shortest profile of
that family.

Optimality: rest to rest (v0 = v1 = 0) the profile is time-optimal under |v| <= v_max,
|a| <= a_max, |j| <= j_max (checked against Ruckig in the tests).  With non-zero boundary
velocities the family forces equal jerk phases T_j1 = T_j2 whenever v_max is not reached, and it
falls back to a one-sided profile (T_a = 0 or T_d = 0) when the shrunken phases turn negative,
although accelerating first would be faster; Ruckig's time-optimal profile can then be shorter.
Against Ruckig over the feasible ones of 3000 seeded random cases with 0 <= v0, v1 <= v_max
(``tests/trajectory/test_double_s.py`` holds these): median excess 0 %, 90th percentile 3.1 %,
worst 52 %, in one-sided cases.
"""
from __future__ import annotations

import math

import numpy as np

from weld_robot.trajectory.profile import PiecewiseProfile, _check_finite, _check_positive, _segments_from_jerk


class DoubleS(PiecewiseProfile):
    """Jerk-limited (seven-segment) profile from q0 to q1; see the module docstring.

    Args:
        q0, q1: start and end positions.  v_max, a_max, j_max: limits (> 0), in the units of q
            per s, s^2, s^3.  v0, v1: boundary velocities (|v| <= v_max); boundary accelerations 0.

    Attributes:
        duration, Tj1, Ta, Tv, Tj2, Td (s); v_lim, a_lim_a, a_lim_d: reached peak velocity and
        accelerations (signed as the motion, a_lim_d <= 0 for q1 > q0).
    Raises:
        ValueError: non-finite or non-positive limits, |v0| or |v1| above v_max, or a displacement
            too short to pass from v0 to v1 within the limits.
    """

    def __init__(self, q0: float, q1: float, v_max: float, a_max: float, j_max: float,
                 v0: float = 0.0, v1: float = 0.0) -> None:
        _check_positive(v_max=v_max, a_max=a_max, j_max=j_max)
        _check_finite(q0=q0, q1=q1, v0=v0, v1=v1)
        for name, v in (("v0", v0), ("v1", v1)):
            if abs(v) > v_max:
                raise ValueError(f"{name} = {v} exceeds v_max = {v_max}")
        self.q0, self.q1, self.v0, self.v1 = float(q0), float(q1), float(v0), float(v1)
        self.v_max, self.a_max, self.j_max = float(v_max), float(a_max), float(j_max)
        sigma = 1.0 if q1 >= q0 else -1.0
        h = sigma * (q1 - q0)
        w0, w1 = sigma * v0, sigma * v1
        if h == 0.0 and w0 == 0.0 and w1 == 0.0:
            Tj1 = Ta = Tv = Tj2 = Td = 0.0
        else:
            self._check_feasible(h, w0, w1)
            Tj1, Ta, Tv, Tj2, Td = self._phases(h, w0, w1)
        self.Tj1, self.Ta, self.Tv, self.Tj2, self.Td = Tj1, Ta, Tv, Tj2, Td
        j = self.j_max
        durations = [Tj1, Ta - 2 * Tj1, Tj1, Tv, Tj2, Td - 2 * Tj2, Tj2]
        jerks = [j, 0.0, -j, 0.0, -j, 0.0, j]
        breaks, coeffs = _segments_from_jerk(0.0, w0, 0.0, durations, jerks)
        if len(coeffs) == 0:
            breaks, coeffs = np.array([0.0, 0.0]), np.zeros((1, 4))
        coeffs = sigma * coeffs
        coeffs[:, 0] += self.q0
        self.breaks, self.coeffs = breaks, coeffs
        self.a_lim_a = sigma * j * Tj1
        self.a_lim_d = -sigma * j * Tj2
        self.v_lim = sigma * (w0 + (Ta - Tj1) * j * Tj1)

    def _check_feasible(self, h: float, w0: float, w1: float) -> None:
        a, j = self.a_max, self.j_max
        Tj = min(math.sqrt(abs(w1 - w0) / j), a / j)
        need = Tj * (w0 + w1) if Tj < a / j else 0.5 * (w0 + w1) * (Tj + abs(w1 - w0) / a)
        if h < need - 1e-12 * max(1.0, need):
            raise ValueError(
                f"displacement {h:.6g} is too short to pass from v0 = {self.v0} to v1 = {self.v1} "
                f"within a_max = {a}, j_max = {j} (at least {need:.6g} is needed)")

    def _accel_phase(self, dv: float, a: float) -> tuple[float, float]:
        j = self.j_max
        if dv * j < a * a:                         # a_max not reached (docs/paper.md item 1)
            Tj = math.sqrt(max(dv, 0.0) / j)
            return Tj, 2 * Tj
        Tj = a / j
        return Tj, Tj + dv / a

    def _phases(self, h: float, w0: float, w1: float):
        vm = self.v_max
        Tj1, Ta = self._accel_phase(vm - w0, self.a_max)
        Tj2, Td = self._accel_phase(vm - w1, self.a_max)
        Tv = h / vm - Ta / 2 * (1 + w0 / vm) - Td / 2 * (1 + w1 / vm)
        if Tv >= 0:
            return Tj1, Ta, Tv, Tj2, Td
        # v_max not reached: T_v = 0.  Shrink a as the textbook does (a <- 0.99 a) until both
        # phases fit, then bisect between the last two steps to the largest a that fits.
        a, gamma = self.a_max, 0.99
        while a > 1e-12 * self.a_max:
            Tj, Ta, Td = self._no_cruise(h, w0, w1, a)
            if Ta < 0 or Td < 0:
                return self._one_sided(h, w0, w1, decelerate_only=Ta < 0)
            if Ta >= 2 * Tj and Td >= 2 * Tj:
                if a < self.a_max:
                    lo, hi = a, min(a / gamma, self.a_max)
                    for _ in range(60):
                        mid = 0.5 * (lo + hi)
                        Tj_m, Ta_m, Td_m = self._no_cruise(h, w0, w1, mid)
                        if Ta_m >= 2 * Tj_m and Td_m >= 2 * Tj_m:
                            lo = mid
                        else:
                            hi = mid
                    Tj, Ta, Td = self._no_cruise(h, w0, w1, lo)
                    Ta, Td = max(Ta, 2 * Tj), max(Td, 2 * Tj)
                return Tj, Ta, 0.0, Tj, Td
            a *= gamma
        raise ValueError(f"no double-S profile found for displacement {h}")  # not reached

    def _no_cruise(self, h: float, w0: float, w1: float, a: float) -> tuple[float, float, float]:
        """(T_j, T_a, T_d) with T_v = 0 and T_j = a / j_max (B&M Eq 3.26a)."""
        j = self.j_max
        Tj = a / j
        delta = a**4 / j**2 + 2 * (w0**2 + w1**2) + a * (4 * h - 2 * a / j * (w0 + w1))
        root = math.sqrt(max(delta, 0.0))
        return Tj, (a * a / j - 2 * w0 + root) / (2 * a), (a * a / j - 2 * w1 + root) / (2 * a)

    def _one_sided(self, h: float, w0: float, w1: float, decelerate_only: bool):
        j = self.j_max
        if decelerate_only:   # T_a = 0 (B&M Eq 3.28)
            Td = 2 * h / (w1 + w0)
            Tj2 = (j * h - math.sqrt(j * (j * h * h + (w1 + w0) ** 2 * (w1 - w0)))) / (j * (w1 + w0))
            return 0.0, 0.0, 0.0, Tj2, Td
        Ta = 2 * h / (w1 + w0)
        Tj1 = (j * h - math.sqrt(j * (j * h * h - (w1 + w0) ** 2 * (w1 - w0)))) / (j * (w1 + w0))
        return Tj1, Ta, 0.0, 0.0, 0.0

"""Timing laws for a scalar path parameter (paper Sec 4.2, Table 5, Eq 50-54), plain numpy.

All laws share one interface: ``duration``, ``evaluate(t) -> (q, qd, qdd, qddd)`` vectorised over
t and held at the end values (q0, v0, 0, 0) before 0 and (q1, v1, 0, 0) after ``duration``, and
:class:`LawBatch` evaluating many laws at once.  Each law is stored as
polynomial segments derived from its highest derivative, never copied from Table 5 (which has
typos: NOTES.md item 3).

``DoubleS`` follows Biagiotti & Melchiorri, *Trajectory Planning for Automatic Machines and Robots*
(2008) Sec 3.4, with the reachability test the right way round (NOTES.md item 1): a_max is reached in
acceleration iff (v_max - v0) j_max >= a_max^2.  When v_max is not reached (T_v < 0) the phases are
recomputed with T_v = 0; when then a_max cannot be reached either, the textbook shrinks a_max step
by step (a_max <- 0.99 a_max); we shrink it by bisection to the largest value that fits (to 1e-12
relative), which is the limit of the textbook's steps and gives the shortest profile of that family.

Optimality: rest to rest (v0 = v1 = 0) the profile is time-optimal under |v| <= v_max,
|a| <= a_max, |j| <= j_max (checked against Ruckig in the tests).  With non-zero boundary
velocities the family forces equal jerk phases T_j1 = T_j2 whenever v_max is not reached, and it
falls back to a one-sided profile (T_a = 0 or T_d = 0) when the shrunken phases turn negative,
although accelerating first would be faster; Ruckig's time-optimal profile can then be shorter.
Measured against Ruckig (``tests/test_profiles.py``: 2688 feasible of 3000 seeded random cases with
0 <= v0, v1 <= v_max): median excess 0 %, 90th percentile 3.1 %, worst 52 %, in one-sided cases.
"""
from __future__ import annotations

import math

import numpy as np


def _check_positive(**limits: float) -> None:
    for name, value in limits.items():
        if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value!r} must be a finite number > 0")


def _check_finite(**values: float) -> None:
    for name, value in values.items():
        if not (isinstance(value, (int, float, np.floating)) and math.isfinite(value)):
            raise ValueError(f"{name} = {value!r} must be a finite number")


class PiecewiseProfile:
    """A scalar law stored as polynomial segments in local time.

    Subclasses set ``q0, q1, v0, v1``, ``breaks`` (K+1,) s and ``coeffs`` (K, 4 or 6): ascending
    power coefficients of each segment in t - breaks[k].
    """
    q0: float
    q1: float
    v0: float = 0.0
    v1: float = 0.0
    breaks: np.ndarray
    coeffs: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.breaks[-1] - self.breaks[0])

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration and jerk at times t (scalar or array, s)."""
        t = np.asarray(t, float)
        k = np.clip(np.searchsorted(self.breaks, t, side="right") - 1, 0, len(self.coeffs) - 1)
        tau = t - self.breaks[k]
        c = self.coeffs[k]                                   # (..., n)
        n = c.shape[-1]
        out = []
        for d in range(4):
            powers = np.arange(n - d)
            fact = np.array([math.perm(p + d, d) for p in powers], float)
            val = np.sum(c[..., d:] * fact * tau[..., None] ** powers, axis=-1) if n > d else 0 * tau
            out.append(val)
        before, after = t <= self.breaks[0], t >= self.breaks[-1]
        for d, (a, b) in enumerate([(self.q0, self.q1), (self.v0, self.v1), (0.0, 0.0), (0.0, 0.0)]):
            out[d] = np.where(before, a, np.where(after, b, out[d]))
        return tuple(out)

    @property
    def degree(self) -> int:
        """Polynomial degree of the segments."""
        return self.coeffs.shape[1] - 1

    def cruise(self) -> tuple[float, float] | None:
        """The constant-speed phase (t0, t1) s: the longest run of consecutive segments whose
        acceleration is zero (below 1e-9 of the law's peak) at a non-zero speed; None if the law
        has none (a quintic, a dual-S that never reaches v_max)."""
        c = self.coeffs
        if c.shape[1] < 3 or len(c) == 0:
            return None
        scale = np.abs(c[:, 2:]).max()
        flat = (np.abs(c[:, 2:]).max(axis=1) <= 1e-9 * max(scale, 1e-300)) & (np.abs(c[:, 1]) > 0)
        best, start = None, None
        for k in range(len(c) + 1):
            if k < len(c) and flat[k]:
                start = k if start is None else start
            elif start is not None:
                t0, t1 = float(self.breaks[start]), float(self.breaks[k])
                if t1 > t0 and (best is None or t1 - t0 > best[1] - best[0]):
                    best = (t0, t1)
                start = None
        return best

    def peak(self) -> tuple[float, float, float]:
        """Largest |velocity|, |acceleration|, |jerk| reached (from the segment ends and jerk)."""
        t = np.linspace(self.breaks[0], self.breaks[-1], 2001)
        _, v, a, j = self.evaluate(np.r_[t, self.breaks])
        return float(np.abs(v).max()), float(np.abs(a).max()), float(np.abs(j).max())


def weld_window(cruise: tuple[float, float] | None, duration: float) -> tuple[float, float]:
    """The window (t0, t1) s where the weld is laid at its nominal speed: the law's constant-speed
    phase ``cruise``, else (no phase, or an empty one) the middle third of the motion."""
    if cruise is not None and cruise[1] > cruise[0]:
        return float(cruise[0]), float(cruise[1])
    return duration / 3, 2 * duration / 3


def _segments_from_jerk(q0: float, v0: float, a0: float, durations, jerks) -> tuple[np.ndarray, np.ndarray]:
    """Integrate a piecewise-constant jerk exactly: breaks (K+1,) and cubic coeffs (K, 4)."""
    breaks, coeffs = [0.0], []
    q, v, a = q0, v0, a0
    for T, j in zip(durations, jerks):
        if T <= 0:
            continue
        coeffs.append([q, v, a / 2, j / 6])
        q, v, a = q + v * T + a * T**2 / 2 + j * T**3 / 6, v + a * T + j * T**2 / 2, a + j * T
        breaks.append(breaks[-1] + T)
    return np.array(breaks), np.array(coeffs)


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
        if dv * j < a * a:                         # a_max not reached (NOTES.md item 1)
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


class Quintic(PiecewiseProfile):
    """Fifth-order polynomial from q0 to q1 in ``duration`` s, zero boundary velocity and
    acceleration (the paper's comparison law, Sec 5.2)."""

    def __init__(self, q0: float, q1: float, duration: float) -> None:
        _check_finite(q0=q0, q1=q1)
        _check_positive(duration=duration)
        self.q0, self.q1 = float(q0), float(q1)
        T, h = float(duration), float(q1 - q0)
        self.breaks = np.array([0.0, T])
        self.coeffs = np.array([[q0, 0.0, 0.0, 10 * h / T**3, -15 * h / T**4, 6 * h / T**5]])


class Trapezoid(PiecewiseProfile):
    """Trapezoidal velocity (bang-coast-bang acceleration) rest to rest; triangular when v_max
    is not reached.  Infinite jerk at the switches: ``evaluate`` reports 0 there."""

    def __init__(self, q0: float, q1: float, v_max: float, a_max: float) -> None:
        _check_positive(v_max=v_max, a_max=a_max)
        _check_finite(q0=q0, q1=q1)
        self.q0, self.q1 = float(q0), float(q1)
        sigma = 1.0 if q1 >= q0 else -1.0
        h = abs(q1 - q0)
        Ta = v_max / a_max
        if h < v_max * Ta:                       # triangular
            Ta = math.sqrt(h / a_max)
            Tv = 0.0
        else:
            Tv = h / v_max - Ta
        vp = a_max * Ta
        breaks = np.cumsum([0.0, Ta, Tv, Ta])
        c = [[0.0, 0.0, a_max / 2], [a_max * Ta**2 / 2, vp, 0.0], [h - a_max * Ta**2 / 2, vp, -a_max / 2]]
        keep = np.diff(breaks) > 0
        self.breaks = np.r_[0.0, breaks[1:][keep]] if keep.any() else np.array([0.0, 0.0])
        coeffs = sigma * np.array(c)[keep] if keep.any() else np.zeros((1, 3))
        coeffs[:, 0] += self.q0
        self.coeffs = coeffs
        self.Ta, self.Tv = Ta, Tv


class Shaped(PiecewiseProfile):
    """A law convolved with an input shaper: q(t) = sum_k A_k base(t - t_k), sum A_k = 1.

    Each shifted copy is piecewise cubic (or quintic), so the sum is one too; it is rebuilt on the
    union of the shifted breakpoints from its exact Taylor coefficients there.  Peak velocity,
    acceleration and jerk never exceed the base law's (a convex combination).
    """

    def __init__(self, base: PiecewiseProfile, amplitudes, delays) -> None:
        A, d = np.asarray(amplitudes, float), np.asarray(delays, float)
        if not np.isclose(A.sum(), 1.0) or np.any(A < 0) or np.any(d < 0):
            raise ValueError(f"shaper amplitudes {A.tolist()} must be >= 0 and sum to 1, delays >= 0")
        self.base, self.amplitudes, self.delays = base, A, d
        self.q0, self.q1, self.v0, self.v1 = base.q0, base.q1, 0.0, 0.0
        breaks = np.unique(np.concatenate([base.breaks + dk for dk in d]))
        a, b = breaks[:-1], breaks[1:]
        t0 = a + 1e-12 * np.maximum(1.0, b - a)   # inside each segment (right limit of the derivatives)
        coeffs = np.zeros((len(a), base.coeffs.shape[1]))
        for Ak, dk in zip(A, d):
            coeffs += Ak * base.taylor_many(a - dk, t0 - dk)
        self.breaks, self.coeffs = breaks, coeffs


def _taylor(self: PiecewiseProfile, t: float, probe: float) -> np.ndarray:
    """Ascending Taylor coefficients at t of the segment containing ``probe`` (before 0: the
    constant start, after the end: the constant end)."""
    n = self.coeffs.shape[1]
    if probe <= self.breaks[0]:
        return np.r_[self.q0, np.zeros(n - 1)]
    if probe >= self.breaks[-1]:
        return np.r_[self.q1, np.zeros(n - 1)]
    k = int(np.clip(np.searchsorted(self.breaks, probe, side="right") - 1, 0, len(self.coeffs) - 1))
    c = self.coeffs[k]
    tau = t - self.breaks[k]
    out = np.zeros(n)
    for p in range(n):     # shift the polynomial sum_p c_p x^p to x = tau + y
        for m in range(p, n):
            out[p] += c[m] * math.comb(m, p) * tau ** (m - p)
    return out


def _taylor_many(self: PiecewiseProfile, t: np.ndarray, probe: np.ndarray) -> np.ndarray:
    """:func:`_taylor` at arrays of times t (M,) and probes (M,): (M, n), the same arithmetic."""
    t, probe = np.asarray(t, float), np.asarray(probe, float)
    n = self.coeffs.shape[1]
    k = np.clip(np.searchsorted(self.breaks, probe, side="right") - 1, 0, len(self.coeffs) - 1)
    c = self.coeffs[k]
    tau = t - self.breaks[k]
    out = np.zeros((len(t), n))
    for p in range(n):     # shift the polynomials sum_p c_p x^p to x = tau + y
        for m in range(p, n):
            out[:, p] += c[:, m] * math.comb(m, p) * tau ** (m - p)
    const = np.zeros_like(out)
    const[:, 0] = np.where(probe <= self.breaks[0], self.q0, self.q1)
    return np.where(((probe <= self.breaks[0]) | (probe >= self.breaks[-1]))[:, None], const, out)


PiecewiseProfile.taylor = _taylor
PiecewiseProfile.taylor_many = _taylor_many


def _integral(coeffs: np.ndarray, tau: float) -> float:
    """int_0^tau of the polynomial with ascending coefficients ``coeffs``."""
    powers = np.arange(1, len(coeffs) + 1)
    return float(np.sum(coeffs / powers * tau ** powers))


class Averaged(PiecewiseProfile):
    """A law averaged over a sliding window: q(t) = 1/W int_{t-W}^{t} base(tau) dtau.

    A moving average is a continuous input shaper whose spectrum vanishes at k / W (k = 1, 2, ...):
    averaged over one period of a mode, the law excites that mode no more.  Velocity,
    acceleration and jerk are averages of the base law's, so never exceed its peaks; the motion
    lasts W longer and one polynomial degree higher (built from the exact antiderivative on the
    union of the base's breakpoints and their shifts by W).
    """

    def __init__(self, base: PiecewiseProfile, width: float) -> None:
        _check_positive(width=width)
        self.base, self.width = base, float(width)
        self.q0, self.q1, self.v0, self.v1 = base.q0, base.q1, 0.0, 0.0
        b, c = base.breaks, base.coeffs
        seg_int = [_integral(ck, b1 - b0) for ck, b0, b1 in zip(c, b[:-1], b[1:])]
        self._Q = np.r_[0.0, np.cumsum(seg_int)]                      # int_{b0}^{b_k} base
        W = self.width
        breaks = np.unique(np.concatenate([b, b + W]))
        coeffs = []
        for lo, hi in zip(breaks[:-1], breaks[1:]):
            probe = lo + 1e-12 * max(1.0, hi - lo)
            coeffs.append((self._antiderivative_taylor(lo, probe) - self._antiderivative_taylor(lo - W, probe - W)) / W)
        self.breaks, self.coeffs = breaks, np.array(coeffs)

    def _antiderivative_taylor(self, t: float, probe: float) -> np.ndarray:
        """Ascending Taylor coefficients at t of Q(t) = int_{b0}^{t} base (extended by its end
        values), for the piece containing ``probe``."""
        b, base = self.base.breaks, self.base
        if probe <= b[0]:
            Qt, q_taylor = base.q0 * (t - b[0]), np.r_[base.q0, np.zeros(base.coeffs.shape[1] - 1)]
        elif probe >= b[-1]:
            Qt, q_taylor = self._Q[-1] + base.q1 * (t - b[-1]), np.r_[base.q1, np.zeros(base.coeffs.shape[1] - 1)]
        else:
            k = int(np.clip(np.searchsorted(b, probe, side="right") - 1, 0, len(base.coeffs) - 1))
            Qt = self._Q[k] + _integral(base.coeffs[k], t - b[k])
            q_taylor = base.taylor(t, probe)
        return np.r_[Qt, q_taylor / np.arange(1, len(q_taylor) + 1)]


def zv_shaper(frequency_hz: float, damping: float, derivative: bool = False):
    """ZV (two impulses) or, with ``derivative``, ZVD (three) shaper for one mode:
    amplitudes and delays (s).  Singer & Seering 1990."""
    if not (frequency_hz > 0 and 0 <= damping < 1):
        raise ValueError(f"shaper needs frequency > 0 Hz and 0 <= damping < 1, got {frequency_hz}, {damping}")
    K = math.exp(-damping * math.pi / math.sqrt(1 - damping**2))
    half = 0.5 / (frequency_hz * math.sqrt(1 - damping**2))
    if derivative:
        A = np.array([1, 2 * K, K * K]) / (1 + K) ** 2
        return A, np.array([0.0, half, 2 * half])
    return np.array([1, K]) / (1 + K), np.array([0.0, half])


class LawBatch:
    """N laws evaluated together: each law's own polynomial segments, padded to a common count,
    so that a law's values do not depend on the batch it is in (elementwise arithmetic only).

    ``evaluate(t)`` gives (s, sdot, sddot) (N,) at time t (s), each law held at its end values
    before 0 and after its duration.
    """

    def __init__(self, laws: "list[PiecewiseProfile]") -> None:
        n = len(laws)
        K = max(len(law.coeffs) for law in laws)
        D = max(law.coeffs.shape[1] for law in laws)
        self.starts = np.full((n, K), np.inf)
        self.coeffs = np.zeros((n, K, D))
        for k, law in enumerate(laws):
            m = len(law.coeffs)
            self.starts[k, :m] = law.breaks[:-1]
            self.coeffs[k, :m, :law.coeffs.shape[1]] = law.coeffs
        self.t0 = np.array([law.breaks[0] for law in laws])
        self.t1 = np.array([law.breaks[-1] for law in laws])
        self.first = np.array([[law.q0, law.v0] for law in laws])
        self.last = np.array([[law.q1, law.v1] for law in laws])
        powers = np.arange(D)
        d1 = np.zeros_like(self.coeffs); d1[:, :, :-1] = self.coeffs[:, :, 1:] * powers[1:]
        d2 = np.zeros_like(self.coeffs); d2[:, :, :-1] = d1[:, :, 1:] * powers[1:]
        self._all = np.stack([self.coeffs, d1, d2], axis=2)             # (N, K, 3, D): s, s', s''
        self._rows = np.arange(n)
        z = np.zeros((n, 1))
        self._first, self._last = np.hstack([self.first, z]), np.hstack([self.last, z])   # (N, 3), no acceleration
        self.weld = np.array([weld_window(law.cruise(), law.duration) for law in laws]).reshape(n, 2)   # (N, 2) s

    def evaluate(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        seg = np.maximum((t >= self.starts).sum(axis=1) - 1, 0)
        c = self._all[self._rows, seg]                                     # (N, 3, D) ascending powers
        tau = (t - self.starts[self._rows, seg])[:, None]
        v = c[:, :, -1]
        for j in range(c.shape[2] - 2, -1, -1):                           # Horner, the three at once
            v = v * tau + c[:, :, j]
        out = np.where((t <= self.t0)[:, None], self._first, np.where((t >= self.t1)[:, None], self._last, v))
        return out[:, 0], out[:, 1], out[:, 2]

    def evaluate_many(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(s, sdot, sddot) (N, S) at times t (N, S) s, each law held at its ends."""
        c = self.taylor(t, t)
        return c[..., 0], c[..., 1], 2 * c[..., 2]

    def taylor(self, at: np.ndarray, within: np.ndarray) -> np.ndarray:
        """Ascending Taylor coefficients (N, E, D) of each law's s(t) about the times ``at``
        (N, E), of the polynomial piece that holds at the times ``within`` (N, E) (that piece's
        polynomial continued to ``at``): s(at + x) = sum_p c_p x^p on it.  Before a law's start
        its piece is the constant start, after its end the constant end."""
        at, within = np.asarray(at, float), np.asarray(within, float)
        N = at.shape[0]
        D = self.coeffs.shape[2]
        seg = np.maximum((within[:, :, None] >= self.starts[:, None, :]).sum(axis=2) - 1, 0)   # (N, E)
        rows = np.arange(N)[:, None]
        c = self.coeffs[rows, seg]                                       # about the piece's start
        delta = at - self.starts[rows, seg]
        shifted = np.zeros_like(c)
        for p in range(D):                                               # Taylor shift by delta
            for m in range(p, D):
                shifted[..., p] += c[..., m] * math.comb(m, p) * delta ** (m - p)
        before = within <= self.t0[:, None]
        after = within >= self.t1[:, None]
        const = np.zeros_like(shifted)
        const[..., 0] = np.where(before, self.first[:, None, 0], self.last[:, None, 0])
        return np.where((before | after)[..., None], const, shifted)

    @property
    def breaks(self) -> np.ndarray:
        """Every law's breakpoints (N, K + 1) s: its pieces' starts and its end (padding inf)."""
        return np.concatenate([self.starts, self.t1[:, None]], axis=1)

    def ringing_windows(self, hold: float) -> np.ndarray:
        """(N, 2, 2) s: each law's weld window (:func:`weld_window`) and its hold after the stop
        [T, T + hold], the windows of the cruise and the residual vibration."""
        return np.stack([self.weld, np.stack([self.t1, self.t1 + hold], axis=1)], axis=1)


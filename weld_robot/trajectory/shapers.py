"""Laws made from another law, plain numpy: convolved with an input shaper (:class:`Shaped`, the
ZV / ZVD impulses of :func:`zv_shaper`) or averaged over a sliding window (:class:`Averaged`, a
continuous shaper); either keeps the base law's peaks."""
from __future__ import annotations

import math

import numpy as np

from weld_robot.trajectory.profile import PiecewiseProfile, _check_positive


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

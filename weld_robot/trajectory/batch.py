"""Many timing laws evaluated together, plain numpy (what the fast diagram steps a batch of
candidates along)."""
from __future__ import annotations

import math

import numpy as np

from weld_robot.trajectory.profile import PiecewiseProfile, weld_window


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

"""Timing laws for a scalar path parameter (paper Sec 4.2, Table 5, Eq 50-54): the base every law
shares, plain numpy.

All laws share one interface: ``duration``, ``evaluate(t) -> (q, qd, qdd, qddd)`` vectorised over
t and held at the end values (q0, v0, 0, 0) before 0 and (q1, v1, 0, 0) after ``duration``,
``taylor`` / ``taylor_many`` (a segment's polynomial about any time), and
:class:`weld_robot.trajectory.batch.LawBatch` evaluating many laws at once.  Each law is stored as
polynomial segments derived from its highest derivative, never copied from Table 5 (which has
typos: docs/paper.md item 3).

The laws: :mod:`weld_robot.trajectory.double_s` (the dual-S), :mod:`weld_robot.trajectory.polynomial`
(quintic, trapezoid), :mod:`weld_robot.trajectory.shapers` (a law shaped or averaged),
:mod:`weld_robot.trajectory.synced` and :mod:`weld_robot.trajectory.robust` (structure-aware dual-S).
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

    def taylor(self, t: float, probe: float) -> np.ndarray:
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

    def taylor_many(self, t: np.ndarray, probe: np.ndarray) -> np.ndarray:
        """:meth:`taylor` at arrays of times t (M,) and probes (M,): (M, n), the same arithmetic."""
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

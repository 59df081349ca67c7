"""Eq 58 along a fixed path as plain arrays: what a timing law that knows the arm's limits is
given (the trajectory layer never reads the path tables themselves), and the direct check of a
law against them.

Along the path s in [0, L] (m) the joints move as qdot = q'(s) sdot and
qddot = q'(s) sddot + q''(s) sdot^2, and the motor torques are
tau_m = tau_a(s) sddot + tau_b(s) sdot^2 + tau_d(s) sdot + tau_g(s) (motor side, the viscous
term tau_d included).  :class:`PathLimits` holds these coefficients at grid points and the joint
limits; between grid points every coefficient is linear in s, exactly as the fast diagram
interpolates its rigid tables, so that :func:`law_ratios` measures a law the way the diagram's
Eq 58 does, only at more samples.
"""
from __future__ import annotations

import dataclasses as dc
import hashlib

import numpy as np

__all__ = ["PathLimits", "law_ratios", "piece_ratios", "QUANTITIES"]

QUANTITIES = ("speed", "acceleration", "torque")       # Eq 58's timing-dependent limits
_TABLES = ("q1", "q2", "tau_a", "tau_b", "tau_d", "tau_g")
_LIMITS = ("velocity", "acceleration", "torque")


def finite_array(name: str, value, form: str) -> np.ndarray:
    """``value`` as a finite float array, or ValueError naming ``name`` and the expected form."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected {form}, got {type(value).__name__}") from None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: expected {form}, got NaN or infinity")
    return arr


@dc.dataclass(frozen=True, eq=False)
class PathLimits:
    """Eq 58's joint speed, acceleration and motor torque limits along a path, tabulated.

    Attributes:
        s: (k,) path positions, m, strictly increasing from 0 (k >= 3).
        q1, q2: (k, n) dq/ds rad/m and d2q/ds2 rad/m^2.
        tau_a, tau_b, tau_d, tau_g: (k, n) motor-side torque coefficients, N m per m/s^2, per
            (m/s)^2, per m/s, and N m.
        velocity, acceleration, torque: (n,) positive joint limits, rad/s, rad/s^2, N m.
        warm: None or (k,) m/s, a speed profile to start a solver from (the time-optimal bound's).
    Raises:
        ValueError: a field of the wrong shape, non-finite, a non-increasing s or a limit <= 0.
    """
    s: np.ndarray
    q1: np.ndarray
    q2: np.ndarray
    tau_a: np.ndarray
    tau_b: np.ndarray
    tau_d: np.ndarray
    tau_g: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    torque: np.ndarray
    warm: np.ndarray | None = None

    def __post_init__(self) -> None:
        s = finite_array("s", self.s, "a strictly increasing grid (k,) m from 0, k >= 3")
        if s.ndim != 1 or len(s) < 3 or s[0] != 0 or np.any(np.diff(s) <= 0):
            raise ValueError(f"s: expected a strictly increasing grid (k,) m from 0 with k >= 3, got shape "
                             f"{s.shape}" + (f" starting at {s[0]}" if s.ndim == 1 and len(s) else ""))
        object.__setattr__(self, "s", s)
        n = np.shape(self.q1)[-1] if np.ndim(self.q1) == 2 else None
        for name in _TABLES:
            form = f"an array (k, n) = ({len(s)}, {n or 'n'}) matching s"
            arr = finite_array(name, getattr(self, name), form)
            if arr.ndim != 2 or arr.shape[0] != len(s) or arr.shape[1] < 1 or arr.shape[1] != n:
                raise ValueError(f"{name}: expected {form}, got shape {arr.shape}")
            object.__setattr__(self, name, arr)
        for name in _LIMITS:
            arr = finite_array(name, getattr(self, name), f"positive limits (n,) = ({n},)")
            if arr.shape != (n,) or np.any(arr <= 0):
                raise ValueError(f"{name}: expected positive limits (n,) = ({n},), got {arr.tolist()}")
            object.__setattr__(self, name, arr)
        if self.warm is not None:
            w = finite_array("warm", self.warm, f"None or a speed profile (k,) = ({len(s)},) m/s >= 0")
            if w.shape != s.shape or np.any(w < 0):
                raise ValueError(f"warm: expected None or a speed profile (k,) = ({len(s)},) m/s >= 0, got shape {w.shape}")
            object.__setattr__(self, "warm", w)

    @property
    def length(self) -> float:
        """m, the path's length (the last grid point)."""
        return float(self.s[-1])

    @property
    def joints(self) -> int:
        return int(self.q1.shape[1])

    def key(self) -> str:
        """A digest of every array (what a cache of laws on this path is keyed by)."""
        h = hashlib.sha256()
        for name in ("s",) + _TABLES + _LIMITS:
            h.update(np.ascontiguousarray(getattr(self, name)).tobytes())
        return h.hexdigest()

    def at(self, s: np.ndarray) -> dict[str, np.ndarray]:
        """The coefficients (m, n) at positions s (m,) m, linear between grid points (clamped to
        the path's ends)."""
        s = np.clip(np.asarray(s, float), self.s[0], self.s[-1])
        i = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 2)
        w = ((s - self.s[i]) / (self.s[i + 1] - self.s[i]))[:, None]
        return {name: (1 - w) * getattr(self, name)[i] + w * getattr(self, name)[i + 1] for name in _TABLES}

    def ratios(self, s, sdot, sddot) -> np.ndarray:
        """|quantity| / limit (3, m, n) at path states s, sdot, sddot (m,) for QUANTITIES
        (joint speed, joint acceleration, motor torque with its viscous term)."""
        s, sd, sdd = (np.atleast_1d(np.asarray(x, float)) for x in (s, sdot, sddot))
        c = self.at(s)
        sd_, sdd_ = sd[:, None], sdd[:, None]
        return np.stack([np.abs(c["q1"] * sd_) / self.velocity,
                         np.abs(c["q1"] * sdd_ + c["q2"] * sd_**2) / self.acceleration,
                         np.abs(c["tau_a"] * sdd_ + c["tau_b"] * sd_**2 + c["tau_d"] * sd_ + c["tau_g"]) / self.torque])

    def speed_cap(self) -> np.ndarray:
        """(k,) (m/s)^2: the joint speed limits as a bound on sdot^2 (1e6 where no joint moves)."""
        with np.errstate(divide="ignore"):
            return np.minimum(np.min((self.velocity / np.abs(self.q1)) ** 2, axis=1), 1e6)


def _derivative(c: np.ndarray, tau: np.ndarray, d: int) -> np.ndarray:
    """The d-th derivative at tau (m,) of polynomials with ascending coefficients c (m, D)."""
    D = c.shape[1]
    if d >= D:
        return np.zeros(len(tau))
    m = np.arange(D - d)
    factor = np.array([np.prod(np.arange(p + 1, p + d + 1)) for p in m], float)
    return np.sum(c[:, d:] * factor * tau[:, None] ** m, axis=1)


def piece_ratios(law, limits: PathLimits, per_piece: int = 32) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per polynomial piece of a law (a PiecewiseProfile from 0 to the path's end), over
    ``per_piece`` + 1 samples in it (both its ends, each taken from the piece itself): the largest
    |quantity| / limit (K, 3) for QUANTITIES, the largest |d3s/dt3| (K,) m/s^3 and the least
    sdot (K,) m/s."""
    if per_piece < 1:
        raise ValueError(f"per_piece = {per_piece}: at least one interval per piece")
    b = np.asarray(law.breaks, float)
    K = len(b) - 1
    tau = (np.diff(b)[:, None] * np.linspace(0.0, 1.0, per_piece + 1)[None, :]).ravel()
    k = np.repeat(np.arange(K), per_piece + 1)
    c = np.asarray(law.coeffs, float)[k]
    s, sd, sdd, jerk = (_derivative(c, tau, d) for d in range(4))
    r = limits.ratios(s, sd, sdd).max(axis=2).T.reshape(K, per_piece + 1, 3).max(axis=1)
    return r, np.abs(jerk).reshape(K, -1).max(axis=1), sd.reshape(K, -1).min(axis=1)


def law_ratios(law, limits: PathLimits, per_piece: int = 32) -> dict[str, float]:
    """The largest |quantity| / limit of a law over ``per_piece`` + 1 samples in each of its
    pieces (:func:`piece_ratios`): {"speed", "acceleration", "torque"}, with "jerk" (the largest
    |d3s/dt3|, m/s^3) and "min_speed" (the least sdot, m/s).  The fast diagram samples the drives
    16 times a piece and at its breakpoints from the same linear tables, so a law within these
    ratios is within them there too (to the samples' spacing)."""
    r, jerk, low = piece_ratios(law, limits, per_piece)
    return dict(zip(QUANTITIES, map(float, r.max(axis=0)))) | {"jerk": float(jerk.max()), "min_speed": float(low.min())}

"""The structure's oscillatory modes along a path as a timing law sees them, as plain arrays (the
trajectory layer never reads the structure's tables).

The torch's oscillatory deviation (its elastic displacement minus the static response to the
motion's load at that instant, what the weld metrics measure) is a sum over the structure's modes
of 2 Re(r z), each modal coordinate z ringing as

    z' = lam(s) z + g(s) . u',   u' = d/dt [sddot, sdot^2, sdot] = [jerk, 2 sdot sddot, sddot],

lam the mode's eigenvalue (1/s, Im lam > 0), g its forcing per unit u' and r the torch's
translation per unit z (m; 2 |r| |z| bounds the mode's share): a mode is set ringing by changes of the path's acceleration and speed,
not by the acceleration itself, which the structure follows quasi-statically.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

__all__ = ["PathModes", "single_mode"]


@dc.dataclass(frozen=True, eq=False)
class PathModes:
    """p oscillatory modes at k path positions (module docstring).

    Attributes:
        s: (k,) m, increasing.
        lam: (k, p) complex eigenvalues, 1/s (Im > 0: the frequency, rad/s; Re < 0: the decay).
        forcing: (k, p, 3) complex, per unit of u' = [jerk m/s^3, d(sdot^2)/dt m^2/s^3,
            sddot m/s^2].
        torch: (k, p) m, the amplitude of the torch's translation per unit |z| (2 |r|, the
            conjugate mode included).
    Raises:
        ValueError: shapes that disagree, a non-increasing s, Im lam <= 0 or Re lam > 0.
    """
    s: np.ndarray
    lam: np.ndarray
    forcing: np.ndarray
    torch: np.ndarray

    def __post_init__(self) -> None:
        s, lam = np.asarray(self.s, float), np.asarray(self.lam, complex)
        g, r = np.asarray(self.forcing, complex), np.asarray(self.torch, float)
        if s.ndim != 1 or len(s) < 2 or np.any(np.diff(s) <= 0):
            raise ValueError(f"s: expected an increasing grid (k,) m with k >= 2, got shape {s.shape}")
        k = len(s)
        if lam.ndim != 2 or lam.shape[0] != k or g.shape != lam.shape + (3,) or r.shape != lam.shape:
            raise ValueError(f"lam (k, p), forcing (k, p, 3), torch (k, p) with k = {k}: got {lam.shape}, "
                             f"{g.shape}, {r.shape}")
        if not (np.all(np.isfinite(lam)) and np.all(np.isfinite(g)) and np.all(np.isfinite(r))):
            raise ValueError("lam, forcing, torch: expected finite values, got NaN or infinity")
        if np.any(lam.imag <= 0) or np.any(lam.real > 0):
            raise ValueError("lam: expected oscillatory, decaying modes (Im lam > 0, Re lam <= 0)")
        for name, value in (("s", s), ("lam", lam), ("forcing", g), ("torch", r)):
            object.__setattr__(self, name, value)

    def key(self) -> str:
        """A digest of the arrays (what a cache of laws tuned to these modes is keyed by)."""
        import hashlib
        h = hashlib.sha256()
        for x in (self.s, self.lam, self.forcing, self.torch):
            h.update(np.ascontiguousarray(x).tobytes())
        return h.hexdigest()

    @property
    def count(self) -> int:
        return int(self.lam.shape[1])

    def at(self, s: np.ndarray, e: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(lam (m, p), forcing (m, p, 3), torch (m, p)) at positions s (m,), linear between grid
        points, on the structure with every stiffness times (1 + e)^2 and its damping kept (as
        :func:`weld_robot.evaluation.robust.scaled_plans` makes it): the frequencies times 1 + e,
        Re lam unchanged, the static maps and so the forcing over (1 + e)^2, the shapes kept."""
        s = np.clip(np.asarray(s, float), self.s[0], self.s[-1])
        i = np.clip(np.searchsorted(self.s, s, side="right") - 1, 0, len(self.s) - 2)
        w = (s - self.s[i]) / (self.s[i + 1] - self.s[i])
        mix = lambda x: (1 - w).reshape((-1,) + (1,) * (x.ndim - 1)) * x[i] + w.reshape((-1,) + (1,) * (x.ndim - 1)) * x[i + 1]
        lam = mix(self.lam)
        return lam.real + 1j * (1 + e) * lam.imag, mix(self.forcing) / (1 + e) ** 2, mix(self.torch)


def single_mode(s: np.ndarray, frequency_hz: np.ndarray, damping: float) -> PathModes:
    """One mode of frequency f(s) (k,) Hz and damping ratio ``damping`` driven by the path's
    acceleration alone, scaled so that a jerk step of 1 m/s^3 rings the torch by 1 / w^3 m
    (``torch`` is the amplitude per unit |z|: 2 |r|): what
    the timing knows when only the modes' frequencies are given."""
    s, f = np.asarray(s, float), np.asarray(frequency_hz, float)
    if not (0 <= damping < 1) or np.any(f <= 0):
        raise ValueError(f"single_mode: frequencies > 0 Hz and a damping ratio in [0, 1) expected, got {damping}")
    w = 2 * np.pi * f
    lam = w * (-damping + 1j * np.sqrt(1 - damping**2))
    forcing = np.zeros((len(s), 1, 3), complex)
    forcing[:, 0, 0] = 1.0 / w**2
    return PathModes(s, lam[:, None], forcing, np.full((len(s), 1), 1.0))

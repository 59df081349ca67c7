"""The structure ringing at rest at the end of a path, in closed form (plain numpy).

After a law's stop the input u = [sddot, sdot^2, sdot] is zero and the pose no longer changes, so
the reduced structure is the frozen system of the path's end (the dynamics grid's last point, the
one the fast diagram's pieces take there): x' = A x, x = [y; y'], with A's modal decomposition
A = W diag(lam) W^-1 in the tables.  From a state at the stop, the torch's motion-induced
displacement is exactly eps(t) = Re(T W exp(lam t) W^-1 x0) for every t >= 0, T the torch map at the
path's end (the condensed coordinates' static share is zero with no load), which the fast diagram
would step to rounding; so how long the torch takes to settle needs no simulated hold, and it is
found to any resolution, for any length of wait.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.along_path.stepping import FlexTables


@dc.dataclass(frozen=True)
class FreeResponse:
    """The torch's translation ringing after a stop, per candidate: eps(t) = Re(sum_k c_k
    exp(lam_k t)) (3,) m, t >= 0 s from the stop."""
    lam: np.ndarray       # (2m,) complex, 1/s: the end's frozen eigenvalues
    modes: np.ndarray     # (N, 3, 2m) complex, m: each eigenvalue's torch translation

    @property
    def count(self) -> int:
        return self.modes.shape[0]

    def at(self, t) -> np.ndarray:
        """eps (N, K, 3) m at times t (K,) s after the stop (t >= 0)."""
        t = np.atleast_1d(np.asarray(t, float))
        E = np.exp(np.outer(t, self.lam))                                # (K, 2m)
        N = self.count
        out = (self.modes.reshape(N * 3, -1) @ E.T).real                 # (3N, K)
        return out.reshape(N, 3, len(t)).transpose(0, 2, 1)

    def bound(self, t) -> np.ndarray:
        """An upper bound (N, K) m of |eps| at times t (K,) s after the stop: the sum over the
        eigenvalues of |c_k| exp(Re lam_k t) (decreasing in t when every mode is damped)."""
        t = np.atleast_1d(np.asarray(t, float))
        size = np.linalg.norm(self.modes, axis=1)                        # (N, 2m)
        return size @ np.exp(np.outer(t, self.lam.real)).T

    def slowest_decay(self) -> float:
        """1/s, the smallest -Re lam of a mode the torch sees (> 0 when every one is damped)."""
        seen = np.abs(self.modes).max(axis=(0, 1)) > 0
        return float(-self.lam.real[seen].max()) if seen.any() else np.inf


def free_response(flex: FlexTables, states: np.ndarray) -> FreeResponse:
    """The ringing after the stop at the path's end from the fast diagram's states there (N, 3m)
    ([d; y'; y_s] of :class:`FlexTables`): y = d + y_s and y' propagated by the end's frozen
    system."""
    m = flex.r
    states = np.atleast_2d(np.asarray(states, float))
    if states.shape[1] != 3 * m:
        raise ValueError(f"states of the structure have 3 x {m} values each; got {states.shape[1]}")
    g = len(flex.dynamics_s) - 1
    x0 = np.concatenate([states[:, :m] + states[:, 2 * m:], states[:, m:2 * m]], axis=1)   # [y; y']
    z0 = x0 @ flex.Winv[g].T                                             # (N, 2m) modal
    R = flex.torch[-1, :3] @ flex.W[g][:m]                               # (3, 2m): y -> torch
    return FreeResponse(flex.lam[g].copy(), R[None, :, :] * z0[:, None, :])

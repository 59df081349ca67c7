"""The structure's oscillatory modes along the path as plain arrays for the timing laws that shape
their ringing (:class:`weld_robot.trajectory.path_modes.PathModes`), read off the stepping tables.

In the stepping tables (:mod:`weld_robot.along_path.stepping`) the motion-induced coordinates'
deviation from their static response, d = y - S(s) u with u = [sddot, sdot^2, sdot], has the
state x = [d; y'] with x' = A x + B S u', B = [-I; 0], and the torch's oscillatory deviation is
T d.  In the frozen system's modal coordinates (A = W diag(lam) W^-1) each mode obeys
z' = lam z + (W^-1 B S)_i u' and adds (T [I 0] W)_i z to the torch: this module keeps the ``count``
lightest oscillatory modes at the path's start (the eigenvalues with Im lam > 0 in ascending
frequency, damping ratio below 0.5) and follows each along the tables' dynamics grid by its shape
(the largest modal assurance criterion with the last point's: two modes whose frequencies cross
keep their identities), their forcing per unit u' and the norm of
their torch translation per unit coordinate, doubled for the conjugate (the response is 2 Re).
What is left out: the static map's change along the path (its term S' sdot u) and the modes'
coupling as the pose changes.
"""
from __future__ import annotations

import numpy as np

from weld_robot.along_path.stepping import FlexTables, smooth
from weld_robot.trajectory.path_modes import PathModes

__all__ = ["modal_response"]

_MAX_DAMPING = 0.5


def _assign(mac: np.ndarray) -> np.ndarray:
    """For each row (a mode followed) the column (a mode here) of the largest MAC, greedily by the
    largest entries, each column used once: indices (rows,)."""
    mac = mac.copy()
    out = np.full(mac.shape[0], -1)
    for _ in range(mac.shape[0]):
        i, j = np.unravel_index(np.argmax(mac), mac.shape)
        out[i] = j
        mac[i, :], mac[:, j] = -1.0, -1.0
    return out


def modal_response(flex: FlexTables, count: int = 3) -> PathModes:
    """The ``count`` lightest oscillatory modes of the stepping tables along the path (module
    docstring); ValueError when a grid point has fewer."""
    if not (isinstance(count, (int, np.integer)) and count >= 1):
        raise ValueError(f"count = {count!r}: at least one mode")
    m = flex.r
    T = smooth(flex.s, flex.torch, flex.dynamics_s)[:, :3]              # (kf, 3, m) torch translation per y
    lam, forcing, torch, shapes = [], [], [], None
    for k in range(len(flex.dynamics_s)):
        l = flex.lam[k]
        zeta = -l.real / np.maximum(np.abs(l), 1e-300)
        ok = np.flatnonzero((l.imag > 0) & (zeta < _MAX_DAMPING))
        if len(ok) < count:
            raise ValueError(f"the structure has {len(ok)} oscillatory modes at s = {flex.dynamics_s[k]:.4g} m, "
                             f"{count} asked")
        shape = flex.W[k][:m, ok]
        shape = shape / np.linalg.norm(shape, axis=0)
        if shapes is None:                                           # the lightest ones at the start,
            pick = ok[np.argsort(l.imag[ok])][:count]
        else:                                                        # then each followed by its shape
            mac = np.abs(shapes.conj().T @ shape) ** 2               # (count, candidates)
            pick = ok[_assign(mac)]
        shapes = flex.W[k][:m, pick] / np.linalg.norm(flex.W[k][:m, pick], axis=0)
        G = -flex.Winv[k][pick, :m] @ flex.dynamics_static[k].T         # (p, 3) per unit u'
        R = T[k] @ flex.W[k][:m, pick]                                  # (3, p) torch translation per z
        lam.append(l[pick])
        forcing.append(G)
        torch.append(R)
    lam, G, R = np.array(lam), np.array(forcing), np.array(torch)       # (kf, p), (kf, p, 3), (kf, 3, p)
    # each eigenvector's scale and phase is the solver's own at every grid point: rescale the
    # coordinates so that the torch's dominant component (at mid-path) is 1 along the path, which
    # keeps z the same quantity from point to point (a mode's forcing times its torch map is
    # unchanged by the rescaling)
    dominant = np.argmax(np.abs(R[len(R) // 2]), axis=0)                # (p,)
    unit = R[:, dominant, np.arange(len(dominant))]                     # (kf, p)
    if np.any(np.abs(unit) < 1e-12 * np.abs(R).max()):
        raise ValueError("a mode's torch component vanishes along the path: it cannot be followed")
    G, R = G * unit[..., None], R / unit[:, None, :]
    return PathModes(flex.dynamics_s, lam, G, 2 * np.linalg.norm(R, axis=1))

"""Newmark-beta time integration (average acceleration: beta = 1/4, gamma = 1/2), plain numpy.

Unconditionally stable and without numerical damping; its only error is period elongation,
about (w h)^2 / 12 for a mode of angular frequency w and step h.  Stateless: every step takes the
matrices it integrates with.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from scipy.linalg import lu_factor, lu_solve


@dc.dataclass(frozen=True)
class Newmark:
    """Steps M u'' + C u' + K u = f by ``dt`` s; the matrices may change from step to step."""
    dt: float
    beta: float = 0.25
    gamma: float = 0.5

    def __post_init__(self) -> None:
        if not self.dt > 0:
            raise ValueError(f"Newmark step dt = {self.dt} must be > 0")

    def factor(self, M: np.ndarray, C: np.ndarray, K: np.ndarray):
        """LU factors of the effective stiffness K + gamma/(beta h) C + M/(beta h^2)."""
        h, b, g = self.dt, self.beta, self.gamma
        return lu_factor(K + g / (b * h) * C + M / (b * h * h))

    def step(self, M: np.ndarray, C: np.ndarray, K: np.ndarray, u: np.ndarray, v: np.ndarray,
             a: np.ndarray, f_next: np.ndarray, lu=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance (u, u', u'') one step under the load at the end of the step (``lu``: the
        factors of :meth:`factor` for these matrices, computed when None)."""
        h, b, g = self.dt, self.beta, self.gamma
        lu = self.factor(M, C, K) if lu is None else lu
        rhs = (f_next + M @ (u / (b * h * h) + v / (b * h) + (0.5 / b - 1) * a)
               + C @ (g / (b * h) * u + (g / b - 1) * v + h * (0.5 * g / b - 1) * a))
        u1 = lu_solve(lu, rhs)
        a1 = (u1 - u) / (b * h * h) - v / (b * h) - (0.5 / b - 1) * a
        v1 = v + h * ((1 - g) * a + g * a1)
        return u1, v1, a1


def integrate(M, C, K, forces: np.ndarray, dt: float, u0=None, v0=None):
    """Constant matrices: response (steps+1, N) u, v, a to loads ``forces`` (steps+1, N)."""
    N = M.shape[0]
    nm = Newmark(dt)
    lu = nm.factor(M, C, K)
    u = np.zeros(N) if u0 is None else np.asarray(u0, float)
    v = np.zeros(N) if v0 is None else np.asarray(v0, float)
    a = np.linalg.solve(M, forces[0] - C @ v - K @ u)
    out = [np.empty((len(forces), N)) for _ in range(3)]
    for k in range(len(forces)):
        if k:
            u, v, a = nm.step(M, C, K, u, v, a, forces[k], lu)
        out[0][k], out[1][k], out[2][k] = u, v, a
    return tuple(out)

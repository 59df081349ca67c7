"""Newmark-beta time integration (average acceleration: beta = 1/4, gamma = 1/2), plain numpy.

Unconditionally stable and without numerical damping; its only error is period elongation,
about (w h)^2 / 12 for a mode of angular frequency w and step h.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import lu_factor, lu_solve


class NewmarkStepper:
    """Steps M u'' + C u' + K u = f with matrices that may change between steps (set_matrices).

    Args:
        dt: step (s).  beta, gamma: Newmark parameters.
    """

    def __init__(self, dt: float, beta: float = 0.25, gamma: float = 0.5) -> None:
        if not dt > 0:
            raise ValueError(f"Newmark step dt = {dt} must be > 0")
        self.dt, self.beta, self.gamma = float(dt), float(beta), float(gamma)
        self._lu = None

    def set_matrices(self, M: np.ndarray, C: np.ndarray, K: np.ndarray) -> None:
        h, b, g = self.dt, self.beta, self.gamma
        self.M, self.C, self.K = M, C, K
        self._lu = lu_factor(K + g / (b * h) * C + M / (b * h * h))

    def initial_acceleration(self, u: np.ndarray, v: np.ndarray, f: np.ndarray) -> np.ndarray:
        return np.linalg.solve(self.M, f - self.C @ v - self.K @ u)

    def step(self, u: np.ndarray, v: np.ndarray, a: np.ndarray, f_next: np.ndarray):
        """Advance (u, v, a) by one step under the load at the end of the step."""
        h, b, g = self.dt, self.beta, self.gamma
        rhs = (f_next + self.M @ (u / (b * h * h) + v / (b * h) + (0.5 / b - 1) * a)
               + self.C @ (g / (b * h) * u + (g / b - 1) * v + h * (0.5 * g / b - 1) * a))
        u1 = lu_solve(self._lu, rhs)
        a1 = (u1 - u) / (b * h * h) - v / (b * h) - (0.5 / b - 1) * a
        v1 = v + h * ((1 - g) * a + g * a1)
        return u1, v1, a1


def integrate(M, C, K, forces: np.ndarray, dt: float, u0=None, v0=None):
    """Constant matrices: response (steps+1, N) u, v, a to loads ``forces`` (steps+1, N)."""
    N = M.shape[0]
    st = NewmarkStepper(dt)
    st.set_matrices(M, C, K)
    u = np.zeros(N) if u0 is None else np.asarray(u0, float)
    v = np.zeros(N) if v0 is None else np.asarray(v0, float)
    a = st.initial_acceleration(u, v, forces[0])
    out = [np.empty((len(forces), N)) for _ in range(3)]
    for k in range(len(forces)):
        if k:
            u, v, a = st.step(u, v, a, forces[k])
        out[0][k], out[1][k], out[2][k] = u, v, a
    return tuple(out)

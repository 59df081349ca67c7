"""Modal analysis of the assembled structure: natural frequencies, mode shapes, effective mass."""
from __future__ import annotations

import numpy as np
from scipy.linalg import eigh


def natural_modes(M: np.ndarray, K: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """First ``count`` natural frequencies (Hz) and mass-normalised mode shapes (N, count) of the
    generalised symmetric eigenproblem K phi = w^2 M phi."""
    w2, phi = eigh(K, M, subset_by_index=[0, count - 1])
    return np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi), phi


def base_influence(n_nodes: int, n_extra: int) -> np.ndarray:
    """(N, 3) displacement of every coordinate under a unit rigid translation of the base along
    x, y, z: node translations follow, rotations and rotor angles do not."""
    N = 6 * n_nodes + n_extra
    r = np.zeros((N, 3))
    for d in range(3):
        r[d:6 * n_nodes:6, d] = 1.0
    return r


def effective_mass(M: np.ndarray, phi: np.ndarray, influence: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Modal effective masses (modes, directions) kg, and the total mass per direction (kg)."""
    gamma = phi.T @ M @ influence                     # participation (mass-normalised modes)
    return gamma**2, np.einsum("nd,nm,md->d", influence, M, influence)

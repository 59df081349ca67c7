"""Ritz reduction of the assembled structure.

A candidate's structure moves along one path, so one fixed Ritz basis V (N, r) serves every
configuration on it: the first modes and the static responses to the loads (gravity and the two
inertial load shapes) at a few configurations, M-orthonormalised and diagonalised at a reference
configuration.  On it the structure is M_r = V^T M V (likewise C_r, K_r);
:mod:`weld_robot.along_path.stepping` steps it.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from weld_robot.flex.modal import natural_modes


def ritz_basis(samples: list[tuple[np.ndarray, np.ndarray, np.ndarray]], reference: int,
               modes: int, tol: float = 1e-10) -> np.ndarray:
    """The Ritz basis V (N, r) from a few configurations.

    Args:
        samples: per configuration (M, K, loads (N, m)): the structure and the load shapes whose
            static responses K^-1 loads join its first ``modes`` modes in the basis.
        reference: index of the sample at which V is M-orthonormal and diagonalises K.
        tol: vectors whose share of the Gram matrix is below ``tol`` are dropped (linearly
            dependent on the rest).
    """
    vecs = []
    for M, K, loads in samples:
        _, phi = natural_modes(M, K, modes)
        vecs += [phi, np.linalg.solve(K, loads)]
    V = np.column_stack(vecs)
    M_ref, K_ref = samples[reference][0], samples[reference][1]
    # unit M-norm first: the rank cut below is relative, and a static response's M-norm is far
    # below a mode's, so unscaled it would lose directions that matter
    V = V / np.sqrt(np.einsum("ij,ik,kj->j", V, M_ref, V))
    w, U = eigh(V.T @ M_ref @ V)
    keep = w > tol * w.max()
    V = V @ U[:, keep] / np.sqrt(w[keep])                      # M_ref-orthonormal
    _, P = eigh(V.T @ K_ref @ V, V.T @ M_ref @ V)              # diagonalise at the reference
    return V @ P

"""Ritz reduction of the assembled structure and the exact discretisation of the reduced model.

A candidate's structure moves along one path, so one fixed Ritz basis V (N, r) serves every
configuration on it: the first modes and the static responses to the loads (gravity and the two
inertial load shapes) at a few configurations, M-orthonormalised and diagonalised at a reference
configuration.  On it the structure is M_r = V^T M V (likewise C_r, K_r), and its state-space
model is stepped by the exact first-order-hold (FOH) discretisation for a step h:

    z_{k+1} = Phi z_k + Gam0 f_k + Gam1 f_{k+1},   z = [x; x'],

exact for a load that is linear in time over the step (Franklin, Powell & Workman, *Digital
Control of Dynamic Systems*, Sec 6.3.2).
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import eigh, expm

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


def foh_discretisation(Mr: np.ndarray, Cr: np.ndarray, Kr: np.ndarray, h: float
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Phi (2r, 2r), Gam0 (2r, r), Gam1 (2r, r)) of the reduced model M x'' + C x' + K x = f
    for a step h s under a first-order hold of f (see the module docstring).

    With the state matrix A = W diag(lambda) W^-1 the integrals are closed-form per eigenvalue:
    Phi = W e^(lambda h) W^-1, Gam_a = W (e^(lambda h) - 1)/lambda W^-1 B (the step's integral of
    e^(A(h - tau)) B), Gam1 = W (e^(lambda h) - 1 - lambda h)/(lambda^2 h) W^-1 B, Gam0 = Gam_a - Gam1.
    When the eigenvectors are ill-conditioned the augmented matrix exponential is used instead.
    """
    r = Mr.shape[0]
    Minv = np.linalg.inv(Mr)
    A = np.block([[np.zeros((r, r)), np.eye(r)], [-Minv @ Kr, -Minv @ Cr]])
    B = np.vstack([np.zeros((r, r)), Minv])
    lam, W = np.linalg.eig(A)
    if np.linalg.cond(W) < 1e8 and np.all(np.abs(lam) * h > 1e-6):
        Winv = np.linalg.inv(W)
        e = np.exp(lam * h)
        a = (e - 1) / lam
        b = (e - 1 - lam * h) / (lam * lam * h)
        WB = Winv @ B
        Phi = np.real((W * e) @ Winv)
        Ga = np.real((W * a) @ WB)
        G1 = np.real((W * b) @ WB)
        return Phi, Ga - G1, G1
    n = 2 * r
    big = np.zeros((n + 2 * r, n + 2 * r))
    big[:n, :n] = A * h
    big[:n, n:n + r] = B * h
    big[n:n + r, n + r:] = np.eye(r)
    E = expm(big)
    return E[:n, :n], E[:n, n:n + r] - E[:n, n + r:], E[:n, n + r:]

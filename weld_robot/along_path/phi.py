"""The phi-functions of exponential integrators and the frozen systems' modal decomposition
(plain numpy): what the stepping's exact piece maps are made of.

A frozen system x' = A x + b(t) with A = W diag(lambda) W^-1 and a polynomial forcing b(t) =
sum_p b_p t^p is advanced over a piece of length tau in modal coordinates by e^(lambda tau) and
the phi-functions phi_k(z) = sum_j z^j / (j + k)!: x(tau) = W [e^(lambda tau) W^-1 x(0) + sum_p p!
tau^(p+1) phi_(p+1)(lambda tau) W^-1 b_p] (:mod:`weld_robot.along_path.pieces`).
"""
from __future__ import annotations

import math

import numpy as np

def series_radius(order: int) -> float:
    """|z| below which :func:`phi_functions` sums phi_order by its series: where the recursion
    from e^z would lose more than a factor 10 to cancellation (order! / |z|^order), at least 1."""
    return max(1.0, (math.factorial(order) / 10.0) ** (1.0 / max(order, 1)))


def phi_functions(z: np.ndarray, order: int) -> np.ndarray:
    """phi_0 ... phi_order (order + 1, *z.shape) of complex z: phi_k(z) = sum_j z^j / (j + k)!.
    Where |z| < R (:func:`series_radius`: 1 up to order 3, 2.8 at 8, 4.7 at 13): phi_order by its
    series (Horner, terms until R^j order! / (j + order)! < 1e-17), the lower ones by
    phi_(k-1) = 1/(k-1)! + z phi_k; elsewhere from phi_0 = e^z by phi_k = (phi_(k-1) - 1/(k-1)!) / z,
    which for Re z <= 0 (decaying modes, all the stepping uses) loses at most order! / R^order <= 10
    to cancellation (tests/along_path/test_phi.py holds them to their integral definition)."""
    z = np.asarray(z, complex)
    out = np.empty((order + 1,) + z.shape, complex)
    R = series_radius(order)
    small = np.abs(z) < R
    zs, zl = z[small], z[~small]
    terms = 20
    while R ** terms * math.factorial(order) / math.factorial(terms + order) > 1e-17:
        terms += 1
    acc = np.full(zs.shape, 1.0 / math.factorial(terms - 1 + order), complex)
    for j in range(terms - 2, -1, -1):
        acc = acc * zs + 1.0 / math.factorial(j + order)
    low = [acc]
    for k in range(order, 0, -1):
        low.append(1.0 / math.factorial(k - 1) + zs * low[-1])
    rec = [np.exp(zl)]
    for k in range(1, order + 1):
        rec.append((rec[-1] - 1.0 / math.factorial(k - 1)) / zl)
    for k in range(order + 1):
        out[k][small] = low[order - k]
        out[k][~small] = rec[k]
    return out


def modal_decomposition(M: np.ndarray, C: np.ndarray, K: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues lambda (k, 2m), eigenvectors W (k, 2m, 2m) and W^-1 of the state matrices
    A = [[0, I], [-M^-1 K, -M^-1 C]] of frozen systems (k, m, m)."""
    k, m, _ = M.shape
    Minv = np.linalg.inv(M)
    A = np.zeros((k, 2 * m, 2 * m))
    A[:, :m, m:] = np.eye(m)
    A[:, m:, :m] = -Minv @ K
    A[:, m:, m:] = -Minv @ C
    lam, W = np.linalg.eig(A)
    return lam, W, np.linalg.inv(W)

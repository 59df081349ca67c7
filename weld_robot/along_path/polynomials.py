"""A piece's input as polynomials in time (plain numpy): ascending coefficients along the last axis.

On each piece the law's s(t) is one polynomial, so u = [sddot, sdot^2, sdot] is one too, and so is
u~ = [u; (s - s_f) u], the input that also carries the static map's change along the path about
the position s_f the piece's structure is frozen at (:mod:`weld_robot.along_path.stepping`).
"""
from __future__ import annotations

import numpy as np


def polynomial_derivative(c: np.ndarray) -> np.ndarray:
    """Ascending coefficients (..., D - 1) of the derivative of polynomials c (..., D)."""
    return c[..., 1:] * np.arange(1, c.shape[-1])


def polynomial_square(c: np.ndarray) -> np.ndarray:
    """Ascending coefficients (..., 2D - 1) of the squares of polynomials c (..., D)."""
    D = c.shape[-1]
    out = np.zeros(c.shape[:-1] + (2 * D - 1,))
    for i in range(D):
        out[..., i:i + D] += c[..., i:i + 1] * c
    return out


def polynomial_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Ascending coefficients (..., A + B - 1) of the products of polynomials a (..., A) and b (..., B)."""
    A, B = a.shape[-1], b.shape[-1]
    out = np.zeros(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]) + (A + B - 1,))
    for i in range(A):
        out[..., i:i + B] += a[..., i:i + 1] * b
    return out


def piece_input(taylor: np.ndarray, s_frozen: np.ndarray) -> np.ndarray:
    """Ascending coefficients (..., 6, L) in t of a piece's input u~ = [u; (s - s_f) u], u =
    [sddot, sdot^2, sdot], from the Taylor coefficients (..., D) of s(t) about the piece's start
    and the position s_f (...) its structure is frozen at (L = 3D - 4)."""
    sd = polynomial_derivative(taylor)
    sdd = polynomial_derivative(sd)
    parts = [sdd, polynomial_square(sd), sd]
    L = 2 * taylor.shape[-1] - 3
    u = np.zeros(taylor.shape[:-1] + (3, L))
    for c, p in enumerate(parts):
        u[..., c, :p.shape[-1]] = p
    offset = taylor.copy()
    offset[..., 0] -= s_frozen
    w = polynomial_product(offset[..., None, :], u)
    return np.concatenate([np.pad(u, [(0, 0)] * (u.ndim - 1) + [(0, w.shape[-1] - L)]), w], axis=-2)


def polynomial_value(c: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Polynomials c (..., L) (ascending) at t (broadcasting with c[..., 0])."""
    out = c[..., -1]
    for j in range(c.shape[-1] - 2, -1, -1):
        out = out * t + c[..., j]
    return out

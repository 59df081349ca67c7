"""Exact integrals over a piece of the frozen system's response (plain numpy): the ringing
integrals and Eq 57's moments.

Over windows given to :meth:`weld_robot.along_path.stepping.FlexTables.advance` (the weld window
and the hold after the stop, whose ends cut the pieces) the integral of |o|^2, o = T(s) d the
torch's oscillatory deviation (translation, T = T_f + T'_f (s_mid - s_f) at the piece's middle), is
computed exactly per piece in closed form (:func:`ringing_integral`) for the frozen system, so the
cruise and residual RMS do not depend on the sampling (the trapezoid of samples misses a ringing
of a few hertz sampled at the pieces: docs/results.md).  Likewise, over a ``profile`` window (the
motion [0, T]), the integrals of e and e^2 per torch component, e = T d + Q u the motion-induced
deviation that Eq 57 takes the RMS of (:func:`profile_moments`).

A piece's modal state obeys z' = lam z + sum_p beta_p t^p; its solution is e^(lam t) alpha + pi(t)
with pi the polynomial particular solution (:func:`particular_solution`), so every integral is a
sum of exponential integrals in closed form (:func:`free_gram`,
:func:`monomial_exponential_integrals`).
"""
from __future__ import annotations

import math

import numpy as np

from weld_robot.along_path.phi import phi_functions


def monomial_exponential_integrals(z: np.ndarray, tau: np.ndarray, order: int) -> np.ndarray:
    """int_0^tau e^(z t / tau) t^k dt for k = 0 ... order - 1: (order, *z.shape), z complex and
    tau broadcasting with it; = tau^(k+1) sum_j (-1)^j k! / (k - j)! phi_(j+1)(z), from
    t^k = (tau - (tau - t))^k and int_0^tau e^(z (tau - t) / tau) t^j dt = j! tau^(j+1) phi_(j+1)(z)
    (no e^(-z), which would overflow for a stiff decaying mode)."""
    phi = phi_functions(z, order)
    out = np.zeros((order,) + np.shape(z), complex)
    for k in range(order):
        for j in range(k + 1):
            out[k] += (-1) ** j * math.factorial(k) / math.factorial(k - j) * phi[j + 1]
        out[k] *= tau ** (k + 1)
    return out


def free_gram(lam: np.ndarray, R: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """(R^H R) * int_0^tau e^((conj lam_i + lam_j) t) dt (M, n, n): the free response's share of
    :func:`ringing_integral`, alpha^H G alpha; lam (M, n), R (M, c, n), tau (M,)."""
    lt = lam * tau[:, None]
    pair = np.conj(lt)[:, :, None] + lt[:, None, :]
    return (np.swapaxes(R.conj(), 1, 2) @ R) * (tau[:, None, None] * phi_functions(pair, 1)[1])


def particular_solution(lam: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """Coefficients c (M, P, n) of the polynomial solution pi(t) = sum_k c_k t^k of the modal
    system z' = lam z + sum_p beta_p t^p: lam (M, n), beta (M, P, n); c_(P-1) = -beta_(P-1) /
    lam, c_k = ((k + 1) c_(k+1) - beta_k) / lam."""
    M, P, n = beta.shape
    c = np.zeros((M, P, n), complex)
    c[:, P - 1] = -beta[:, P - 1] / lam
    for k in range(P - 2, -1, -1):
        c[:, k] = ((k + 1) * c[:, k + 1] - beta[:, k]) / lam
    return c


def ringing_integral(lam: np.ndarray, R: np.ndarray, z0: np.ndarray, beta: np.ndarray, tau: np.ndarray,
                     gram: np.ndarray | None = None) -> np.ndarray:
    """int_0^tau |R z(t)|^2 dt (M,), exactly, for the modal system z' = lam z + sum_p beta_p t^p,
    z(0) = z0, seen through R (R z real): lam (M, n), R (M, c, n), z0 (M, n), beta (M, P, n),
    tau (M,); ``gram``: :func:`free_gram` of the same pieces, when known (tabulated).

    z(t) = e^(lam t) alpha + pi(t), pi = sum_k c_k t^k the polynomial particular solution
    (c_(P-1) = -beta_(P-1) / lam, c_k = ((k + 1) c_(k+1) - beta_k) / lam) and alpha = z0 - c_0.
    With V = R diag(alpha) and the real r_k = R c_k, the integral is the sum of
    V_i^H V_j int e^((conj lam_i + lam_j) t), 2 Re V_i^H r_k int t^k e^(conj lam_i t) and
    r_k . r_l tau^(k+l+1) / (k + l + 1), the exponential integrals by
    :func:`monomial_exponential_integrals`.

    Exact up to rounding, which the three terms' cancellation amplifies when |lam| tau is small
    against the forcing's variation over the piece (c_k grows as k! beta_k / lam^(k+1)); the
    stepping's tests hold the integrals to 1e-9 at 2.5-160 ms steps (an independent check's figures
    are in docs/results.md).  A zero eigenvalue (a structure free to move rigidly) is not allowed."""
    M, P, n = beta.shape
    c = particular_solution(lam, beta)
    alpha = z0 - c[:, 0]
    V = R * alpha[:, None, :]                                           # (M, c, n)
    r = (c @ np.swapaxes(R, 1, 2)).real                                 # (M, P, c)
    G = free_gram(lam, R, tau) if gram is None else gram
    free = (alpha.conj()[:, None, :] @ G @ alpha[:, :, None])[:, 0, 0].real
    lt = lam * tau[:, None]
    e_one = monomial_exponential_integrals(np.conj(lt), tau[:, None], P)   # (P, M, n)
    cross = 2 * np.einsum("mai,mka,kmi->m", V.conj(), r, e_one).real
    k = np.arange(P)
    pw = k[:, None] + k[None, :] + 1
    forced = np.einsum("mka,mla,mkl->m", r, r, tau[:, None, None] ** pw / pw)
    return free + cross + forced


def profile_moments(lam: np.ndarray, R: np.ndarray, z0: np.ndarray, beta: np.ndarray, tau: np.ndarray,
                    poly: np.ndarray, exp_pairs: np.ndarray | None = None) -> np.ndarray:
    """[int_0^tau o_a dt, int_0^tau o_a^2 dt] per component a (M, 2, c), exactly, for o = R z +
    p(t): the modal system z' = lam z + sum_p beta_p t^p, z(0) = z0 (as :func:`ringing_integral`:
    lam (M, n), R (M, c, n) with R z real, z0 (M, n), beta (M, P, n), tau (M,)) plus a real
    polynomial p(t) = sum_k poly_k t^k (poly (M, L, c)); ``exp_pairs``: int_0^tau e^((conj lam_i +
    lam_j) t) dt (M, n, n) when known (:func:`free_gram` with R = 1).

    With z = e^(lam t) alpha + pi(t) (:func:`particular_solution`), V = R diag(alpha) and the real
    r_k = R c_k + poly_k: int o_a = Re sum_i V_ai tau phi_1(lam_i tau) + sum_k r_ka tau^(k+1) / (k + 1)
    and int o_a^2 the three terms of :func:`ringing_integral`, per component instead of summed."""
    M, P, n = beta.shape
    c = particular_solution(lam, beta)
    alpha = z0 - c[:, 0]
    V = R * alpha[:, None, :]                                           # (M, c, n)
    L = poly.shape[1]
    K = max(P, L)
    r = np.zeros((M, K, R.shape[1]))
    r[:, :P] = (c @ np.swapaxes(R, 1, 2)).real
    r[:, :L] += poly
    lt = lam * tau[:, None]
    phi1 = phi_functions(lt, 1)[1]
    k = np.arange(K)
    mean = (V * (tau[:, None] * phi1)[:, None, :]).sum(-1).real + np.einsum("mka,mk->ma", r, tau[:, None] ** (k + 1) / (k + 1))
    if exp_pairs is None:
        exp_pairs = free_gram(lam, np.ones((M, 1, n)), tau)
    free = np.einsum("mai,mij,maj->ma", V.conj(), exp_pairs, V).real
    e_one = monomial_exponential_integrals(np.conj(lt), tau[:, None], K)   # (K, M, n)
    cross = 2 * np.einsum("mai,mka,kmi->ma", V.conj(), r, e_one).real
    pw = k[:, None] + k[None, :] + 1
    forced = np.einsum("mka,mla,mkl->ma", r, r, tau[:, None, None] ** pw / pw)
    return np.stack([mean, free + cross + forced], axis=1)

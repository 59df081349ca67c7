"""Stepping the reduced structure along the path for a batch of candidates, exactly for the
timing laws' piecewise-polynomial inputs (plain numpy).

The motion-induced Ritz coordinates y obey M y'' + C y' + K y = f u(t), u = [sddot, sdot^2, sdot],
with M, C, K, f depending on the path position s.  The motion is cut into **pieces**: at the
samples (``samples`` to a Drake step of ``step`` s), at the law's breakpoints (jerk switches,
start, end, a shaper's impulse times) and at the step's end.  On each piece

* the structure's M, C, K are taken at the dynamics grid point s_f nearest the piece's middle
  position (a grid ``refine`` times finer than the tables', the matrices interpolated by a cubic
  spline in s: linear interpolation kinks A(s) at every table point), while the static response
  it is pulled to follows the path: y_s = S(s) u with S(s) = S_f + S'_f (s - s_f) (S = K^-1 f,
  S' its slope on the fine grid), the load K_f S(s) u; so the equilibrium moves continuously from
  piece to piece instead of in a staircase whose steps, one per piece, would ring the structure;
* the law's s(t) is one polynomial, so the input u~ = [u; (s - s_f) u] is a polynomial in time.

With d = y - y_s the state x = [d; y'] obeys x' = A x + B S~ u~', A = [[0, I], [-M^-1 K,
-M^-1 C]], B = [-I; 0], S~ = [S_f; S'_f]; in modal coordinates (A = W diag(lambda) W^-1) a piece
of length tau with u~' = sum_p g_p t^p maps x to W [e^(lambda tau) W^-1 x + sum_p p! tau^(p+1)
phi_(p+1)(lambda tau) W^-1 B S~ g_p], phi_k the phi-functions of exponential integrators.  Where
the frozen system changes from one piece to the next, y and y' are kept and d takes the new
static map.

**A varying within a piece.**  The path moves on within a piece, and A(s) with it: A = A_f +
A'_f sigma(t), sigma(t) = s(t) - s_f taken about the piece's middle as sigma_0 + sigma_1 (t -
tau / 2) (its offset from the grid point and the speed there; ``VARIATION_ORDER``).  The pieces'
maps carry the first-order term in A': the free map's change int_0^tau e^(A (tau - t)) A'
sigma(t) e^(A t) dt (closed form in modal coordinates, :func:`pair_kernels`) and the forced
response's (:meth:`FlexTables._lag_variation`).  Without it an 80 ms piece in the fast regime
(0.4 m/s) sweeps the first mode's frequency across several percent and is parametrically
resonant with it: cruise 1.6 % off against 1 ms pieces, 0.25 % with it.

**What is exact.**  For a structure that does not change along the path (A' = 0), each piece is
stepped **exactly**, to rounding, for any length and any breakpoints: a single-mode oscillator
matches its closed form to 1e-9 of its peak (asserted) at 10-160 ms steps under dual-S and
quintic laws with breakpoints anywhere (tests/along_path/test_stepping.py).  The pieces of the common length (the samples' spacing)
use tables made once per length (their maps per unit sigma_r); the rest are computed.

**Ringing integrals.**  Over windows given to :meth:`FlexTables.advance` (the weld window and the
hold after the stop, whose ends cut the pieces) the integral of |o|^2, o = T(s) d the torch's
oscillatory deviation (translation, T = T_f + T'_f (s_mid - s_f) at the piece's middle), is computed
exactly per piece in closed form (:func:`ringing_integral`) for the frozen system, so the cruise
and residual RMS do not depend on the sampling: integrating samples of a 5-6 Hz ringing taken
every 80 ms errs by up to 18 %.  Likewise, over a ``profile`` window (the motion [0, T]), the
integrals of e and e^2 per torch component, e = T d + Q u the motion-induced deviation that
Eq 57 takes the RMS of (:func:`profile_moments`): in the fast regime 80 ms samples miss Eq 57
by 2-3 %, the integrals over 80 ms pieces are within 0.06 % of 1 ms samples.

**What is not exact.**  The pose dependence within a piece beyond the first order in A' and
beyond sigma's linear term, and the ringing integral's (taken at the frozen system with the
piece's end states).  Against an ODE solver for a mode stiffening 40 % along the path, at 80 ms
pieces: 1.8e-5 of the peak (tests/along_path/test_stepping.py).  Against 1 ms pieces of the whole
model, 12 random candidates, 8 coordinates stepped at 80 ms: the paper's regime cruise RMS
0.021 %, residual 0.005 %; the fast regime 0.25 % and 0.05 % (benchmarks/bench_stepping.py
measures 100).  The step guard keeps measuring it (:mod:`weld_robot.evaluation.fidelity`).
(Blending the two neighbouring grid points' solutions instead, which interpolates the transition
maps, is smooth but projects coordinates that relax within a piece onto two different slow
subspaces at every piece, a drift that grows as the pieces shrink: it was tried and measured.)

The torch at a sample instant: T y plus the static gravity sag, and the quasi-static Q u at the
sample's own position.  A candidate's state (3m,) is [d; y'; y_s] at its last update.

**A joint feed-forward** (the dynamic compensation, :mod:`weld_robot.along_path.feedforward`):
with the commanded joints q(s) + D(s) u, the coordinates stepped are y_a = y + Psi D u, which
move with the commanded joints; their load is f u + K Psi D u plus C Psi D u' (a load per unit
u', which enters the pieces' affine maps beside the static map's B S u'), and the torch relative
to the commanded pose is T y_a - T Psi D u (:func:`tabulate`).
"""
from __future__ import annotations

import dataclasses as dc
import math

import numpy as np
from scipy.interpolate import CubicSpline

from weld_robot.along_path.grid import Grid, lerp, segments, weighted
from weld_robot.along_path.reduced import ReducedPath, reduce_along_path
from weld_robot.along_path.rigid import RigidTables
from weld_robot.flex.model import FlexModel

def series_radius(order: int) -> float:
    """|z| below which :func:`phi_functions` sums phi_order by its series: where the recursion
    from e^z would lose more than a factor 10 to cancellation (order! / |z|^order), at least 1."""
    return max(1.0, (math.factorial(order) / 10.0) ** (1.0 / max(order, 1)))


def phi_functions(z: np.ndarray, order: int) -> np.ndarray:
    """phi_0 ... phi_order (order + 1, *z.shape) of complex z: phi_k(z) = sum_j z^j / (j + k)!.
    Where |z| < R (:func:`series_radius`: 1 up to order 3, 2.8 at 8, 4.7 at 13): phi_order by its
    series (Horner, terms until R^j order! / (j + order)! < 1e-17), the lower ones by
    phi_(k-1) = 1/(k-1)! + z phi_k; elsewhere from phi_0 = e^z by phi_k = (phi_(k-1) - 1/(k-1)!) / z,
    which for Re z <= 0 (decaying modes, all this module uses) loses at most order! / R^order <= 10
    to cancellation.  Measured against 40-digit arithmetic for Re z <= 0, orders 1-13: worst
    relative error 1.8e-13 (phi_0 just inside R; phi_1 and above 1.6e-15)."""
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


# The path position within a piece is taken to the power VARIATION_ORDER - 1 of (t - tau / 2):
# 2 keeps its offset from the grid point and its speed at the middle (sigma, sdot).  3 (adding
# sddot / 2) took the fast regime's residual from 0.049 to 0.009 % of a 1 ms run but not its cruise
# (0.245 %), for 14 % more time: not worth it.
VARIATION_ORDER = 2


def pair_kernels(x: np.ndarray, orders: int = VARIATION_ORDER) -> np.ndarray:
    """For eigenvalue pairs of a piece, x = lambda tau (..., n): K_r,ij = int_0^1 e^(x_i (1 - th)
    + x_j th) (th - 1/2)^r d th for r < ``orders`` (orders, ..., n, n), from the moments I_k =
    int e^(...) th^k d th: with d = x_j - x_i, I_0 = (e^(x_j) - e^(x_i)) / d and I_k =
    (e^(x_j) - k I_(k-1)) / d where |d| >= 1 (integration by parts; it loses at most k! / |d|^k
    to cancellation), else e^(x_i) sum_l d^l / (l! (l + k + 1)) (20 terms: below 1e-19).  Only the
    modes' own e^(x) appear, so nothing overflows for decaying modes."""
    e = np.exp(x)
    ea, eb = e[..., :, None], e[..., None, :]
    d = x[..., None, :] - x[..., :, None]
    small = np.abs(d) < 1.0
    dl = np.where(small, 1.0, d)                             # the recursion where |d| >= 1
    moments = [(eb - ea) / dl]
    for k in range(1, orders):
        moments.append((eb - k * moments[-1]) / dl)
    if small.any():                                          # the series where |d| < 1
        ds, es = d[small], np.broadcast_to(ea, d.shape)[small]
        for k in range(orders):
            acc = np.zeros(ds.shape, complex)
            for l in range(19, -1, -1):                      # Horner in d
                acc = acc * ds + 1.0 / (math.factorial(l) * (l + k + 1))
            moments[k][small] = es * acc
    return np.stack([sum(math.comb(r, k) * (-0.5) ** (r - k) * moments[k] for k in range(r + 1))
                     for r in range(orders)])


def centred_powers(tau: np.ndarray, orders: int = VARIATION_ORDER) -> np.ndarray:
    """Ascending coefficients in t (..., orders, orders) of (t - tau / 2)^r, r < ``orders``."""
    out = np.zeros(np.shape(tau) + (orders, orders))
    for r in range(orders):
        for j in range(r + 1):
            out[..., r, j] = math.comb(r, j) * (-0.5 * tau) ** (r - j)
    return out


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
    against the forcing's variation over the piece (c_k grows as k! beta_k / lam^(k+1)): an
    independent check measured 5e-14 from a generic state, 2.5e-8 from rest over a 0.1 ms piece,
    1.4e-11 end to end for a quintic at 80 ms; the modes stepped here have |lam| >= 30 1/s.  A
    zero eigenvalue (a structure free to move rigidly) is not allowed."""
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


@dc.dataclass(frozen=True)
class FlexTables:
    """The reduced structure along the path, for a batch of candidates stepped every ``step`` s
    (see the module docstring).  Per grid point: the frozen state matrices' modal decomposition,
    the static map S = K^-1 f per unit [sddot, sdot^2, sdot], the torch maps."""
    s: np.ndarray               # (k,) m
    dynamics_s: np.ndarray      # (kf,) m: the finer grid the frozen systems are taken from
    lam: np.ndarray             # (kf, 2m) eigenvalues of A (1/s) there
    W: np.ndarray               # (kf, 2m, 2m) its eigenvectors
    Winv: np.ndarray            # (kf, 2m, 2m) their inverse
    dynamics_loads: np.ndarray  # (kf, 3, m) f there
    dynamics_stiffness: np.ndarray  # (kf, m, m) K there
    dynamics_mass: np.ndarray   # (kf, m, m) M there
    static: np.ndarray          # (k, 3, m) y_s per unit sddot, sdot^2, sdot (K^-1 f_1, K^-1 f_2, K^-1 f_3)
    loads: np.ndarray           # (k, 3, m): load on y per unit sddot, sdot^2, sdot
    stiffness: np.ndarray       # (k, m, m) K of the stepped coordinates
    mass: np.ndarray            # (k, m, m) M of the stepped coordinates
    torch: np.ndarray           # (k, 6, m): torch elastic displacement per unit y
    torch_static: np.ndarray    # (k, 6): static gravity deflection of the torch, reduced model
    static_full: np.ndarray     # (k, 6): the same, full model
    quasi_static: np.ndarray    # (k, 6, 3): torch quasi-static displacement per sddot, sdot^2, sdot
    frequencies_hz: np.ndarray  # (k, m): the full model's first natural frequencies along the path
    basis: np.ndarray | None    # (N, r): the Ritz vectors, U = basis @ y (None when condensed)
    step: float                 # s, h
    first_mode_hz: float        # at mid-path
    first_mode_damping: float   # damping ratio of that mode
    reduced: ReducedPath | None = None
    dynamics_rate_loads: np.ndarray | None = None   # (kf, 3, m): load per unit u' (a joint feed-forward's servo damping)

    def __post_init__(self) -> None:
        object.__setattr__(self, "grid", Grid(self.s))
        object.__setattr__(self, "dynamics_grid", Grid(self.dynamics_s))
        object.__setattr__(self, "_phi_tables", {})           # memo: phi-functions per piece length
        m = self.r
        # the frozen systems' static maps S = K^-1 f (kf, 3, m), and S (W^-1 B)^T (kf, 3, 2m) with
        # B = [-I; 0]: the modal forcing per unit u' (d' = v - S u')
        static = np.swapaxes(np.linalg.solve(self.dynamics_stiffness, np.swapaxes(self.dynamics_loads, 1, 2)), 1, 2)
        object.__setattr__(self, "dynamics_static", static)
        # within a piece the static map follows the path, S(s) = S_f + S'_f (s - s_f) (S' by central
        # differences on the fine grid): the maps per unit u~ = [u; (s - s_f) u] (kf, 6, m)
        slope = np.gradient(static, self.dynamics_s, axis=0)
        object.__setattr__(self, "_static_ext", np.concatenate([static, slope], axis=1))
        Q = -self._static_ext @ np.swapaxes(self.Winv[:, :, :m], 1, 2)
        if self.dynamics_rate_loads is not None:      # a load H u' adds W^-1 [0; M^-1 H] per unit u'
            MinvH = np.swapaxes(np.linalg.solve(self.dynamics_mass, np.swapaxes(self.dynamics_rate_loads, 1, 2)), 1, 2)
            Q[:, :3] += MinvH @ np.swapaxes(self.Winv[:, :, m:], 1, 2)
        object.__setattr__(self, "_Q", Q)
        # the frozen systems' change along the path, dA/ds in their modal coordinates (kf, 2m, 2m):
        # the pieces' first-order correction for A varying within them (:meth:`_variation`)
        A = ((self.W * self.lam[:, None, :]) @ self.Winv).real
        object.__setattr__(self, "_A1", self.Winv @ np.gradient(A, self.dynamics_s, axis=0) @ self.W)
        # the torch per unit modal coordinate at the frozen systems' points, and its slope along
        # the path, T = T_f + T'_f (s_mid - s_f) at a piece's middle (kf, 2, 6, 2m): o = T d, the
        # oscillatory deviation the ringing integrals measure (its translation, ``_R``), and with
        # the quasi-static map Q (u -> torch) and its slope (kf, 2, 6, 3) the motion-induced
        # deviation T d + Q u that Eq 57 integrates (:meth:`FlexTables._profile`)
        T = smooth(self.s, self.torch, self.dynamics_s)
        T = np.stack([T, np.gradient(T, self.dynamics_s, axis=0)], axis=1)
        object.__setattr__(self, "_R6", T @ self.W[:, None, :m, :])
        object.__setattr__(self, "_R", self._R6[:, :, :3])
        Q6 = smooth(self.s, self.quasi_static, self.dynamics_s)
        object.__setattr__(self, "_Q6", np.stack([Q6, np.gradient(Q6, self.dynamics_s, axis=0)], axis=1))
        # the static map and the torch as segments' start values and changes (one product each)
        object.__setattr__(self, "_static", segments(self.static, axis=1))
        # the condensed coordinates' own static response to the load (mode-acceleration correction,
        # zero when nothing is condensed): Q - T S, so that T y + (Q - T S) u is exact when static
        correction = self.quasi_static - np.einsum("kim,kjm->kij", self.torch, self.static)
        torch = np.concatenate([self.quasi_static, correction, self.torch, self.torch_static[:, :, None]], axis=2)
        object.__setattr__(self, "_torch", segments(torch, axis=2))
        # which of v's parts each torch output sums: quasi-static (u), vibration (the correction's u
        # and y), total (those and the sag)
        parts = np.array([[1, 0, 0]] * 3 + [[0, 1, 1]] * (3 + m) + [[0, 0, 1]], float)
        object.__setattr__(self, "_parts", np.tile(parts, (2, 1)))

    @property
    def r(self) -> int:
        """Stepped coordinates m."""
        return self.loads.shape[2]

    def locate(self, s) -> tuple[np.ndarray, np.ndarray]:
        """Segment indices and weights (N,) of path positions s (N,) in the tables' grid."""
        return self.grid.locate(s)

    def static_map(self, at) -> np.ndarray:
        """The static map S (N, 3, m) at located path positions."""
        i, w = at
        seg = self._static[i]                                            # (N, 6, m)
        return seg[:, :3] + w[:, None, None] * seg[:, 3:]

    def static_response(self, s, sd, sdd, at=None) -> np.ndarray:
        """The quasi-static y_s (N, m) at path states (N,) (``at``: their location in the grid,
        when known)."""
        i, w = self.locate(s) if at is None else at
        U = weighted(np.stack([sdd, sd * sd, sd], axis=1), w)
        return np.matmul(U[:, None, :], self._static[i])[:, 0]

    def initial_state(self, s, sd, sdd) -> np.ndarray:
        """At rest relative to the quasi-static response of path states (N,): (N, 3m)."""
        s, sd, sdd = (np.atleast_1d(np.asarray(x, float)) for x in (s, sd, sdd))
        ys = self.static_response(s, sd, sdd)
        return np.concatenate([np.zeros((len(s), 2 * self.r)), ys], axis=1)

    def advance(self, state: np.ndarray, t_start: float, t_end: float, laws,
                sample_times: np.ndarray | None = None, windows: np.ndarray | None = None,
                profile: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every candidate from t_start to t_end s along its law (a :class:`LawBatch`), exactly for
        each frozen piece (module docstring).  Returns the state at t_end (N, 3m), the
        motion-induced coordinates y (N, S, m) at ``sample_times`` (N, S) in [t_start, t_end]
        (default: t_end), and the ringing integrals (N, W) m^2 s of the step: int |o|^2 dt over
        the part of each of ``windows`` (N, W, 2) s [start, end] inside the step, o = T d the
        torch's oscillatory deviation (translation), exact on every piece
        (:func:`ringing_integral`; W = 0 without windows).  With a ``profile`` window (N, 2) s,
        12 more columns follow: [int e_a dt (6), int e_a^2 dt (6)] over its part inside the step,
        e = T d + Q u the torch's motion-induced deviation [m; rad] (what Eq 57 takes the RMS of
        about its mean), exact on every piece for the frozen system (:func:`profile_moments`;
        T and Q at the piece's middle)."""
        m, N = self.r, len(state)
        ts = np.full((N, 1), t_end) if sample_times is None else np.clip(sample_times, t_start, t_end)
        S = ts.shape[1]
        windows = np.zeros((N, 0, 2)) if windows is None else np.asarray(windows, float)
        if t_end <= t_start:
            return (state.copy(), np.repeat(self.coordinates(state)[:, None, :], S, axis=1),
                    np.zeros(windows.shape[:2]))
        # the pieces: split at the breakpoints inside the step, at the windows' ends, at the
        # samples and at t_end
        cuts = [laws.breaks, windows.reshape(N, -1)] + ([] if profile is None else [np.asarray(profile, float)])
        br = np.concatenate(cuts, axis=1)
        br = np.where((br > t_start) & (br < t_end), br, np.inf)
        nb = int(np.isfinite(br).sum(axis=1).max())
        events = np.concatenate([ts, np.full((N, 1), t_end)]
                                + ([np.minimum(np.sort(br, axis=1)[:, :nb], t_end)] if nb else []), axis=1)
        order = np.argsort(events, axis=1, kind="stable")
        b = np.take_along_axis(events, order, axis=1)                    # (N, E) ends of the pieces
        a = np.concatenate([np.full((N, 1), t_start), b[:, :-1]], axis=1)
        tau = b - a
        E = b.shape[1]
        where = np.argsort(order, axis=1)[:, :S + 1]                     # the piece each sample ends
        # each piece: the frozen system of the dynamics' grid point nearest its middle, its input
        # u(t) a polynomial from the piece's start (u = [sddot, sdot^2, sdot])
        mid = 0.5 * (a + b)
        taylor = laws.taylor(a, mid)                                     # (N, E, D) s about a
        s_mid = polynomial_value(taylor, 0.5 * tau)                      # s at the middle (N, E)
        i, w = self.dynamics_grid.locate(s_mid.ravel())
        g = (i + (w >= 0.5)).reshape(N, E)
        sf = self.dynamics_s[g]                                          # (N, E) where each piece is frozen
        inp = piece_input(taylor, sf)                                    # u~ = [u; (s - s_f) u] (N, E, 6, L)
        rate = polynomial_derivative(inp)                                # u~' (N, E, 6, P)
        P = rate.shape[-1]
        Sg = self._static_ext[g]                                         # (N, E, 6, m)
        ys_a = (inp[:, :, None, :, 0] @ Sg)[:, :, 0]                     # the static response at a
        # the previous piece's static response there: the same u, its own frozen point
        u_a = inp[:, 1:, :3, 0]
        before = np.concatenate([u_a, (taylor[:, 1:, :1] - sf[:, :-1, None]) * u_a], axis=-1)
        prev = np.concatenate([state[:, None, 2 * m:], (before[:, :, None, :] @ Sg[:, :-1])[:, :, 0]], axis=1)
        jump = prev - ys_a                          # d's change where the frozen system changes (y kept)
        # each piece as an affine map x -> Phi x + c of x = [d; v] (real), to first order in A's
        # change within it, A_f + A'_f (sigma + sdot (t - tau / 2)) (sigma, sdot at its middle):
        # from tables for the pieces of the common length (the samples' spacing), computed for
        # the others (those that end at a breakpoint)
        sd_taylor = polynomial_derivative(taylor)
        terms = [s_mid - sf, polynomial_value(sd_taylor, 0.5 * tau)]      # s - s_f about the middle (N, E, R)
        if VARIATION_ORDER > 2:
            terms.append(0.5 * polynomial_value(polynomial_derivative(sd_taylor), 0.5 * tau))
        sigma = np.stack(terms[:VARIATION_ORDER], axis=-1)
        common = (t_end - t_start) / S
        Phi, c = np.empty((N, E, 2 * m, 2 * m)), np.empty((N, E, 2 * m))
        if abs(common * S - self.step) <= 1e-9 * self.step:            # a full step: tables for its pieces
            Phi_c, Gam_c = self._transition(common, P)
            common = self._common
            hit = np.abs(tau - common) <= 1e-12 * common
            if hit.any():
                gh, K = g[hit], int(hit.sum())
                weights = np.concatenate([np.ones((K, 1)), sigma[hit]], axis=-1)[:, None, :]   # (K, 1, 1 + R)
                Phi[hit] = (weights @ Phi_c[gh].reshape(K, -1, 4 * m * m)).reshape(K, 2 * m, 2 * m)
                c[hit] = (weights @ (Gam_c[gh] @ rate[hit].reshape(K, 1, -1, 1))[..., 0])[:, 0]
        else:                        # a shorter last step: its few pieces computed, no table for their length
            hit = np.zeros(tau.shape, bool)
        empty = tau <= 0.0                                               # zero-length pieces: nothing happens
        if empty.any():
            Phi[empty], c[empty] = np.eye(2 * m), 0.0
        miss = ~(hit | empty)
        if miss.any():
            Phi[miss], c[miss] = self._pieces(g[miss], tau[miss], rate[miss], sigma[miss])
        c = c + (Phi[..., :m] @ jump[..., None])[..., 0]                # the jump on d, then the piece
        rows = np.arange(N)[:, None]
        x = state[:, :2 * m, None].copy()
        xs = np.empty((E, N, 2 * m))
        for e in range(E):
            x = Phi[:, e] @ x
            x[:, :, 0] += c[:, e]
            xs[e] = x[:, :, 0]
        ringing = self._ringing(state, xs, jump, a, b, g, sigma[..., 0], rate, windows, hit)
        if profile is not None:
            moments = self._profile(state, xs, jump, a, b, g, sigma[..., 0], rate, inp, np.asarray(profile, float), hit)
            ringing = np.concatenate([ringing, moments.reshape(N, 12)], axis=1)
        d = xs[where, rows][..., :m]                                     # (N, S + 1, m)
        u_t = polynomial_value(inp, tau[..., None])[rows, where]       # u~ at the samples (N, S + 1, 6)
        ys_t = (u_t[:, :, None, :] @ Sg[rows, where])[:, :, 0]
        y = d + ys_t
        return np.concatenate([xs[-1], ys_t[:, S]], axis=1), y[:, :S], ringing

    def _ringing(self, state, xs, jump, a, b, g, offset, rate, windows, hit) -> np.ndarray:
        """The ringing integrals (N, W) of the pieces [a, b] (N, E) that lie in the windows (each
        piece lies in a window or outside it: the windows' ends cut the pieces), from the state at
        each piece's start (after its jump) in modal coordinates; ``offset`` (N, E) m: each
        piece's middle position from its frozen point; ``hit`` (N, E): the pieces of the common
        length, whose free-response Gram matrices come from a table (:meth:`_gram_table`)."""
        N, W = windows.shape[:2]
        out = np.zeros((N, W))
        if W == 0:
            return out
        eps = 1e-12 * max(1.0, float(np.max(b)))
        inside = ((a[:, :, None] >= windows[:, None, :, 0] - eps) & (b[:, :, None] <= windows[:, None, :, 1] + eps)
                  & (b > a)[:, :, None])                                  # (N, E, W)
        sel = inside.any(axis=2)
        if not sel.any():
            return out
        m = self.r
        gs = g[sel]
        z0 = self._modal_starts(state, xs, jump, gs, sel)
        delta = offset[sel]
        R = self._R[gs]                                                  # (M, 2, 3, 2m): T_f, T'_f
        R = R[:, 0] + R[:, 1] * delta[:, None, None]                     # T at the piece's middle
        tau, common = (b - a)[sel], hit[sel]
        gram = np.empty((len(gs), 2 * m, 2 * m), complex)
        if common.any():                   # R^H R is quadratic in delta: G = G_0 + delta G_1 + delta^2 G_2
            G = self._gram_table(self._common)[:, gs[common]]
            dc_ = delta[common][:, None, None]
            gram[common] = G[0] + dc_ * (G[1] + dc_ * G[2])
        if not common.all():
            gram[~common] = free_gram(self.lam[gs[~common]], R[~common], tau[~common])
        val = np.zeros(sel.shape)
        val[sel] = ringing_integral(self.lam[gs], R, z0, self._modal_forcing(gs, rate[sel]), tau, gram)
        return np.einsum("ne,new->nw", val, inside)

    def _modal_starts(self, state, xs, jump, gs, sel) -> np.ndarray:
        """The modal state z0 (M, 2m) at the start of the pieces ``sel`` (N, E) (after their jump),
        frozen at grid points gs (M,), from the state before the step (N, 3m) and after each
        piece xs (E, N, 2m)."""
        m = self.r
        start = np.concatenate([state[None, :, :2 * m], xs[:-1]], axis=0).transpose(1, 0, 2)[sel]   # (M, 2m)
        start[:, :m] += jump[sel]
        return (self.Winv[gs] @ start[:, :, None])[:, :, 0]

    def _profile(self, state, xs, jump, a, b, g, offset, rate, inp, window, hit) -> np.ndarray:
        """[int e_a dt, int e_a^2 dt] (N, 2, 6) over the pieces [a, b] (N, E) inside each
        candidate's ``window`` (N, 2) s, e = T d + Q u (:meth:`advance`), from the state at each
        piece's start (after its jump); ``inp`` (N, E, 6, L): u~'s coefficients in time from each
        piece's start; the rest as :meth:`_ringing`."""
        N = len(state)
        out = np.zeros((N, 2, 6))
        eps = 1e-12 * max(1.0, float(np.max(b)))
        sel = (a >= window[:, :1] - eps) & (b <= window[:, 1:] + eps) & (b > a)
        if not sel.any():
            return out
        m = self.r
        gs, delta = g[sel], offset[sel][:, None, None]
        z0 = self._modal_starts(state, xs, jump, gs, sel)
        R = self._R6[gs, 0] + self._R6[gs, 1] * delta                   # T at the piece's middle (M, 6, 2m)
        Q = self._Q6[gs, 0] + self._Q6[gs, 1] * delta                   # Q there (M, 6, 3)
        poly = np.swapaxes(Q @ inp[sel][:, :3], 1, 2)                   # Q u(t) (M, L, 6)
        tau, common = (b - a)[sel], hit[sel]
        pairs = np.empty((len(gs), 2 * m, 2 * m), complex)
        if common.any():
            pairs[common] = self._pair_table(self._common)[gs[common]]
        if not common.all():
            pairs[~common] = free_gram(self.lam[gs[~common]], np.ones((int((~common).sum()), 1, 2 * m)), tau[~common])
        val = np.zeros((N,) + sel.shape[1:] + (2, 6))
        val[sel] = profile_moments(self.lam[gs], R, z0, self._modal_forcing(gs, rate[sel]), tau, poly, pairs)
        return val.sum(axis=1)

    def _pair_table(self, common: float) -> np.ndarray:
        """int_0^tau e^((conj lam_i + lam_j) t) dt (kf, 2m, 2m) for pieces of the common length at
        every dynamics grid point."""
        def make():
            kf, n = self.lam.shape
            return free_gram(self.lam, np.ones((kf, 1, n)), np.full(kf, common))
        return self._memoised(("pairs", common), make)

    def _modal_forcing(self, g: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """The modal forcing's coefficients beta (M, P, 2m), z' = lambda z + sum_p beta_p t^p, of
        pieces frozen at dynamics grid points g (M,) with input-rate coefficients rate (M, 6, P)."""
        return np.swapaxes(rate, -1, -2) @ self._Q[g]

    def _pieces(self, g: np.ndarray, tau: np.ndarray, rate: np.ndarray, sigma: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """The affine maps (Phi (M, 2m, 2m), c (M, 2m)) of pieces of lengths tau (M,) frozen at
        dynamics grid points g (M,), with u~' coefficients rate (M, 6, P), whose A varies within
        them as A_f + A'_f sum_r sigma_r (t - tau / 2)^r (sigma (M, R)): the frozen maps
        (:meth:`_frozen`) and their first-order change (:meth:`_variation`, :meth:`_lag_variation`)."""
        beta = self._modal_forcing(g, rate)
        Phi, c = self._frozen(g, tau, beta)
        V = np.einsum("mr,rmij->mij", sigma, self._variation(g, tau))
        lag = self._lag_variation(g, tau, particular_solution(self.lam[g], beta)[..., None], sigma, V)
        return Phi + V, c + lag[..., 0]

    def _frozen(self, g: np.ndarray, tau: np.ndarray, beta: np.ndarray):
        """The frozen systems' maps of pieces (M,) with modal forcing beta (M, P, 2m): Phi =
        W e^(lambda tau) W^-1 (M, 2m, 2m) and c = W sum_p p! tau^(p+1) phi_(p+1)(lambda tau)
        beta_p (M, 2m)."""
        P = beta.shape[1]
        phi = phi_functions(self.lam[g] * tau[:, None], P)              # (P + 1, M, 2m)
        W = self.W[g]
        Phi = ((W * phi[0][:, None, :]) @ self.Winv[g]).real
        scale = np.stack([math.factorial(p) * tau ** (p + 1) for p in range(P)], axis=1)   # (M, P)
        kick = (beta * scale[..., None] * np.moveaxis(phi[1:], 0, 1)).sum(axis=1)          # (M, 2m)
        return Phi, (W @ kick[..., None])[..., 0].real

    def _variation(self, g: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """The free response's change V_r (R, M, 2m, 2m) per unit sigma_r of pieces of lengths tau
        (M,) frozen at dynamics grid points g (M,) whose A varies as A_f + A'_f sigma(t), sigma =
        sum_r sigma_r (t - tau / 2)^r (R = VARIATION_ORDER): first order in A', x(tau) = (Phi +
        sum_r sigma_r V_r) x(0), from int_0^tau e^(A (tau - t)) A' (t - tau / 2)^r e^(A t) dt in
        modal coordinates (:func:`pair_kernels`)."""
        D = pair_kernels(self.lam[g] * tau[:, None])                   # (R, M, 2m, 2m)
        A1, W, Winv = self._A1[g], self.W[g], self.Winv[g]
        t = tau[:, None, None] ** (np.arange(len(D))[:, None, None, None] + 1)
        return (W @ (A1 * D * t) @ Winv).real

    def _lag_variation(self, g, tau, c, sigma, V) -> np.ndarray:
        """The forced response's first-order change (M, 2m, U) over pieces (M,) whose A varies
        within them as A_f + A'_f sum_r sigma_r (t - tau / 2)^r (sigma (M, R), V = sum_r sigma_r
        V_r (M, 2m, 2m), :meth:`_variation`), for U forcings each (c (M, P, 2m, U): the modal
        coefficients of the frozen system's polynomial solution pi, :func:`particular_solution`):
        the free map's change acts on the state less pi (so -V pi(0)), and pi itself adds
        int_0^tau e^(A (tau - t)) A' sigma(t) pi(t) dt, each t^k of it by k! tau^(k+1)
        phi_(k+1)(lambda tau).  (Below |lambda| tau ~ 1 the terms cancel to a small result; their
        rounding is then that of the quasi-static series sum_p p! beta_p / lambda^(p+1), which is
        small against the response.)"""
        W = self.W[g]
        out = -V @ (W @ c[:, 0]).real
        A1c = self._A1[g][:, None] @ c                                   # (M, P, 2m, U)
        M, P, n, U = c.shape
        R = sigma.shape[1]
        s_t = (sigma[:, :, None] * centred_powers(tau, R)).sum(axis=1)  # sigma(t) ascending in t (M, R)
        q = np.zeros((M, P + R - 1, n, U), complex)
        for j in range(R):
            q[:, j:j + P] += s_t[:, j, None, None, None] * A1c
        phi = phi_functions(self.lam[g] * tau[:, None], P + R - 1)      # (P + R, M, 2m)
        scale = np.stack([math.factorial(k) * tau ** (k + 1) for k in range(P + R - 1)], axis=1)
        kick = (q * (scale[..., None] * np.moveaxis(phi[1:], 0, 1))[..., None]).sum(axis=1)   # (M, 2m, U)
        return out + (W @ kick).real

    def _lag_table(self, tau: float, order: int, w: np.ndarray, V: np.ndarray) -> list[np.ndarray]:
        """:meth:`_lag_variation` per unit sigma_r (r < R) for the unit coefficients (comp, p) of
        u~' at every grid point, in modal coordinates (R of (kf, 2m, 6, P)); ``w`` (P + R - 1, kf,
        2m): k! tau^(k+1) phi_(k+1)(lambda tau); V (R, kf, 2m, 2m): :meth:`_variation`.  A unit
        (comp, p)'s polynomial solution is c_k = -p! / k! Q_comp / lambda^(p-k+1) (k <= p), so
        A' c_k = -p! / k! H_(p-k+1) with H_e = A' (Q_comp / lambda^e)."""
        kf, n = self.lam.shape
        R = len(V)
        Qm = np.swapaxes(self._Q, 1, 2)                                  # (kf, n, 6)
        inv = [Qm / self.lam[:, :, None] ** e for e in range(1, order + 1)]
        H = [self._A1 @ x for x in inv]
        cp = centred_powers(tau, R)                                      # (t - tau / 2)^r in t
        # the free map's change on -pi(0): pi(0) = W c_0 = W (-p! Q_comp / lambda^(p+1))
        pi0 = (self.W[:, None] @ np.stack([-math.factorial(p) * inv[p] for p in range(order)], axis=1)).real   # (kf, P, 2m, 6)
        out = []
        for r in range(R):
            g_r = np.zeros((kf, n, 6, order), complex)
            for p in range(order):
                for k in range(p + 1):
                    A1c = -math.factorial(p) / math.factorial(k) * H[p - k]
                    weight = sum(cp[r, j] * w[k + j] for j in range(r + 1))
                    g_r[..., p] += weight[:, :, None] * A1c             # q = (t - tau / 2)^r A' c
            corr = -(V[r][:, None] @ pi0)                                # (kf, P, 2m, 6) physical
            out.append(g_r + np.moveaxis(self.Winv[:, None] @ corr, 1, -1))   # back to modal
        return out

    def _memoised(self, key, make):
        """``make()`` for ``key``, from the tables' memo (the most recently used few kept)."""
        hit = self._phi_tables.pop(key, None)
        if hit is None:
            if len(self._phi_tables) >= 8:                  # a few in use: drop the least recently used
                self._phi_tables.pop(next(iter(self._phi_tables)))
            hit = make()
        self._phi_tables[key] = hit                         # most recently used last
        return hit

    def _transition(self, common: float, order: int) -> tuple[np.ndarray, np.ndarray]:
        """For pieces of the common length (the samples' spacing in a full step; made once per
        length and input order), at every dynamics grid point: Phi (kf, 1 + R, 2m, 2m) and Gam
        (kf, 1 + R, 2m, 6P), the frozen maps and their changes per unit sigma_r (R =
        VARIATION_ORDER, see :meth:`_pieces`): a piece's map is x -> (Phi_0 + sum_r sigma_r
        Phi_(r+1)) x + (Gam_0 + sum_r sigma_r Gam_(r+1)) u~' (u~' (6, P) flattened)."""
        tau = float(f"{common:.9e}")                        # a step's length to 1e-9 (float rounding)

        def make():
            # c is linear in u~': the maps of the unit coefficients (input comp, power p) at every
            # grid point, as pieces
            kf, n, units = len(self.lam), 2 * self.r, 6 * order
            g, t = np.arange(kf), np.full(kf, tau)
            Phi, _ = self._frozen(g, t, np.zeros((kf, 1, n)))
            V = self._variation(g, t)                                    # (R, kf, n, n)
            # the frozen map of unit coefficient (comp, p): W Q_comp p! tau^(p+1) phi_(p+1)(lambda tau)
            top = order + len(V) - 1
            phi = phi_functions(self.lam * tau, top)                    # (top + 1, kf, n)
            fact = np.array([math.factorial(p) for p in range(top)], float)
            w = (fact * tau ** (np.arange(top) + 1))[:, None, None] * phi[1:]   # k! tau^(k+1) phi_(k+1) (top, kf, n)
            Qm = np.swapaxes(self._Q, 1, 2)                              # (kf, n, 6)
            frozen = np.stack([w[p][:, :, None] * Qm for p in range(order)], axis=-1)   # (kf, n, 6, P) modal
            Gam = np.stack([frozen, *self._lag_table(tau, order, w, V)], axis=1)
            Gam = (self.W[:, None] @ Gam.reshape(kf, len(V) + 1, n, units)).real           # (kf, 1 + R, 2m, 6P)
            return np.concatenate([Phi[:, None], np.moveaxis(V, 0, 1)], axis=1), Gam
        hit = self._memoised(("transition", tau, order), make)
        object.__setattr__(self, "_common", tau)
        return hit

    def _gram_table(self, common: float) -> np.ndarray:
        """(3, kf, 2m, 2m): :func:`free_gram` of pieces of the common length at every dynamics grid
        point, split by powers of the torch map's offset delta: T = T_f + delta T'_f gives
        R^H R = R_0^H R_0 + delta (R_0^H R_1 + R_1^H R_0) + delta^2 R_1^H R_1."""
        def make():
            R0, R1 = self._R[:, 0], self._R[:, 1]
            E = self._pair_table(common)                                  # the exponential integrals
            H = lambda A, B: np.swapaxes(A.conj(), 1, 2) @ B
            return np.stack([H(R0, R0) * E, (H(R0, R1) + H(R1, R0)) * E, H(R1, R1) * E])
        return self._memoised(("gram", common), make)

    def coordinates(self, state: np.ndarray) -> np.ndarray:
        """The motion-induced Ritz coordinates y (N, m) of states (N, 3m)."""
        m = self.r
        return state[:, :m] + state[:, 2 * m:]

    def torch_array(self, y: np.ndarray, s, sd, sdd, at=None) -> np.ndarray:
        """[total, motion-induced, quasi-static motion-induced] torch elastic displacement
        (M, 3, 6) [m; rad] of motion-induced coordinates y (M, m) at path states (M,): T y + (Q - T S) u
        plus the static sag, T y + (Q - T S) u, and the quasi-static Q u at the path state's own
        position (Q - T S u is the condensed coordinates' static share, zero when none are)."""
        i, w = self.locate(s) if at is None else at
        u = np.stack([sdd, sd * sd, sd], axis=1)
        v = np.concatenate([u, u, y, np.ones((len(w), 1))], axis=1)
        Z = weighted(v, w)[:, :, None] * self._parts                  # (M, 2(m + 7), 3)
        return np.matmul(self._torch[i], Z)[:, :, ::-1].transpose(0, 2, 1)

    def torch_parts(self, state: np.ndarray, s, sd, sdd, at=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(total, motion-induced, quasi-static motion-induced) torch elastic displacement
        (N, 6) each [m; rad] of states (N, 3m) at their path states (N,)."""
        out = self.torch_array(self.coordinates(state), s, sd, sdd, at)
        return out[:, 0], out[:, 1], out[:, 2]

    def static_torch(self, s: np.ndarray, reduced: bool = True) -> np.ndarray:
        """Torch static deflection under gravity (m, 6) at path positions s (m,)."""
        return lerp(self.s, self.torch_static if reduced else self.static_full, s)


def smooth(s: np.ndarray, X: np.ndarray, at: np.ndarray) -> np.ndarray:
    """Tables X (k, ...) given at path positions s (k,), at positions ``at`` by a cubic spline
    (not-a-knot): the frozen systems' grid takes the structure's matrices from it, because linear
    interpolation puts a kink at every table point into A(s) and S(s), which a piece that spans
    one cannot follow to first order (at 80 ms pieces that kink alone made the paper's cruise RMS
    err 1.35 % against 1 ms pieces with 12 coordinates stepped; 0.02 % with the spline)."""
    return CubicSpline(s, X, axis=0)(at)


DYNAMICS_REFINE = 8          # the frozen systems' grid is this many times finer than the tables'
STEPPED_CUTOFF_HZ = 200.0   # by default, the Ritz coordinates above this (at mid-path) are condensed


def default_stepped(red: ReducedPath, cutoff_hz: float = STEPPED_CUTOFF_HZ) -> int:
    """How many Ritz coordinates have their mid-path frequency at most ``cutoff_hz`` (the basis is
    M-orthonormal and diagonalises K there, so these are sqrt(K_ii) / 2 pi)."""
    mid = len(red.s) // 2
    f = np.sqrt(np.clip(np.diag(red.K[mid]) / np.diag(red.M[mid]), 0, None)) / (2 * np.pi)
    return max(1, int(np.count_nonzero(f <= cutoff_hz)))


def tabulate(red: ReducedPath, step: float, modes: int | None = None, refine: int = DYNAMICS_REFINE) -> FlexTables:
    """The stepping tables of a reduced structure, stepped every ``step`` s (see the module doc).

    ``modes``: step only the first ``modes`` Ritz coordinates (the basis is ordered by frequency at
    mid-path), at most those up to ``STEPPED_CUTOFF_HZ`` (12 of the paper task's 32, up to 147 Hz;
    None: all of those); the rest are condensed statically onto them (they follow the kept
    coordinates and the load without inertia, Guyan's reduction), so that the static response
    stays exact: the torch's quasi-static response is the full reduced model's, the oscillation
    the kept coordinates'.  Why not the coordinates above: they are 0.5-1.3 kHz, many overdamped
    rotor and bearing coordinates with time constants of microseconds, which the frozen pieces do
    not follow faithfully while the structure changes along the path: stepping all 32 gives scheme
    B a cruise vibration of 1.1 um and the fast point (0.18, 0.8, 8) a residual of 0.12 mm against
    0.08 um and 0.275 mm with 8 or 12 (which agree within 0.1 % at the fast point), at any piece
    length.  ``basis`` of condensed tables is the Ritz basis times the condensation at mid-path
    (the animation draws U = basis @ y with it).
    """
    s_f = red.s
    r = red.K.shape[1]
    m = default_stepped(red) if modes is None else int(min(modes, default_stepped(red)))
    xs = np.linalg.solve(red.K, red.gravity[..., None])[..., 0]           # static gravity response
    # x = x_s(s) + y: x_s the static gravity response (smooth in s, handled exactly); y obeys
    # M y'' + C y' + K y = f_1 sddot + f_2 sdot^2 - M (x_s' sddot + x_s'' sdot^2) - C x_s' sdot
    dxs = np.gradient(xs, s_f, axis=0)
    ddxs = np.gradient(dxs, s_f, axis=0)
    f1 = red.inertial[:, 0] - np.einsum("kij,kj->ki", red.M, dxs)
    f2 = red.inertial[:, 1] - np.einsum("kij,kj->ki", red.M, ddxs)
    f3 = -np.einsum("kij,kj->ki", red.C, dxs)
    loads = np.stack([f1, f2, f3], axis=1)                               # (k, 3, r)
    rate = None
    offset = np.zeros((len(s_f), 6, 3))
    if red.feedforward is not None:
        # a commanded joint correction dq = D u, in the coordinates y_a = y + Psi dq that move with
        # it: its inertial load -M Psi dq'' becomes the servo's pull K Psi dq + C Psi dq' (module doc)
        PsiD = red.rigid_field @ red.feedforward                        # (k, r, 3)
        loads = loads + np.swapaxes(red.K @ PsiD, 1, 2)
        rate = np.swapaxes(red.C @ PsiD, 1, 2)                           # (k, 3, r) per unit u'
        offset = -red.torch @ PsiD            # T y = T y_a - T Psi dq: the torch relative to the commanded pose
    quasi = np.einsum("kir,krs,kjs->kij", red.torch, np.linalg.inv(red.K), loads) + offset   # (k, 6, 3)
    torch_static = np.einsum("kij,kj->ki", red.torch, xs)
    if m == r:
        M, C, K, loads_m, torch_m, basis = red.M, red.C, red.K, loads, red.torch, red.basis
    else:
        # static condensation of the dropped coordinates h onto the kept ones m: y = Psi y_m + y_h0,
        # Psi = [I; -K_hh^-1 K_hm], y_h0 = [0; K_hh^-1 F_h]: exact in the static limit (the
        # quasi-static table is the full model's), the plain truncation at mid-path (where the
        # basis diagonalises K)
        K_hh, K_hm = red.K[:, m:, m:], red.K[:, m:, :m]
        G = -np.linalg.solve(K_hh, K_hm)                                   # (k, r-m, m)
        Psi = np.concatenate([np.broadcast_to(np.eye(m), (len(s_f), m, m)), G], axis=1)   # (k, r, m)
        PsiT = np.transpose(Psi, (0, 2, 1))
        M, C, K = (PsiT @ X @ Psi for X in (red.M, red.C, red.K))
        loads_m = np.einsum("kri,kjr->kji", Psi, loads)                    # Psi^T F per load shape
        rate = None if rate is None else np.einsum("kri,kjr->kji", Psi, rate)
        torch_m = red.torch @ Psi
        basis = red.basis @ Psi[len(s_f) // 2]          # for drawing: the condensation at mid-path
    static = np.transpose(np.linalg.solve(K, np.transpose(loads_m, (0, 2, 1))), (0, 2, 1))   # (k, 3, m)
    # the frozen systems on a grid refine times finer, the matrices interpolated by a cubic spline in s
    fine = np.linspace(s_f[0], s_f[-1], (len(s_f) - 1) * refine + 1)
    Mf, Cf, Kf, Ff = (smooth(s_f, X, fine) for X in (M, C, K, loads_m))
    lam, W, Winv = modal_decomposition(Mf, Cf, Kf)
    Rf = None if rate is None else smooth(s_f, rate, fine)
    return FlexTables(s_f, fine, lam, W, Winv, Ff, Kf, Mf, static, loads_m, K, M, torch_m, torch_static,
                      red.static_full, quasi,
                      red.frequencies_hz, basis, step, red.first_mode_hz, red.first_mode_damping, red, Rf)


def flex_tables(model: FlexModel, rigid: RigidTables, grid: int = 41, step: float = 0.01,
                modes: int = 10, frequencies: int = 6, stepped: int | None = None) -> FlexTables:
    """The reduced structure at ``grid`` points along the path, tabulated for a step (s);
    ``stepped`` Ritz coordinates stepped (None: all), see :func:`tabulate`."""
    return tabulate(reduce_along_path(model, rigid, grid, modes, frequencies), step, stepped)

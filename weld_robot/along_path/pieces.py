"""The stepping's pieces as affine maps, computed on their own or from tables made once per piece
length (plain numpy).

With d = y - y_s the state x = [d; y'] obeys x' = A x + B S~ u~', A = [[0, I], [-M^-1 K,
-M^-1 C]], B = [-I; 0], S~ = [S_f; S'_f]; in modal coordinates (A = W diag(lambda) W^-1) a piece
of length tau with u~' = sum_p g_p t^p maps x to W [e^(lambda tau) W^-1 x + sum_p p! tau^(p+1)
phi_(p+1)(lambda tau) W^-1 B S~ g_p], phi_k the phi-functions of exponential integrators
(:mod:`weld_robot.along_path.phi`).

**A varying within a piece.**  The path moves on within a piece, and A(s) with it: A = A_f +
A'_f sigma(t), sigma(t) = s(t) - s_f taken about the piece's middle as sigma_0 + sigma_1 (t -
tau / 2) (its offset from the grid point and the speed there; ``VARIATION_ORDER``).  The pieces'
maps carry the first-order term in A': the free map's change int_0^tau e^(A (tau - t)) A'
sigma(t) e^(A t) dt (closed form in modal coordinates, :func:`pair_kernels`) and the forced
response's (:meth:`PieceMaps._lag_variation`).  Without it an 80 ms piece in the fast regime
(0.4 m/s) sweeps the first mode's frequency across several percent and is parametrically
resonant with it (docs/results.md).

**Tables.**  The pieces of the common length (the samples' spacing) use tables made once per
length (their maps per unit sigma_r, :meth:`PieceMaps.transition`, and the free response's
exponential integrals the ringing integrals take); the rest are computed
(:meth:`PieceMaps.compute`).
"""
from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

from weld_robot.along_path.phi import phi_functions
from weld_robot.along_path.ringing import free_gram, particular_solution

# The path position within a piece is taken to the power VARIATION_ORDER - 1 of (t - tau / 2):
# 2 keeps its offset from the grid point and its speed at the middle (sigma, sdot).  3 would add
# sddot / 2, which helps the fast regime's residual but not its cruise, for more time
# (docs/results.md): not worth it.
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


def table_length(common: float) -> float:
    """The piece length a table is made for and looked up by: ``common`` to 1e-9 relative (float
    rounding of a step's length)."""
    return float(f"{common:.9e}")


@dc.dataclass(frozen=True)
class PieceMaps:
    """The frozen systems at the dynamics grid points (kf of them, 2m modal coordinates), as the
    pieces' affine maps x -> Phi x + c need them; memoises the tables of the most recently used
    piece lengths."""
    lam: np.ndarray     # (kf, 2m) eigenvalues of A (1/s)
    W: np.ndarray       # (kf, 2m, 2m) its eigenvectors
    Winv: np.ndarray    # (kf, 2m, 2m) their inverse
    Q: np.ndarray       # (kf, 6, 2m): the modal forcing per unit u~', S~ (W^-1 B)^T (and a rate load's)
    A1: np.ndarray      # (kf, 2m, 2m): dA/ds in the modal coordinates, W^-1 A' W
    R: np.ndarray       # (kf, 2, 3, 2m): the torch translation per modal coordinate, T_f W and T'_f W

    def __post_init__(self) -> None:
        object.__setattr__(self, "_memo", {})               # memo: tables per piece length

    def modal_forcing(self, g: np.ndarray, rate: np.ndarray) -> np.ndarray:
        """The modal forcing's coefficients beta (M, P, 2m), z' = lambda z + sum_p beta_p t^p, of
        pieces frozen at dynamics grid points g (M,) with input-rate coefficients rate (M, 6, P)."""
        return np.swapaxes(rate, -1, -2) @ self.Q[g]

    def compute(self, g: np.ndarray, tau: np.ndarray, rate: np.ndarray, sigma: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
        """The affine maps (Phi (M, 2m, 2m), c (M, 2m)) of pieces of lengths tau (M,) frozen at
        dynamics grid points g (M,), with u~' coefficients rate (M, 6, P), whose A varies within
        them as A_f + A'_f sum_r sigma_r (t - tau / 2)^r (sigma (M, R)): the frozen maps
        (:meth:`_frozen`) and their first-order change (:meth:`_variation`, :meth:`_lag_variation`)."""
        beta = self.modal_forcing(g, rate)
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
        A1, W, Winv = self.A1[g], self.W[g], self.Winv[g]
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
        A1c = self.A1[g][:, None] @ c                                   # (M, P, 2m, U)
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

    def _memoised(self, key, make):
        """``make()`` for ``key``, from the tables' memo (the most recently used few kept)."""
        hit = self._memo.pop(key, None)
        if hit is None:
            if len(self._memo) >= 8:                  # a few in use: drop the least recently used
                self._memo.pop(next(iter(self._memo)))
            hit = make()
        self._memo[key] = hit                         # most recently used last
        return hit

    def transition(self, common: float, order: int) -> tuple[np.ndarray, np.ndarray]:
        """For pieces of the common length (the samples' spacing in a full step; made once per
        length and input order), at every dynamics grid point: Phi (kf, 1 + R, 2m, 2m) and Gam
        (kf, 1 + R, 2m, 6P), the frozen maps and their changes per unit sigma_r (R =
        VARIATION_ORDER, see :meth:`compute`): a piece's map is x -> (Phi_0 + sum_r sigma_r
        Phi_(r+1)) x + (Gam_0 + sum_r sigma_r Gam_(r+1)) u~' (u~' (6, P) flattened); ``common``
        is taken to :func:`table_length`."""
        tau = table_length(common)

        def make():
            # c is linear in u~': the maps of the unit coefficients (input comp, power p) at every
            # grid point, as pieces
            kf, n, units = len(self.lam), self.lam.shape[1], 6 * order
            g, t = np.arange(kf), np.full(kf, tau)
            Phi, _ = self._frozen(g, t, np.zeros((kf, 1, n)))
            V = self._variation(g, t)                                    # (R, kf, n, n)
            # the frozen map of unit coefficient (comp, p): W Q_comp p! tau^(p+1) phi_(p+1)(lambda tau)
            top = order + len(V) - 1
            phi = phi_functions(self.lam * tau, top)                    # (top + 1, kf, n)
            fact = np.array([math.factorial(p) for p in range(top)], float)
            w = (fact * tau ** (np.arange(top) + 1))[:, None, None] * phi[1:]   # k! tau^(k+1) phi_(k+1) (top, kf, n)
            Qm = np.swapaxes(self.Q, 1, 2)                              # (kf, n, 6)
            frozen = np.stack([w[p][:, :, None] * Qm for p in range(order)], axis=-1)   # (kf, n, 6, P) modal
            Gam = np.stack([frozen, *self._lag_table(tau, order, w, V)], axis=1)
            Gam = (self.W[:, None] @ Gam.reshape(kf, len(V) + 1, n, units)).real           # (kf, 1 + R, 2m, 6P)
            return np.concatenate([Phi[:, None], np.moveaxis(V, 0, 1)], axis=1), Gam
        return self._memoised(("transition", tau, order), make)

    def _lag_table(self, tau: float, order: int, w: np.ndarray, V: np.ndarray) -> list[np.ndarray]:
        """:meth:`_lag_variation` per unit sigma_r (r < R) for the unit coefficients (comp, p) of
        u~' at every grid point, in modal coordinates (R of (kf, 2m, 6, P)); ``w`` (P + R - 1, kf,
        2m): k! tau^(k+1) phi_(k+1)(lambda tau); V (R, kf, 2m, 2m): :meth:`_variation`.  A unit
        (comp, p)'s polynomial solution is c_k = -p! / k! Q_comp / lambda^(p-k+1) (k <= p), so
        A' c_k = -p! / k! H_(p-k+1) with H_e = A' (Q_comp / lambda^e)."""
        kf, n = self.lam.shape
        R = len(V)
        Qm = np.swapaxes(self.Q, 1, 2)                                  # (kf, n, 6)
        inv = [Qm / self.lam[:, :, None] ** e for e in range(1, order + 1)]
        H = [self.A1 @ x for x in inv]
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

    def gram_table(self, common: float) -> np.ndarray:
        """(3, kf, 2m, 2m): :func:`free_gram` of pieces of the common length at every dynamics grid
        point, split by powers of the torch map's offset delta: T = T_f + delta T'_f gives
        R^H R = R_0^H R_0 + delta (R_0^H R_1 + R_1^H R_0) + delta^2 R_1^H R_1."""
        def make():
            R0, R1 = self.R[:, 0], self.R[:, 1]
            E = self.pair_table(common)                                  # the exponential integrals
            H = lambda A, B: np.swapaxes(A.conj(), 1, 2) @ B
            return np.stack([H(R0, R0) * E, (H(R0, R1) + H(R1, R0)) * E, H(R1, R1) * E])
        return self._memoised(("gram", common), make)

    def pair_table(self, common: float) -> np.ndarray:
        """int_0^tau e^((conj lam_i + lam_j) t) dt (kf, 2m, 2m) for pieces of the common length at
        every dynamics grid point."""
        def make():
            kf, n = self.lam.shape
            return free_gram(self.lam, np.ones((kf, 1, n)), np.full(kf, common))
        return self._memoised(("pairs", common), make)

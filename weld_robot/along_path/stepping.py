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

Each piece is an affine map of the state x = [d; y'], d = y - y_s, to first order in the
structure's change within it (:mod:`weld_robot.along_path.pieces`: computed, or from tables made
once per piece length); where the frozen system changes from one piece to the next, y and y' are
kept and d takes the new static map.  Over windows the pieces also integrate the torch's ringing
and Eq 57's moments exactly (:mod:`weld_robot.along_path.ringing`).

**What is exact.**  For a structure that does not change along the path (A' = 0), each piece is
stepped **exactly**, to rounding, for any length and any breakpoints: a single-mode oscillator
matches its closed form to 1e-9 of its peak (asserted) at 2.5-160 ms steps under dual-S laws with
breakpoints anywhere, and an ODE solver's to 1e-8 under a quintic (tests/along_path/test_stepping.py).

**What is not exact.**  The pose dependence within a piece beyond the first order in A' and
beyond sigma's linear term, and the ringing integral's (taken at the frozen system with the
piece's end states).  Against an ODE solver for a mode stiffening 40 % along the path, at 40 and
80 ms pieces: within 3e-5 of the peak (asserted, tests/along_path/test_stepping.py).  Against 1 ms
pieces of the whole model: docs/results.md (benchmarks/bench_stepping.py measures it); the step
guard keeps measuring it (:mod:`weld_robot.evaluation.fidelity`).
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

import numpy as np
from scipy.interpolate import CubicSpline

from weld_robot.along_path.grid import Grid, lerp, segments, weighted
from weld_robot.along_path.phi import modal_decomposition
from weld_robot.along_path.pieces import VARIATION_ORDER, PieceMaps, table_length
from weld_robot.along_path.polynomials import piece_input, polynomial_derivative, polynomial_value
from weld_robot.along_path.reduced import ReducedPath, reduce_along_path
from weld_robot.along_path.ringing import free_gram, profile_moments, ringing_integral
from weld_robot.along_path.rigid import RigidTables
from weld_robot.flex.model import FlexModel


@dc.dataclass(frozen=True)
class FlexTables:
    """The reduced structure along the path, for a batch of candidates stepped every ``step`` s
    (see the module docstring).  Per grid point: the frozen state matrices' modal decomposition,
    the static map S = K^-1 f per unit [sddot, sdot^2, sdot], the torch maps; ``pieces``, the
    pieces' maps and their tables (:class:`weld_robot.along_path.pieces.PieceMaps`)."""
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
        # the frozen systems' change along the path, dA/ds in their modal coordinates (kf, 2m, 2m):
        # the pieces' first-order correction for A varying within them (:meth:`PieceMaps._variation`)
        A = ((self.W * self.lam[:, None, :]) @ self.Winv).real
        A1 = self.Winv @ np.gradient(A, self.dynamics_s, axis=0) @ self.W
        # the torch per unit modal coordinate at the frozen systems' points, and its slope along
        # the path, T = T_f + T'_f (s_mid - s_f) at a piece's middle (kf, 2, 6, 2m): o = T d, the
        # oscillatory deviation the ringing integrals measure (its translation, ``_R``), and with
        # the quasi-static map Q (u -> torch) and its slope (kf, 2, 6, 3) the motion-induced
        # deviation T d + Q u that Eq 57 integrates (:meth:`FlexTables._profile`)
        T = smooth(self.s, self.torch, self.dynamics_s)
        T = np.stack([T, np.gradient(T, self.dynamics_s, axis=0)], axis=1)
        object.__setattr__(self, "_R6", T @ self.W[:, None, :m, :])
        object.__setattr__(self, "_R", self._R6[:, :, :3])
        # the pieces' maps and their tables (:mod:`weld_robot.along_path.pieces`)
        object.__setattr__(self, "pieces", PieceMaps(self.lam, self.W, self.Winv, Q, A1, self._R))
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
        a, b, where = self._cut(t_start, t_end, laws, ts, windows, profile)
        tau = b - a
        g, sigma, inp, rate, Sg, jump = self._inputs(state, laws, a, b)
        Phi, c, hit, common = self._maps(g, tau, rate, sigma, (t_end - t_start) / S, S)
        xs = self._sweep(state, Phi, c, jump)
        ringing = self._ringing(state, xs, jump, a, b, g, sigma[..., 0], rate, windows, hit, common)
        if profile is not None:
            moments = self._profile(state, xs, jump, a, b, g, sigma[..., 0], rate, inp, np.asarray(profile, float),
                                    hit, common)
            ringing = np.concatenate([ringing, moments.reshape(N, 12)], axis=1)
        rows = np.arange(N)[:, None]
        d = xs[where, rows][..., :m]                                     # (N, S + 1, m)
        u_t = polynomial_value(inp, tau[..., None])[rows, where]       # u~ at the samples (N, S + 1, 6)
        ys_t = (u_t[:, :, None, :] @ Sg[rows, where])[:, :, 0]
        y = d + ys_t
        return np.concatenate([xs[-1], ys_t[:, S]], axis=1), y[:, :S], ringing

    def _cut(self, t_start: float, t_end: float, laws, ts: np.ndarray, windows: np.ndarray,
             profile: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The step's pieces [a, b] (N, E) s: split at the laws' breakpoints inside the step, at
        the windows' and the profile window's ends, at the samples ts (N, S) and at t_end; and
        the piece each sample (and t_end) ends, ``where`` (N, S + 1)."""
        N, S = ts.shape
        cuts = [laws.breaks, windows.reshape(N, -1)] + ([] if profile is None else [np.asarray(profile, float)])
        br = np.concatenate(cuts, axis=1)
        br = np.where((br > t_start) & (br < t_end), br, np.inf)
        nb = int(np.isfinite(br).sum(axis=1).max())
        events = np.concatenate([ts, np.full((N, 1), t_end)]
                                + ([np.minimum(np.sort(br, axis=1)[:, :nb], t_end)] if nb else []), axis=1)
        order = np.argsort(events, axis=1, kind="stable")
        b = np.take_along_axis(events, order, axis=1)                    # (N, E) ends of the pieces
        a = np.concatenate([np.full((N, 1), t_start), b[:, :-1]], axis=1)
        where = np.argsort(order, axis=1)[:, :S + 1]                     # the piece each sample ends
        return a, b, where

    def _inputs(self, state: np.ndarray, laws, a: np.ndarray, b: np.ndarray):
        """Each piece [a, b] (N, E): the dynamics grid point g (N, E) nearest its middle, where its
        structure is frozen; sigma (N, E, R), s - s_f about its middle (the offset from the grid
        point, the speed, ``VARIATION_ORDER``); its input u~ = [u; (s - s_f) u] (N, E, 6, L) and
        u~' (N, E, 6, P), polynomials from its start (u = [sddot, sdot^2, sdot]); the static maps
        S~ (N, E, 6, m) of its frozen point; and d's jump (N, E, m) at its start, where the frozen
        system changes (y kept), from the state (N, 3m) before the step."""
        m = self.r
        N, E = a.shape
        tau = b - a
        mid = 0.5 * (a + b)
        taylor = laws.taylor(a, mid)                                     # (N, E, D) s about a
        s_mid = polynomial_value(taylor, 0.5 * tau)                      # s at the middle (N, E)
        i, w = self.dynamics_grid.locate(s_mid.ravel())
        g = (i + (w >= 0.5)).reshape(N, E)
        sf = self.dynamics_s[g]                                          # (N, E) where each piece is frozen
        inp = piece_input(taylor, sf)                                    # u~ = [u; (s - s_f) u] (N, E, 6, L)
        rate = polynomial_derivative(inp)                                # u~' (N, E, 6, P)
        Sg = self._static_ext[g]                                         # (N, E, 6, m)
        ys_a = (inp[:, :, None, :, 0] @ Sg)[:, :, 0]                     # the static response at a
        # the previous piece's static response there: the same u, its own frozen point
        u_a = inp[:, 1:, :3, 0]
        before = np.concatenate([u_a, (taylor[:, 1:, :1] - sf[:, :-1, None]) * u_a], axis=-1)
        prev = np.concatenate([state[:, None, 2 * m:], (before[:, :, None, :] @ Sg[:, :-1])[:, :, 0]], axis=1)
        jump = prev - ys_a                          # d's change where the frozen system changes (y kept)
        # A's change within a piece, A_f + A'_f (sigma + sdot (t - tau / 2)) (sigma, sdot at its middle)
        sd_taylor = polynomial_derivative(taylor)
        terms = [s_mid - sf, polynomial_value(sd_taylor, 0.5 * tau)]      # s - s_f about the middle (N, E, R)
        if VARIATION_ORDER > 2:
            terms.append(0.5 * polynomial_value(polynomial_derivative(sd_taylor), 0.5 * tau))
        sigma = np.stack(terms[:VARIATION_ORDER], axis=-1)
        return g, sigma, inp, rate, Sg, jump

    def _maps(self, g: np.ndarray, tau: np.ndarray, rate: np.ndarray, sigma: np.ndarray, common: float,
              S: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """Each piece (N, E) as an affine map x -> Phi x + c of x = [d; v] (real; Phi (N, E, 2m,
        2m), c (N, E, 2m)), to first order in A's change within it: from tables for the pieces
        of the common length (the samples' spacing, ``common`` = the step over its S samples),
        computed for the others (those that end at a breakpoint).  Also returns ``hit`` (N, E),
        the pieces from the tables, and the tables' piece length (:func:`table_length`)."""
        m = self.r
        N, E = tau.shape
        P = rate.shape[-1]
        Phi, c = np.empty((N, E, 2 * m, 2 * m)), np.empty((N, E, 2 * m))
        if abs(common * S - self.step) <= 1e-9 * self.step:            # a full step: tables for its pieces
            Phi_c, Gam_c = self.pieces.transition(common, P)
            common = table_length(common)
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
            Phi[miss], c[miss] = self.pieces.compute(g[miss], tau[miss], rate[miss], sigma[miss])
        return Phi, c, hit, common

    def _sweep(self, state: np.ndarray, Phi: np.ndarray, c: np.ndarray, jump: np.ndarray) -> np.ndarray:
        """The states x = [d; v] (E, N, 2m) after each piece, from the state (N, 3m) before the
        step: at each piece's start d's jump, then the piece's map."""
        m = self.r
        N, E = c.shape[:2]
        c = c + (Phi[..., :m] @ jump[..., None])[..., 0]                # the jump on d, then the piece
        x = state[:, :2 * m, None].copy()
        xs = np.empty((E, N, 2 * m))
        for e in range(E):
            x = Phi[:, e] @ x
            x[:, :, 0] += c[:, e]
            xs[e] = x[:, :, 0]
        return xs

    def _ringing(self, state, xs, jump, a, b, g, offset, rate, windows, hit, common) -> np.ndarray:
        """The ringing integrals (N, W) of the pieces [a, b] (N, E) that lie in the windows (each
        piece lies in a window or outside it: the windows' ends cut the pieces), from the state at
        each piece's start (after its jump) in modal coordinates; ``offset`` (N, E) m: each
        piece's middle position from its frozen point; ``hit`` (N, E): the pieces of the common
        length ``common``, whose free-response Gram matrices come from a table
        (:meth:`PieceMaps.gram_table`)."""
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
        tau, tabled = (b - a)[sel], hit[sel]
        gram = np.empty((len(gs), 2 * m, 2 * m), complex)
        if tabled.any():                   # R^H R is quadratic in delta: G = G_0 + delta G_1 + delta^2 G_2
            G = self.pieces.gram_table(common)[:, gs[tabled]]
            dc_ = delta[tabled][:, None, None]
            gram[tabled] = G[0] + dc_ * (G[1] + dc_ * G[2])
        if not tabled.all():
            gram[~tabled] = free_gram(self.lam[gs[~tabled]], R[~tabled], tau[~tabled])
        val = np.zeros(sel.shape)
        val[sel] = ringing_integral(self.lam[gs], R, z0, self.pieces.modal_forcing(gs, rate[sel]), tau, gram)
        return np.einsum("ne,new->nw", val, inside)

    def _modal_starts(self, state, xs, jump, gs, sel) -> np.ndarray:
        """The modal state z0 (M, 2m) at the start of the pieces ``sel`` (N, E) (after their jump),
        frozen at grid points gs (M,), from the state before the step (N, 3m) and after each
        piece xs (E, N, 2m)."""
        m = self.r
        start = np.concatenate([state[None, :, :2 * m], xs[:-1]], axis=0).transpose(1, 0, 2)[sel]   # (M, 2m)
        start[:, :m] += jump[sel]
        return (self.Winv[gs] @ start[:, :, None])[:, :, 0]

    def _profile(self, state, xs, jump, a, b, g, offset, rate, inp, window, hit, common) -> np.ndarray:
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
        tau, tabled = (b - a)[sel], hit[sel]
        pairs = np.empty((len(gs), 2 * m, 2 * m), complex)
        if tabled.any():
            pairs[tabled] = self.pieces.pair_table(common)[gs[tabled]]
        if not tabled.all():
            pairs[~tabled] = free_gram(self.lam[gs[~tabled]], np.ones((int((~tabled).sum()), 1, 2 * m)), tau[~tabled])
        val = np.zeros((N,) + sel.shape[1:] + (2, 6))
        val[sel] = profile_moments(self.lam[gs], R, z0, self.pieces.modal_forcing(gs, rate[sel]), tau, poly, pairs)
        return val.sum(axis=1)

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
    one cannot follow to first order (docs/results.md measures what that kink did to the
    cruise RMS)."""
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
    mid-path), at most those up to ``STEPPED_CUTOFF_HZ`` (None: all of those); the rest are
    condensed statically onto them (they follow the kept coordinates and the load without inertia,
    Guyan's reduction), so that the static response stays exact: the torch's quasi-static response
    is the full reduced model's, the oscillation the kept coordinates'.  Why not the coordinates
    above: on the paper's structure they are many overdamped rotor and bearing coordinates with
    time constants of microseconds, which the frozen pieces do not follow faithfully while the
    structure changes along the path: stepping them too spoils the cruise and the residual at any
    piece length (docs/results.md).  ``basis`` of condensed tables is the Ritz basis times the condensation at mid-path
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

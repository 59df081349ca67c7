"""Stepping the reduced structure along the path for a batch of candidates (plain numpy)."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.along_path.grid import Grid, lerp, segments, weighted
from weld_robot.along_path.reduced import ReducedPath, reduce_along_path
from weld_robot.along_path.rigid import RigidTables
from weld_robot.flex.model import FlexModel
from weld_robot.flex.reduction import foh_discretisation


@dc.dataclass(frozen=True)
class FlexTables:
    """The reduced structure along the path, for a batch of candidates stepped every ``step`` s.

    The motion-induced Ritz coordinates y are stepped as their deviation from the quasi-static
    response, e = [y - y_s; y'], y_s = K^-1(s) f the static response to the load f on y.  Over a
    step ending at path position s the system is frozen there (M, C, K at s) and y_s is taken
    linear in time from its value y_s0 at the step's start to y_s1 at its end (a first-order hold
    of the equivalent load K(s) y_s).  The exact step of that system is

        e_1 = Phi e_0 + R (y_s0 - y_s1),   R = [I; 0] - Gam1 K,

    (from the identity Gam0 + Gam1 = (I - Phi) [K^-1; 0] of a first-order-hold step), and Phi, R
    and the quasi-static response per unit [sddot, sdot^2, sdot] are interpolated linearly in s
    between the grid points.  Both the load's change and the static map's change along s are
    ramps over the step, so a held load is held exactly at its quasi-static response wherever s
    is, and a candidate cruising at constant speed keeps only the physical lag behind its slowly
    changing quasi-static response, whatever the step (holding the map's change at the start of
    the step instead, or stepping y itself with interpolated transition tables, leaves a bias
    proportional to the step).  The torch: the quasi-static Q u (u = [sddot, sdot^2, sdot]) plus
    the oscillation T e_y.

    A candidate's state (3m,) is [e (2m); y_s (m)] at its last update.
    """
    s: np.ndarray               # (k,) m
    phi: np.ndarray             # (k, 2m, 2m) Phi of the FOH step
    ramp: np.ndarray            # (k, 2m, m) R = [I; 0] - Gam1 K: e's step per unit fall of y_s
    static: np.ndarray          # (k, 3, m) y_s per unit sddot, sdot^2, sdot (K^-1 f_1, K^-1 f_2, K^-1 f_3)
    loads: np.ndarray           # (k, 3, m): load on y per unit sddot, sdot^2, sdot
    stiffness: np.ndarray       # (k, m, m) K of the stepped coordinates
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

    def __post_init__(self) -> None:
        object.__setattr__(self, "grid", Grid(self.s))
        # every per-step table as its segments' start values and their change over the segment
        # (k - 1, ...), so that one gather and one product per table do a step (what the
        # optimiser's time goes to): the step [Phi | R] stacked over its change (4m, 3m); the
        # quasi-static y_s per [u, w u] (6, m), u = [sddot, sdot^2, sdot]; the torch's
        # [quasi-static per u | per y | static gravity] over [v, w v], v = [u, e_y, 1] (6, 2(m + 4))
        object.__setattr__(self, "_step", segments(np.concatenate([self.phi, self.ramp], axis=2), axis=1))
        object.__setattr__(self, "_static", segments(self.static, axis=1))
        torch = np.concatenate([self.quasi_static, self.torch, self.torch_static[:, :, None]], axis=2)
        object.__setattr__(self, "_torch", segments(torch, axis=2))
        # which of v's parts each torch output sums: quasi-static (u), vibration (u, e_y), total (all)
        m = self.r
        parts = np.array([[1, 1, 1]] * 3 + [[0, 1, 1]] * m + [[0, 0, 1]], float)
        object.__setattr__(self, "_parts", np.tile(parts, (2, 1)))

    @property
    def r(self) -> int:
        """Stepped coordinates m."""
        return self.loads.shape[2]

    def locate(self, s) -> tuple[np.ndarray, np.ndarray]:
        """Segment indices and weights (N,) of path positions s (N,) in the tables' grid."""
        return self.grid.locate(s)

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

    def advance(self, state: np.ndarray, s1, sd1, sdd1, at=None) -> np.ndarray:
        """One step of every candidate to its path state 1 (N,): the new state (N, 3m)
        (``at``: the path positions' location in the grid, when known)."""
        m = self.r
        i, w = self.locate(s1) if at is None else at
        ys1 = self.static_response(s1, sd1, sdd1, (i, w))
        z = state.copy()
        z[:, 2 * m:] -= ys1                                               # [e_0; y_s0 - y_s1]
        P = np.matmul(self._step[i], z[:, :, None])[:, :, 0]               # (N, 4m): [Phi|R] z, its change
        return np.concatenate([P[:, :2 * m] + w[:, None] * P[:, 2 * m:], ys1], axis=1)

    def coordinates(self, state: np.ndarray) -> np.ndarray:
        """The motion-induced Ritz coordinates y (N, m) of states (N, 3m)."""
        m = self.r
        return state[:, :m] + state[:, 2 * m:]

    def torch_array(self, state: np.ndarray, s, sd, sdd, at=None) -> np.ndarray:
        """[total, motion-induced, quasi-static motion-induced] torch elastic displacement
        (N, 3, 6) [m; rad] of states (N, 3m) at path states (N,)."""
        i, w = self.locate(s) if at is None else at
        v = np.concatenate([np.stack([sdd, sd * sd, sd], axis=1), state[:, :self.r],
                            np.ones((len(w), 1))], axis=1)
        Z = weighted(v, w)[:, :, None] * self._parts                 # (N, 2(m + 4), 3)
        return np.matmul(self._torch[i], Z)[:, :, ::-1].transpose(0, 2, 1)

    def torch_parts(self, state: np.ndarray, s, sd, sdd, at=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(total, motion-induced, quasi-static motion-induced) torch elastic displacement
        (N, 6) each [m; rad] of states (N, 3m) at path states (N,)."""
        out = self.torch_array(state, s, sd, sdd, at)
        return out[:, 0], out[:, 1], out[:, 2]

    def static_torch(self, s: np.ndarray, reduced: bool = True) -> np.ndarray:
        """Torch static deflection under gravity (m, 6) at path positions s (m,)."""
        return lerp(self.s, self.torch_static if reduced else self.static_full, s)


def tabulate(red: ReducedPath, step: float, modes: int | None = None) -> FlexTables:
    """The stepping tables of a reduced structure for a step of ``step`` s (see the module doc).

    ``modes``: step only the first ``modes`` Ritz coordinates (the basis is ordered by frequency at
    mid-path); the rest are condensed statically onto them (they follow the kept coordinates and
    the load without inertia, Guyan's reduction), so that the static response stays exact: the
    torch's quasi-static response is the full reduced model's, the oscillation the kept
    coordinates'.  None: all of them.  (The animation, which draws U = basis @ y, needs all of them.)
    """
    s_f = red.s
    r = red.K.shape[1]
    m = r if modes is None else int(min(modes, r))
    xs = np.linalg.solve(red.K, red.gravity[..., None])[..., 0]           # static gravity response
    # x = x_s(s) + y: x_s the static gravity response (smooth in s, handled exactly); y obeys
    # M y'' + C y' + K y = f_1 sddot + f_2 sdot^2 - M (x_s' sddot + x_s'' sdot^2) - C x_s' sdot
    dxs = np.gradient(xs, s_f, axis=0)
    ddxs = np.gradient(dxs, s_f, axis=0)
    f1 = red.inertial[:, 0] - np.einsum("kij,kj->ki", red.M, dxs)
    f2 = red.inertial[:, 1] - np.einsum("kij,kj->ki", red.M, ddxs)
    f3 = -np.einsum("kij,kj->ki", red.C, dxs)
    loads = np.stack([f1, f2, f3], axis=1)                               # (k, 3, r)
    quasi = np.einsum("kir,krs,kjs->kij", red.torch, np.linalg.inv(red.K), loads)   # (k, 6, 3)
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
        torch_m = red.torch @ Psi
        basis = None
    static = np.transpose(np.linalg.solve(K, np.transpose(loads_m, (0, 2, 1))), (0, 2, 1))   # (k, 3, m)
    phi, ramp = [], []
    eye = np.vstack([np.eye(m), np.zeros((m, m))])
    for Mk, Ck, Kk in zip(M, C, K):
        Phi, _, G1 = foh_discretisation(Mk, Ck, Kk, step)
        phi.append(Phi)
        ramp.append(eye - G1 @ Kk)
    return FlexTables(s_f, np.array(phi), np.array(ramp), static, loads_m, K, torch_m, torch_static,
                      red.static_full, quasi, red.frequencies_hz, basis, step, red.first_mode_hz,
                      red.first_mode_damping, red)


def flex_tables(model: FlexModel, rigid: RigidTables, grid: int = 41, step: float = 0.01,
                modes: int = 10, frequencies: int = 6, stepped: int | None = None) -> FlexTables:
    """The reduced structure at ``grid`` points along the path, tabulated for a step (s);
    ``stepped`` Ritz coordinates stepped (None: all), see :func:`tabulate`."""
    return tabulate(reduce_along_path(model, rigid, grid, modes, frequencies), step, stepped)

"""Everything that depends on the configuration alone, tabulated once along the weld path.

Every candidate follows the same geometric path; only its timing s(t) differs (DESIGN.md's lever).
With q(s) from IK along the path, q' = dq/ds and q'' = d2q/ds2 (exact, from J, Jdot and the path's
derivatives), any candidate's rigid motion is q(s), qdot = q' sdot, qddot = q' sddot + q'' sdot^2, and:

* motor torques (path-projected Eq 15): tau_m(s) = a(s) sddot + b(s) sdot^2 + d(s) sdot + g(s),
  with a = T M q', b = T (M q'' + c(q, q')), d = T D q', g = T g(q), T = G^-T / i
  (:class:`RigidTables`);
* the flexible structure on a fixed Ritz basis V (:mod:`weld_robot.flex.reduction`):
  M_r(s), C_r(s), K_r(s) and the torch map.  The reduced coordinates are split x = x_s(s) + y,
  x_s the static gravity response (tabulated, exact), y the motion-induced part driven by
  f_1(s) sddot + f_2(s) sdot^2 + f_3(s) sdot (inertial loads, and the x_s terms they imply), and
  stepped as its deviation from the quasi-static response by the exact first-order-hold
  discretisation for a step h (:class:`FlexTables`).

Tables are linear in s between grid points (``grid`` for the rigid part, ``flex_grid`` for the
structure).  Every per-step function takes arrays over a batch of N candidates.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from threadpoolctl import threadpool_limits

from weld_robot.flex.modal import natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.flex.reduction import foh_discretisation, ritz_basis
from weld_robot.robot.dynamics import RobotDynamics, motor_power, motor_speed, motor_torque
from weld_robot.robot.kinematics import IKError


class Grid:
    """A sorted grid of points, located fast when uniform (every grid here is a linspace)."""

    def __init__(self, points: np.ndarray) -> None:
        g = np.asarray(points, float)
        self.points, self.k = g, len(g)
        self.lo, self.hi = float(g[0]), float(g[-1])
        self.dx = (self.hi - self.lo) / (self.k - 1)
        self.uniform = bool(np.allclose(np.diff(g), self.dx, rtol=1e-9, atol=0))

    def locate(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Segment indices (N,) and weights (N,) of points x (N,), clamped to the ends."""
        x = np.minimum(np.maximum(np.asarray(x, float), self.lo), self.hi)
        g = self.points
        if self.uniform:
            i = np.minimum(((x - self.lo) / self.dx).astype(np.intp), self.k - 2)
        else:
            i = np.minimum(np.maximum(np.searchsorted(g, x, side="right") - 1, 0), self.k - 2)
        return i, (x - g[i]) / (g[i + 1] - g[i])


def locate(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segment indices (N,) and weights (N,) of points x (N,) in a sorted grid, clamped to its ends."""
    return Grid(grid).locate(x)


def lerp(grid: np.ndarray, table: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Linear interpolation of table (k, ...) at x (N,) along its first axis: (N, ...)."""
    i, w = locate(grid, np.atleast_1d(x))
    w = w.reshape(w.shape + (1,) * (table.ndim - 1))
    return (1 - w) * table[i] + w * table[i + 1]


def _segments(table: np.ndarray, axis: int) -> np.ndarray:
    """A table (k, ...) along a grid as its k - 1 segments' start values and their change over
    the segment, side by side along ``axis``: the value at weight w in segment i is the start
    part plus w times the change part."""
    return np.concatenate([table[:-1], np.diff(table, axis=0)], axis=axis)


def _weighted(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    """[u, w u] (N, 2p) of rows u (N, p) and segment weights w (N,): what a :func:`_segments`
    table is multiplied by."""
    return np.concatenate([u, w[:, None] * u], axis=1)


@dc.dataclass(frozen=True)
class RigidMotion:
    """The rigid robot at path states: arrays (N, n) rad, rad/s, rad/s^2, N m (motor side), W."""
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    motor_torque: np.ndarray
    motor_power: np.ndarray


@dc.dataclass(frozen=True)
class RigidTables:
    """q(s), q'(s), q''(s) and the path-projected motor-torque coefficients along the path."""
    s: np.ndarray            # (k,) m
    q: np.ndarray            # (k, n) rad
    q1: np.ndarray           # (k, n) rad/m
    q2: np.ndarray           # (k, n) rad/m^2
    tau_a: np.ndarray        # (k, n) N m per m/s^2 (motor side)
    tau_b: np.ndarray        # (k, n) N m per (m/s)^2
    tau_d: np.ndarray        # (k, n) N m per m/s
    tau_g: np.ndarray        # (k, n) N m
    motor_rate: np.ndarray   # (k, n) motor rad/s per m/s

    def __post_init__(self) -> None:
        object.__setattr__(self, "grid", Grid(self.s))
        # the motion as one product per step: [q, v, a, tau, omega] (5n) = [1, sdot, sddot, sdot^2]
        # (4) times these coefficients, linear in s between grid points: a table (k - 1, 8, 5n)
        # of each segment's start values and their change over it, weighted by [u, w u]
        z = np.zeros_like(self.q)
        coef = np.stack([np.concatenate(c, axis=1) for c in (
            (self.q, z, z, self.tau_g, z),                       # times 1
            (z, self.q1, z, self.tau_d, self.motor_rate),        # times sdot
            (z, z, self.q1, self.tau_a, z),                      # times sddot
            (z, z, self.q2, self.tau_b, z))], axis=1)            # times sdot^2
        object.__setattr__(self, "_coef", _segments(coef, axis=1))

    def motion_array(self, s, sd, sdd) -> np.ndarray:
        """[q, v, a, motor_torque, motor_power] (N, 5, n) at path states s, sd, sdd (N,) (see
        :class:`RigidMotion` for the units)."""
        s, sd, sdd = (np.atleast_1d(np.asarray(x, float)) for x in (s, sd, sdd))
        i, w = self.grid.locate(s)
        u = np.stack([np.ones_like(sd), sd, sdd, sd * sd], axis=1)
        out = np.matmul(_weighted(u, w)[:, None, :], self._coef[i])[:, 0].reshape(len(s), 5, -1)
        out[:, 4] = motor_power(out[:, 3], out[:, 4])                       # omega -> power
        return out

    def motion(self, s, sd, sdd) -> RigidMotion:
        """The rigid motion at path states s, sd, sdd (N,) m, m/s, m/s^2 (or scalars)."""
        return RigidMotion(*np.moveaxis(self.motion_array(s, sd, sdd), 1, 0))


# quintic Hermite basis on u in [0, 1] (rows: p0, h m0, h^2 a0, p1, h m1, h^2 a1; columns: u^0..u^5)
_QUINTIC_HERMITE = np.array([[1, 0, 0, -10, 15, -6], [0, 1, 0, -6, 8, -3], [0, 0, 0.5, -1.5, 1.5, -0.5],
                             [0, 0, 0, 10, -15, 6], [0, 0, 0, -4, 7, -3], [0, 0, 0, 0.5, -1, 0.5]])


def joint_trajectory(tables: RigidTables, s, sd, sdd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, qdot, qddot (N, n) at path states, for export.  q(s) is the quintic Hermite interpolant
    of the tables (exact q, q', q'' at the grid points; error O(h^6)) and q', q'' are its exact
    derivatives, so qdot = q' sdot and qddot = q' sddot + q'' sdot^2 are the exact time
    derivatives of the exported q(s(t)) (what a controller's feedforward needs)."""
    s, sd, sdd = (np.atleast_1d(np.asarray(x, float)) for x in (s, sd, sdd))
    i, u = locate(tables.s, s)
    h = (tables.s[i + 1] - tables.s[i])[:, None]
    P = u[:, None] ** np.arange(6)                                         # (N, 6) powers of u
    dP = np.c_[np.zeros(len(u)), P[:, :5] * np.arange(1, 6)]
    ddP = np.c_[np.zeros((len(u), 2)), P[:, :4] * np.arange(2, 6) * np.arange(1, 5)]
    ends = np.stack([tables.q[i], h * tables.q1[i], h * h * tables.q2[i],
                     tables.q[i + 1], h * tables.q1[i + 1], h * h * tables.q2[i + 1]], axis=1)   # (N, 6, n)
    q, q1, q2 = (np.einsum("Nb,Nbj->Nj", B @ _QUINTIC_HERMITE.T, ends) / h**k
                 for k, B in enumerate((P, dP, ddP)))
    return q, q1 * sd[:, None], q1 * sdd[:, None] + q2 * (sd * sd)[:, None]


def rigid_tables(dyn: RobotDynamics, path, q_start: np.ndarray, grid: int = 401) -> RigidTables:
    """IK along ``path`` from ``q_start`` (each point seeded by the last) and the
    path-projected dynamics at ``grid`` points.

    Raises:
        IKError: a point of the path is unreachable or needs a joint beyond its limits.
    """
    arm = dyn.arm
    ctx = dyn.plant.CreateDefaultContext()
    s_grid = np.linspace(0.0, path.length, grid)
    q, q1, q2 = [], [], []
    qk = np.asarray(q_start, float)
    for s in s_grid:
        try:
            qk = arm.ik(path.pose(s), qk, context=ctx)
        except IKError as err:
            p = np.round(path.pose(s).translation(), 4).tolist()
            raise IKError(f"seam: the torch pose at s = {s:.4g} m (p = {p} m) cannot be followed: {err}") from None
        _, _, V1, A1 = path.evaluate(s, 1.0, 0.0)
        arm.set_state(ctx, qk)
        J = arm.jacobian(ctx)
        dq = np.linalg.solve(J, V1)
        arm.set_state(ctx, qk, dq)
        ddq = np.linalg.solve(J, A1 - arm.bias(ctx))
        q.append(qk.copy()); q1.append(dq); q2.append(ddq)
    q, q1, q2 = np.array(q), np.array(q1), np.array(q2)
    n = dyn.n
    z = np.zeros(n)
    to_motor = lambda tau: motor_torque(tau, dyn.G_inv_T, dyn.ratio)
    a, b, d, g = [], [], [], []
    for qk, dq, ddq in zip(q, q1, q2):
        dyn.set_state(ctx, qk)                                           # at rest: the torques are
        a.append(to_motor(dyn.joint_torques(ctx, dq, gravity=False, damping=False)))   # M q' exactly
        d.append(to_motor(dyn.damping @ dq))
        g.append(to_motor(dyn.joint_torques(ctx, z, gravity=True, damping=False)))
        dyn.set_state(ctx, qk, dq)
        b.append(to_motor(dyn.joint_torques(ctx, ddq, gravity=False, damping=False)))
    return RigidTables(s_grid, q, q1, q2, *map(np.array, (a, b, d, g)),
                       motor_speed(q1, dyn.G, dyn.ratio))


@dc.dataclass(frozen=True)
class ReducedPath:
    """The structure on its Ritz basis V at grid points along the path, before discretisation."""
    s: np.ndarray               # (k,) m
    M: np.ndarray               # (k, r, r) V^T M V
    C: np.ndarray               # (k, r, r) V^T C V
    K: np.ndarray               # (k, r, r) V^T K V
    inertial: np.ndarray        # (k, 2, r): -V^T M U''_r per unit sddot and per unit sdot^2
    gravity: np.ndarray         # (k, r): V^T M g
    torch: np.ndarray           # (k, 6, r): torch elastic displacement per unit Ritz coordinate
    static_full: np.ndarray     # (k, 6): the full model's torch gravity deflection
    frequencies_hz: np.ndarray  # (k, m): the full model's first natural frequencies
    basis: np.ndarray           # (N, r)
    first_mode_hz: float        # at mid-path (full model)
    first_mode_damping: float   # its modal damping ratio

    def scaled(self, factor: float) -> "ReducedPath":
        """Every stiffness times ``factor``, every damping matrix kept: frequencies times
        sqrt(factor), damping ratios over it, static deflections over factor (the basis holds:
        the modes keep their shapes and the static responses their directions)."""
        root = float(np.sqrt(factor))
        return dc.replace(self, K=self.K * factor, static_full=self.static_full / factor,
                          frequencies_hz=self.frequencies_hz * root, first_mode_hz=self.first_mode_hz * root,
                          first_mode_damping=self.first_mode_damping / root)


def reduce_along_path(model: FlexModel, rigid: RigidTables, grid: int = 41, modes: int = 10,
                      frequencies: int = 6) -> ReducedPath:
    """The full model assembled at ``grid`` points along the path and reduced on one Ritz basis."""
    s_f = np.linspace(0.0, rigid.s[-1], grid)
    q_f, q1_f, q2_f = (lerp(rigid.s, t, s_f) for t in (rigid.q, rigid.q1, rigid.q2))
    g_field = model.gravity_field()
    zero = np.zeros(q_f.shape[1])
    mats = []
    for qk, dq, ddq in zip(q_f, q1_f, q2_f):
        S = model.matrices(qk)
        N1 = model.rigid_accelerations(qk, zero, dq)
        N2 = model.rigid_accelerations(qk, dq, ddq)
        mats.append((S, N1, N2))
    mid = grid // 2
    V = ritz_basis([(S.M, S.K, np.column_stack([S.M @ g_field, S.M @ N1, S.M @ N2]))
                    for S, N1, N2 in (mats[0], mats[mid], mats[-1])], reference=1, modes=modes)
    out = {k: [] for k in ("M", "C", "K", "inertial", "gravity", "torch", "static_full", "frequencies_hz")}
    for S, N1, N2 in mats:
        out["M"].append(V.T @ S.M @ V); out["C"].append(V.T @ S.C @ V); out["K"].append(V.T @ S.K @ V)
        out["inertial"].append([-V.T @ S.M @ N1, -V.T @ S.M @ N2])
        out["gravity"].append(V.T @ S.M @ g_field)
        out["torch"].append(S.torch_map @ V)
        out["static_full"].append(S.torch_map @ np.linalg.solve(S.K, S.M @ g_field))
        out["frequencies_hz"].append(natural_modes(S.M, S.K, frequencies)[0])
    S_mid = mats[mid][0]
    f, phi = natural_modes(S_mid.M, S_mid.K, 1)
    zeta = float(phi[:, 0] @ S_mid.C @ phi[:, 0] / (4 * np.pi * f[0]))
    return ReducedPath(s_f, *(np.array(out[k]) for k in out), V, float(f[0]), zeta)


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
        object.__setattr__(self, "_step", _segments(np.concatenate([self.phi, self.ramp], axis=2), axis=1))
        object.__setattr__(self, "_static", _segments(self.static, axis=1))
        torch = np.concatenate([self.quasi_static, self.torch, self.torch_static[:, :, None]], axis=2)
        object.__setattr__(self, "_torch", _segments(torch, axis=2))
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
        U = _weighted(np.stack([sdd, sd * sd, sd], axis=1), w)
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
        Z = _weighted(v, w)[:, :, None] * self._parts                 # (N, 2(m + 4), 3)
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


@dc.dataclass(frozen=True)
class PathTables:
    """The rigid tables, and the structure's when it was tabulated, along ``path``."""
    path: object
    rigid: RigidTables
    flex: FlexTables | None

    @property
    def length(self) -> float:
        return float(self.rigid.s[-1])


def path_tables(dyn: RobotDynamics, path, q_start: np.ndarray, model: FlexModel | None = None,
                grid: int = 401, flex_grid: int = 41, flex_step: float = 0.01,
                modes: int = 10, stepped: int | None = None) -> PathTables:
    """Tabulate ``path`` for the robot ``dyn`` and, when ``model`` is given, its structure.

    BLAS runs single-threaded here: the structure's 132 x 132 solves and eigenproblems took three
    times as long with OpenBLAS's threads on a 2-core machine (0.96 s against 0.28 s for the
    paper's task)."""
    with threadpool_limits(limits=1, user_api="blas"):
        rigid = rigid_tables(dyn, path, q_start, grid)
        flex = None if model is None else flex_tables(model, rigid, flex_grid, flex_step, modes, stepped=stepped)
    return PathTables(path, rigid, flex)

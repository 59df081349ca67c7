"""The rigid robot along the weld path, tabulated once (plain numpy over the robot's dynamics).

Every candidate follows the same geometric path; only its timing s(t) differs.  With q(s) from IK
along the path, q' = dq/ds and q'' = d2q/ds2 (exact, from J, Jdot and the path's derivatives), any
candidate's rigid motion is q(s), qdot = q' sdot, qddot = q' sddot + q'' sdot^2, and its motor
torques the path-projected Eq 15: tau_m(s) = a(s) sddot + b(s) sdot^2 + d(s) sdot + g(s), with
a = T M q', b = T (M q'' + c(q, q')), d = T D q', g = T g(q), T = G^-T / i.  Tables are linear in s
between grid points; every per-step function takes arrays over a batch of N candidates.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.along_path.grid import Grid, locate, segments, weighted
from weld_robot.robot.dynamics import RobotDynamics, motor_power, motor_speed, motor_torque
from weld_robot.robot.kinematics import IKError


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
        object.__setattr__(self, "_coef", segments(coef, axis=1))

    def motion_array(self, s, sd, sdd) -> np.ndarray:
        """[q, v, a, motor_torque, motor_power] (N, 5, n) at path states s, sd, sdd (N,) (see
        :class:`RigidMotion` for the units)."""
        s, sd, sdd = (np.atleast_1d(np.asarray(x, float)) for x in (s, sd, sdd))
        i, w = self.grid.locate(s)
        u = np.stack([np.ones_like(sd), sd, sdd, sd * sd], axis=1)
        out = np.matmul(weighted(u, w)[:, None, :], self._coef[i])[:, 0].reshape(len(s), 5, -1)
        out[:, 4] = motor_power(out[:, 3], out[:, 4])                       # omega -> power
        return out

    def motion(self, s, sd, sdd) -> RigidMotion:
        """The rigid motion at path states s, sd, sdd (N,) m, m/s, m/s^2 (or scalars)."""
        return RigidMotion(*np.moveaxis(self.motion_array(s, sd, sdd), 1, 0))


def drive_samples(tables: RigidTables, laws, spacing: float, per_piece: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """The rigid motion of a batch of laws (a :class:`weld_robot.trajectory.batch.LawBatch`)
    over their motion [0, T], independent of any simulation step: at most ``spacing`` s apart
    and ``per_piece`` intervals in each of the law's polynomial pieces at least (so the short
    jerk phases are resolved), each breakpoint from both sides (a trapezoid's acceleration
    jumps there).  Returns times t (N, K) s, sorted, padded with the law's end, and the motion
    (N, K, 5, n) [q, v, a, motor_torque, motor_power] (:meth:`RigidTables.motion_array`).  A
    jerk-limited law's joint acceleration peaks at its breakpoints, which are sampled exactly; the
    joint speed and the torque peak within pieces.  tests/along_path/test_rigid.py holds the
    energy and the peaks against a sampling every 0.1 ms; docs/results.md gives the errors
    measured over random candidates."""
    if not spacing > 0 or per_piece < 1:
        raise ValueError(f"spacing = {spacing} s, per_piece = {per_piece}: the drives' sampling needs "
                         "an interval > 0 and at least one interval per piece")
    T = laws.t1
    uniform = np.minimum(spacing * np.arange(int(np.ceil(T.max() / spacing)) + 1)[None, :], T[:, None])
    br = laws.breaks
    br = np.where(np.isfinite(br), np.minimum(br, T[:, None]), T[:, None])
    inner = (br[:, :-1, None] + (br[:, 1:] - br[:, :-1])[:, :, None] * np.arange(1, per_piece) / per_piece).reshape(len(T), -1)
    eps = 1e-9 * max(1.0, float(T.max()))
    t = np.concatenate([uniform, inner, br, br], axis=1)
    within = np.concatenate([uniform, inner, br - eps, br], axis=1)   # the piece each value is taken from
    order = np.lexsort((within, t), axis=1)
    t, within = np.take_along_axis(t, order, axis=1), np.take_along_axis(within, order, axis=1)
    c = laws.taylor(t, within)                                         # (N, K, D) about t itself
    N, K = t.shape
    motion = tables.motion_array(c[..., 0].ravel(), c[..., 1].ravel(), 2 * c[..., 2].ravel())
    return t, motion.reshape(N, K, 5, -1)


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
    return path_dynamics(dyn, s_grid, np.array(q), np.array(q1), np.array(q2))


def path_dynamics(dyn: RobotDynamics, s_grid: np.ndarray, q: np.ndarray, q1: np.ndarray,
                  q2: np.ndarray) -> RigidTables:
    """The rigid tables of a joint path given as q(s), q'(s), q''(s) (k, n) on the grid s (k,):
    the path-projected motor-torque coefficients computed at each point (any path in joint
    space, however it was found: IK along a pose path, or a joint-space move)."""
    ctx = dyn.plant.CreateDefaultContext()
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

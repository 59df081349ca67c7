"""Everything that depends on the configuration alone, tabulated once along the weld path.

Every candidate follows the same geometric path; only its timing s(t) differs (DESIGN.md's lever).
With q(s) from IK along the arc, q' = dq/ds and q'' = d2q/ds2 (exact, from J, Jdot and the arc's
derivatives), any candidate's rigid motion is q(s), qdot = q' sdot, qddot = q' sddot + q'' sdot^2, and:

* motor torques (path-projected Eq 15): tau_m(s) = a(s) sddot + b(s) sdot^2 + d(s) sdot + g(s),
  with a = T M q', b = T (M q'' + c(q, q')), d = T D q', g = T g(q), T = G^-T / i;
* the flexible structure, reduced on a fixed Ritz basis V (the first modes and the static load
  responses at the path's start, middle and end, M-orthonormalised): M_r(s), C_r(s), K_r(s) and
  the torch map, V^T (.) V of the full model.  The reduced coordinates are split x = x_s(s) + y,
  x_s the static gravity response (tabulated, exact), y the motion-induced part driven by
  f_1(s) sddot + f_2(s) sdot^2 + f_3(s) sdot (inertial loads, and the x_s terms they imply), and
  stepped by the exact first-order-hold discretisation of the reduced model for a step h.

Tables are linear in s between grid points (``grid`` for the rigid part, ``flex_grid`` for the
structure); tests hold the result to the full diagram.
"""
from __future__ import annotations

import bisect
import dataclasses as dc

import numpy as np
from scipy.linalg import eigh, expm

from weld_robot.dynamics import RobotDynamics
from weld_robot.flex.modal import natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.path import ArcPath


@dc.dataclass
class FlexTables:
    s: np.ndarray        # (k,) m
    Phi: np.ndarray      # (k, 2r, 2r)
    Gam0: np.ndarray     # (k, 2r, r)
    Gam1: np.ndarray     # (k, 2r, r)
    f_g: np.ndarray      # (k, r) gravity load
    f_1: np.ndarray      # (k, r) load on y per unit sddot
    f_2: np.ndarray      # (k, r) load on y per unit sdot^2
    torch: np.ndarray    # (k, 6, r)
    f_3: np.ndarray      # (k, r) load on y per unit sdot
    x_static: np.ndarray   # (k, r) static gravity response x_s(s)
    static_reduced: np.ndarray  # (k, 6) torch static deflection under gravity, reduced model
    static_full: np.ndarray     # (k, 6) the same, full model
    step: float          # s, the discretisation step h
    first_mode_hz: float
    first_mode_damping: float


class PathTables:
    """Tables along ``path`` for the robot ``dyn`` (and its flexible model when ``flex_step``)."""

    def __init__(self, dyn: RobotDynamics, path: ArcPath, q_start: np.ndarray, grid: int = 401,
                 flex_grid: int = 41, flex_step: float | None = 0.01, modes: int = 10) -> None:
        self.dyn, self.path = dyn, path
        self.s = np.linspace(0.0, path.length, grid)
        arm = dyn.arm
        q, q1, q2 = [], [], []
        qk = np.asarray(q_start, float)
        for s in self.s:
            qk = arm.ik(path.pose(s), qk)
            _, _, V1, A1 = path.evaluate(s, 1.0, 0.0)
            J = arm.jacobian(qk)
            dq = np.linalg.solve(J, V1)
            ddq = np.linalg.solve(J, A1 - arm.bias(qk, dq))
            q.append(qk.copy()); q1.append(dq); q2.append(ddq)
        self.q, self.q1, self.q2 = np.array(q), np.array(q1), np.array(q2)
        T = dyn.G_inv_T / dyn.ratio[:, None]
        a, b, d, g = [], [], [], []
        for qk, dq, ddq in zip(self.q, self.q1, self.q2):
            z = np.zeros(6)
            tau0 = dyn.joint_torques(qk, z, z, gravity=False, damping=False)   # zero at rest
            a.append(T @ (dyn.joint_torques(qk, z, dq, gravity=False, damping=False) - tau0))
            b.append(T @ dyn.joint_torques(qk, dq, ddq, gravity=False, damping=False))
            d.append(T @ (dyn.damping @ dq))
            g.append(T @ dyn.joint_torques(qk, z, z, gravity=True, damping=False))
        self.tau_a, self.tau_b, self.tau_d, self.tau_g = map(np.array, (a, b, d, g))
        self.motor_rate = (self.q1 @ dyn.G.T) * dyn.ratio          # motor speed per unit sdot
        self._rigid = np.concatenate([self.q, self.q1, self.q2, self.tau_a, self.tau_b, self.tau_d,
                                      self.tau_g, self.motor_rate], axis=1)
        self.flex = None if flex_step is None else self._flex_tables(flex_grid, flex_step, modes)
        self._grid = self.s.tolist()
        self._rigid8 = self._rigid.reshape(len(self.s), 8, 6)
        if self.flex is not None:
            ft = self.flex
            self._fgrid = ft.s.tolist()
            self._trans = np.concatenate([ft.Phi, ft.Gam0, ft.Gam1], axis=2)   # (k, 2r, 4r)
            self._loads = np.stack([ft.f_1, ft.f_2, ft.f_3], axis=1)           # (k, 3, r)
            self._torch_static = np.einsum("kij,kj->ki", ft.torch, ft.x_static)

    # -- rigid part -------------------------------------------------------------------------------
    def rigid_signals(self, s: float, sd: float, sdd: float) -> np.ndarray:
        """[q; qdot; qddot; tau_motor; power] (30,) for one path state (the fast path)."""
        i, w = _locate(self._grid, s)
        return np.concatenate(_drive(*((1 - w) * self._rigid8[i] + w * self._rigid8[i + 1]), sd, sdd))

    def rigid(self, s, sd, sdd) -> dict[str, np.ndarray]:
        """Joint motion and drive quantities for path states (arrays (m,) or scalars), each (m, 6)."""
        s, sd, sdd = (np.atleast_1d(np.asarray(x, float)) for x in (s, sd, sdd))
        rows = _lerp(self.s, self._rigid, s).reshape(-1, 8, 6).transpose(1, 0, 2)
        values = _drive(*rows, sd[:, None], sdd[:, None])
        return dict(zip(("q", "v", "a", "tau_motor", "power"), values))

    # -- flexible part ----------------------------------------------------------------------------
    def _flex_tables(self, k: int, h: float, modes: int) -> FlexTables:
        fm = FlexModel(self.dyn)
        s_f = np.linspace(0.0, self.path.length, k)
        q_f = _lerp(self.s, self.q, s_f)
        q1_f = _lerp(self.s, self.q1, s_f)
        q2_f = _lerp(self.s, self.q2, s_f)
        mats = []
        for qk, dq, ddq in zip(q_f, q1_f, q2_f):
            S = fm.matrices(qk)
            N1 = fm.rigid_accelerations(qk, np.zeros(6), dq)
            N2 = fm.rigid_accelerations(qk, dq, ddq)
            mats.append((S, N1, N2))
        # Ritz basis from three configurations: modes plus static responses to the three loads
        vecs = []
        g_field = fm.gravity_field()
        for i in (0, k // 2, k - 1):
            S, N1, N2 = mats[i]
            _, phi = natural_modes(S.M, S.K, modes)
            static = np.linalg.solve(S.K, np.column_stack([S.M @ g_field, S.M @ N1, S.M @ N2]))
            vecs += [phi, static]
        V = np.column_stack(vecs)
        Mmid = mats[k // 2][0].M
        w, U = eigh(V.T @ Mmid @ V)
        keep = w > 1e-10 * w.max()
        V = V @ U[:, keep] / np.sqrt(w[keep])                      # M_mid-orthonormal
        Kr = V.T @ mats[k // 2][0].K @ V
        _, P = eigh(Kr, V.T @ Mmid @ V)                            # diagonalise at mid-path
        V = V @ P
        r = V.shape[1]
        Phi, G0, G1, fg, f1, f2, tor, Ms, Cs = [], [], [], [], [], [], [], [], []
        st_red, st_full, xs = [], [], []
        for S, N1, N2 in mats:
            Mr, Cr, Kr = V.T @ S.M @ V, V.T @ S.C @ V, V.T @ S.K @ V
            xs.append(np.linalg.solve(Kr, V.T @ S.M @ g_field))
            st_full.append(S.torch_map @ np.linalg.solve(S.K, S.M @ g_field))
            Minv = np.linalg.inv(Mr)
            A = np.block([[np.zeros((r, r)), np.eye(r)], [-Minv @ Kr, -Minv @ Cr]])
            B = np.vstack([np.zeros((r, r)), Minv])
            n = 2 * r
            big = np.zeros((n + 2 * r, n + 2 * r))
            big[:n, :n] = A * h
            big[:n, n:n + r] = B * h
            big[n:n + r, n + r:] = np.eye(r)
            E = expm(big)
            Phi.append(E[:n, :n]); G1.append(E[:n, n + r:]); G0.append(E[:n, n:n + r] - E[:n, n + r:])
            fg.append(V.T @ S.M @ g_field); f1.append(-V.T @ S.M @ N1); f2.append(-V.T @ S.M @ N2)
            tor.append(S.torch_map @ V)
            Ms.append(Mr); Cs.append(Cr)
            st_red.append(tor[-1] @ xs[-1])
        # x = x_s(s) + y: x_s the static gravity response (smooth in s, handled exactly); y obeys
        # M y'' + C y' + K y = f_1 sddot + f_2 sdot^2 - M (x_s' sddot + x_s'' sdot^2) - C x_s' sdot
        xs = np.array(xs)
        dxs = np.gradient(xs, s_f, axis=0)
        ddxs = np.gradient(dxs, s_f, axis=0)
        f1 = np.array(f1) - np.einsum("kij,kj->ki", np.array(Ms), dxs)
        f2 = np.array(f2) - np.einsum("kij,kj->ki", np.array(Ms), ddxs)
        f3 = -np.einsum("kij,kj->ki", np.array(Cs), dxs)
        f, phi = natural_modes(mats[k // 2][0].M, mats[k // 2][0].K, 1)
        zeta = float(phi[:, 0] @ mats[k // 2][0].C @ phi[:, 0] / (4 * np.pi * f[0]))
        self.basis_size = r
        self.basis = V                                             # (N, r) Ritz vectors
        return FlexTables(s_f, *map(np.array, (Phi, G0, G1, fg, f1, f2, tor)), f3, xs,
                          np.array(st_red), np.array(st_full), h, float(f[0]), zeta)

    def flex_update(self, z: np.ndarray, f0: np.ndarray, s1: float, sd1: float, sdd1: float
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """One step of the structure to path state 1: (z1, load f1, total torch displacement,
        its motion-induced part).  The transition is interpolated at s1 (s moves < 0.1 mm in a
        step at these speeds)."""
        i, w = _locate(self._fgrid, s1)
        L = (1 - w) * self._loads[i] + w * self._loads[i + 1]
        f1 = L[0] * sdd1 + L[1] * (sd1 * sd1) + L[2] * sd1
        zf = np.concatenate([z, f0, f1])
        z1 = (1 - w) * (self._trans[i] @ zf) + w * (self._trans[i + 1] @ zf)
        r = len(f1)
        vib = (1 - w) * (self.flex.torch[i] @ z1[:r]) + w * (self.flex.torch[i + 1] @ z1[:r])
        return z1, f1, vib + (1 - w) * self._torch_static[i] + w * self._torch_static[i + 1], vib

    def flex_load(self, s, sd, sdd) -> np.ndarray:
        """Load (r,) on y for one path state: f_1 sddot + f_2 sdot^2 + f_3 sdot."""
        i, w = _locate(self._fgrid, s)
        L = (1 - w) * self._loads[i] + w * self._loads[i + 1]
        return L[0] * sdd + L[1] * (sd * sd) + L[2] * sd

    def torch(self, z: np.ndarray, s) -> np.ndarray:
        """Total torch elastic displacement (6,) [m; rad]: static gravity part at s plus the
        motion-induced part of the state z."""
        r = self.flex.f_g.shape[1]
        i, w = _locate(self._fgrid, s)
        T = (1 - w) * self.flex.torch[i] + w * self.flex.torch[i + 1]
        xs = (1 - w) * self.flex.x_static[i] + w * self.flex.x_static[i + 1]
        return T @ (xs + z[:r])

    def static_torch(self, s: np.ndarray, reduced: bool = True) -> np.ndarray:
        """Torch static deflection under gravity (m, 6) at path positions s (m,)."""
        table = self.flex.static_reduced if reduced else self.flex.static_full
        return _lerp(self.flex.s, table, np.atleast_1d(np.asarray(s, float)))

    def initial_flex_state(self) -> np.ndarray:
        """At rest in static equilibrium: no motion-induced deflection."""
        return np.zeros(2 * self.flex.f_g.shape[1])


def _drive(q, q1, q2, ta, tb, td, tg, mr, sd, sdd) -> tuple:
    """(q, qdot, qddot, tau_motor, power) from the rigid tables' rows and the path rates."""
    sd2 = sd * sd
    tau = ta * sdd + tb * sd2 + td * sd + tg
    return q, q1 * sd, q1 * sdd + q2 * sd2, tau, tau * (mr * sd)


def _lerp(grid: np.ndarray, table: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Row-wise linear interpolation of table (k, m) at x (n,), clamped to the grid."""
    x = np.clip(x, grid[0], grid[-1])
    i = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, len(grid) - 2)
    w = ((x - grid[i]) / (grid[i + 1] - grid[i]))[:, None]
    return (1 - w) * table[i] + w * table[i + 1]


def _locate(grid: list[float], x: float) -> tuple[int, float]:
    """Segment index and weight of x in a sorted grid (a list), clamped to its ends."""
    x = min(max(float(x), grid[0]), grid[-1])
    i = min(max(bisect.bisect_right(grid, x) - 1, 0), len(grid) - 2)
    return i, (x - grid[i]) / (grid[i + 1] - grid[i])

"""The flexible structure along the weld path on one Ritz basis, before discretisation (plain
numpy over the KED model): M_r(s), C_r(s), K_r(s), the inertial and gravity loads and the torch
map at grid points (:mod:`weld_robot.flex.reduction` for the basis)."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.along_path.grid import lerp
from weld_robot.along_path.rigid import RigidTables
from weld_robot.flex.modal import natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.flex.reduction import ritz_basis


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
    rigid_field: np.ndarray | None = None   # (k, r, n): Psi = M_r^-1 V^T M U_j, the rigid displacement
                                            # field per unit joint angle on the basis (M-projection)
    jacobian: np.ndarray | None = None      # (k, 6, n): the torch's rigid displacement per unit joint angle
    feedforward: np.ndarray | None = None   # (k, n, 3): the commanded joint correction per unit
                                            # [sddot, sdot^2, sdot] (rad per m/s^2, (m/s)^2, m/s)

    def with_feedforward(self, joint: np.ndarray | None) -> "ReducedPath":
        """This structure driven, besides the path, by a joint correction dq = D(s) u (``joint``
        D (k, n, 3); None: none), see :func:`weld_robot.along_path.stepping.tabulate`."""
        if joint is not None:
            if self.rigid_field is None:
                raise ValueError("a joint feed-forward needs the rigid fields: reduce with joint_fields()")
            joint = np.asarray(joint, float)
            want = (len(self.s), self.rigid_field.shape[2], 3)
            if joint.shape != want or not np.all(np.isfinite(joint)):
                raise ValueError(f"a joint feed-forward must be finite with shape {want}; got {joint.shape}")
        return dc.replace(self, feedforward=joint)

    def scaled(self, factor: float) -> "ReducedPath":
        """Every stiffness times ``factor``, every damping matrix kept: frequencies times
        sqrt(factor), damping ratios over it, static deflections over factor (the basis holds:
        the modes keep their shapes and the static responses their directions)."""
        root = float(np.sqrt(factor))
        return dc.replace(self, K=self.K * factor, static_full=self.static_full / factor,
                          frequencies_hz=self.frequencies_hz * root, first_mode_hz=self.first_mode_hz * root,
                          first_mode_damping=self.first_mode_damping / root)


def joint_fields(model: FlexModel, rigid: RigidTables, red: ReducedPath) -> ReducedPath:
    """``red`` with each joint's rigid displacement field on its basis and the torch's rigid
    Jacobian at its grid points (from the nodes' rigid kinematics: the field of a unit joint
    angle is the nodal acceleration field of a unit joint acceleration at rest)."""
    q_f = lerp(rigid.s, rigid.q, red.s)
    n = q_f.shape[1]
    V, fields, jac = red.basis, [], []
    for qk, Mr in zip(q_f, red.M):
        S = model.matrices(qk)
        U = np.column_stack([model.rigid_accelerations(qk, np.zeros(n), e) for e in np.eye(n)])   # (N, n)
        fields.append(np.linalg.solve(Mr, V.T @ S.M @ U))
        jac.append(S.torch_map @ U)
    return dc.replace(red, rigid_field=np.array(fields), jacobian=np.array(jac))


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

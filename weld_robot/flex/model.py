"""Kineto-elastodynamic model of the welding robot (paper Sec 3, Eq 17-40): substructures and assembly.

Instantaneous structure (assumption 2): at a configuration q the links are beams fixed in their
current poses, and the elastic coordinates U are small motions about them.  Substructures:

* beams (Eq 24-36): 11 spatial Euler-Bernoulli elements: rear arm 2, pull rod 2, rotating arm 2
  (its rear and front parts), left crank, right crank, auxiliary rod, forearm, wrist; each link's
  density makes rho A L its Table 1 mass; Rayleigh damping C = alpha M + beta K;
* rigid bodies on nodes: the waist (on its bearing) and the flange with the torch;
* bearings (Eq 37-38) at every joint and pin: a spring-damper between the two sides, stiff in the
  three translations and the two tilts, free about the pin axis;
* drives (Eq 19-23) at the six driven joints: a rotor coordinate theta_m with I_m, the servo's
  C_m and K_m to its stator (theta_d = 0 in the instantaneous structure), and the reducer
  K_H, C_H on the twist theta_m / i - theta_R, theta_R the joint's elastic rotation about its axis.
  Motors 2 and 3 sit on the waist and turn the right and left cranks.

Every pin keeps its two sides as separate 6-DOF nodes joined by a bearing, so the model has
21 nodes x 6 + 6 rotors = 132 coordinates, not the paper's 57 + 6 = 63 (the paper does not give
its node layout; a bearing needs both sides).  Equation (Eq 40): M U'' + C U' + K U = F - M U''_r with
F the gravity load and U''_r the nodal accelerations of the rigid motion (rotors: i phi'').
The rotors' stator motion is neglected in their kinetic energy (it is 1/i of theirs).
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.flex.beam import element_frame, element_matrices, transformation, tube_section
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.robot.parallelogram import point_kinematics
from weld_robot.robot.params import RobotParams
from weld_robot.robot.sdf import body_inertias


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def _offset(r: np.ndarray) -> np.ndarray:
    """Displacement [u; theta] of a point at world offset r from a node: T(r) @ node DOFs."""
    T = np.eye(6)
    T[:3, 3:] = -_skew(r)
    return T


@dc.dataclass
class Joint:
    name: str
    parent: str | None       # node (None: the ground)
    parent_offset: tuple     # (body, point in body frame) of the pin on the parent side, or None
    child: str
    axis: tuple              # (body, axis in body frame)
    drive: int | None        # motor index 0..5


def _layout(p: RobotParams):
    L = p.links
    d = p.geometry.side_offset
    l1, l2, l4, l5, l6 = (L.left_crank.length, L.pull_rod.length, L.rear_arm.length,
                          L.auxiliary_rod.length, L.right_crank.length)
    nodes = {
        "W0": ("waist", (0, 0, 0)),
        "S_ra": ("rear_arm", (0, 0, 0)), "M_ra": ("rear_arm", (l6, 0, 0)), "E_ra": ("rear_arm", (l4, 0, 0)),
        "P_rc": ("right_crank", (0, 0, 0)), "N_rc": ("right_crank", (l6, 0, 0)),
        "N_ar": ("auxiliary_rod", (0, 0, 0)), "M_ar": ("auxiliary_rod", (l5, 0, 0)),
        "O_lc": ("left_crank", (0, 0, 0)), "G_lc": ("left_crank", (0, 0, l1)),
        "G_pr": ("pull_rod", (0, 0, 0)), "Q_pr": ("pull_rod", (l2 / 2, 0, 0)), "F_pr": ("pull_rod", (l2, 0, 0)),
        "F_rot": ("rotating_arm", (0, 0, L.rotating_arm_rear.length)), "E_rot": ("rotating_arm", (0, 0, 0)),
        "W4_rot": ("rotating_arm", (0, 0, -L.rotating_arm_front.length)),
        "W4_fa": ("forearm", (0, 0, 0)), "W5_fa": ("forearm", (0, 0, -L.forearm.length)),
        "W5_wr": ("wrist", (0, 0, 0)), "W6_wr": ("wrist", (0, 0, -L.wrist.length)),
        "T": ("flange", (0, 0, 0)),
    }
    elements = [("rear_arm", "S_ra", "M_ra"), ("rear_arm", "M_ra", "E_ra"),
                ("right_crank", "P_rc", "N_rc"), ("auxiliary_rod", "N_ar", "M_ar"),
                ("left_crank", "O_lc", "G_lc"), ("pull_rod", "G_pr", "Q_pr"), ("pull_rod", "Q_pr", "F_pr"),
                ("rotating_arm_rear", "F_rot", "E_rot"), ("rotating_arm_front", "E_rot", "W4_rot"),
                ("forearm", "W4_fa", "W5_fa"), ("wrist", "W5_wr", "W6_wr")]
    pin = ("waist", (0, -1, 0))
    S = np.array([p.geometry.shoulder_forward, 0.0, p.geometry.shoulder_height])
    joints = [
        Joint("joint_1", None, None, "W0", ("waist", (0, 0, 1)), 0),
        Joint("shoulder", "W0", ("waist", tuple(S)), "S_ra", pin, None),
        Joint("right_crank_pivot", "W0", ("waist", tuple(S + [-l5, -d, 0])), "P_rc", pin, 1),
        Joint("left_crank_pivot", "W0", ("waist", tuple(S + [0, d, 0])), "O_lc", pin, 2),
        Joint("pin_N", "N_rc", None, "N_ar", pin, None),
        Joint("pin_M", "M_ra", ("rear_arm", (l6, -d, 0)), "M_ar", pin, None),
        Joint("pin_G", "G_lc", None, "G_pr", pin, None),
        Joint("pin_F", "F_rot", ("rotating_arm", (0, d, L.rotating_arm_rear.length)), "F_pr", pin, None),
        Joint("elbow", "E_ra", None, "E_rot", pin, None),
        Joint("joint_4", "W4_rot", None, "W4_fa", ("rotating_arm", (0, 0, -1)), 3),
        Joint("joint_5", "W5_fa", None, "W5_wr", ("forearm", (0, -1, 0)), 4),
        Joint("joint_6", "W6_wr", None, "T", ("wrist", (0, 0, -1)), 5),
    ]
    return nodes, elements, joints


def elastic_load(M: np.ndarray, gravity_field: np.ndarray, rigid_acc: np.ndarray) -> np.ndarray:
    """The load on the elastic coordinates of Eq 40, F - M U''_r = M (g - U''_r) (N,), for a
    gravity field and rigid accelerations (N,) in the coordinates of M (N, N)."""
    return M @ (gravity_field - rigid_acc)


def rigid_body_mass(mass: float, com: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """6x6 mass matrix of a rigid body on a node, DOFs [u; theta] of the node (world frame),
    centre of mass at world offset ``com``, inertia about it ``inertia`` (world frame)."""
    S = _skew(com)
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = -mass * S
    M[3:, :3] = mass * S
    M[3:, 3:] = inertia - mass * S @ S
    return M


@dc.dataclass
class StructureMatrices:
    """Assembled system at one configuration: matrices (N, N), gravity-minus-rigid load (N,)."""
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    load: np.ndarray
    torch_map: np.ndarray   # (6, N): torch-tip elastic [translation m; rotation rad] = torch_map @ U


class FlexModel:
    """The assembled KED model; physical parameters come from ``params`` (models/params.yaml).

    Args:
        dyn: the robot (kinematics of every body, open chain and parallelogram links).
        params: robot parameters; defaults to ``dyn.params``.
    """

    def __init__(self, dyn: RobotDynamics, params: RobotParams | None = None) -> None:
        self.dyn = dyn
        self.p = p = dyn.params if params is None else params
        self.nodes, self.elements, self.joints = _layout(p)
        self.node_index = {n: 6 * i for i, n in enumerate(self.nodes)}
        self.n_nodes = len(self.nodes)
        self.motor_index = [6 * self.n_nodes + k for k in range(6)]
        self.N = 6 * self.n_nodes + 6
        fx = p.flex
        self._local = []
        for link_name, a, b in self.elements:
            link = getattr(p.links, link_name)
            sec = getattr(fx.sections, link_name)
            A, Iy, Iz, J = tube_section(sec.outer_diameter, sec.wall)
            n_el = sum(1 for e in self.elements if e[0] == link_name)
            rho = link.mass / (A * link.length)
            Me, Ke = element_matrices(length=link.length / n_el, area=A, Iy=Iy, Iz=Iz, J=J,
                                      E=fx.youngs_modulus, G=fx.shear_modulus, rho=rho)
            self._local.append((Me, Ke))
        bi = body_inertias(p)
        self._rigid = {"W0": bi["waist"], "T": bi["flange"]}
        b = p.bearing
        self._kb = np.diag([b.stiffness_translation] * 3 + [b.stiffness_tilt] * 2 + [0.0])
        self._cb = np.diag([b.damping_translation] * 3 + [b.damping_rotation] * 2 + [0.0])
        self.G = dyn.G

    # -- geometry at q ---------------------------------------------------------------------------
    def node_positions(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """World positions (m) of the nodes at q."""
        m = self.dyn.body_motions(self.dyn.context(q))
        return {n: m[b].p + m[b].R @ np.asarray(r, float) for n, (b, r) in self.nodes.items()}

    def rigid_accelerations(self, q: np.ndarray, v: np.ndarray, vdot: np.ndarray) -> np.ndarray:
        """U''_r (N,): each node's rigid translational and angular acceleration (world), and each
        rotor's rigid acceleration i (G qddot)."""
        m = self.dyn.body_motions(self.dyn.context(q, v))
        acc = np.zeros(self.N)
        for n, (b, r) in self.nodes.items():
            _, a, alpha = point_kinematics(m[b], np.asarray(r, float), v, vdot)
            i = self.node_index[n]
            acc[i:i + 3], acc[i + 3:i + 6] = a, alpha
        acc[self.motor_index] = self.p.gear_ratios * (self.G @ vdot)
        return acc

    def gravity_field(self) -> np.ndarray:
        """(N,) gravity acceleration on every node's translational z coordinate (m/s^2)."""
        g = np.zeros(self.N)
        g[2:6 * self.n_nodes:6] = -self.p.gravity
        return g

    # -- assembly ---------------------------------------------------------------------------------
    def matrices(self, q: np.ndarray, v: np.ndarray | None = None, vdot: np.ndarray | None = None
                 ) -> StructureMatrices:
        """Assemble M, C, K at q and the load F - M U''_r for the rigid motion (q, v, vdot)
        (only gravity when v and vdot are None)."""
        p, N = self.p, self.N
        ctx = self.dyn.context(q)
        mo = self.dyn.body_motions(ctx)
        pos = {n: mo[b].p + mo[b].R @ np.asarray(r, float) for n, (b, r) in self.nodes.items()}
        M, K, C = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
        fx = p.flex
        for (link_name, a, b), (Me, Ke) in zip(self.elements, self._local):
            body = self.nodes[a][0]
            lam = element_frame(pos[a], pos[b], mo[body].R @ np.array([0.0, 1.0, 0.0]))
            T = transformation(lam)
            Mw, Kw = T.T @ Me @ T, T.T @ Ke @ T
            idx = np.r_[self.node_index[a]:self.node_index[a] + 6, self.node_index[b]:self.node_index[b] + 6]
            ix = np.ix_(idx, idx)
            M[ix] += Mw
            K[ix] += Kw
            C[ix] += fx.rayleigh_alpha * Mw + fx.rayleigh_beta * Kw
        for n, body_inertia in self._rigid.items():
            R = mo[self.nodes[n][0]].R
            i = self.node_index[n]
            M[i:i + 6, i:i + 6] += rigid_body_mass(body_inertia.mass, R @ body_inertia.com,
                                                   R @ body_inertia.inertia @ R.T)
        for j in self.joints:
            self._add_joint(j, mo, pos, M, C, K)
        acc = np.zeros(N) if v is None else self.rigid_accelerations(q, v, vdot)
        load = elastic_load(M, self.gravity_field(), acc)
        tip = np.zeros((6, N))
        iT = self.node_index["T"]
        r_tip = self.dyn.arm.pose(ctx).translation() - pos["T"]
        tip[:, iT:iT + 6] = _offset(r_tip)
        return StructureMatrices(M, C, K, load, tip)

    def _add_joint(self, j: Joint, mo, pos, M, C, K) -> None:
        N = self.N
        axis_body, axis_local = j.axis
        e = mo[axis_body].R @ np.asarray(axis_local, float)
        # relative displacement (child side - parent side) of the pin, 6 x N
        Lmap = np.zeros((6, N))
        ic = self.node_index[j.child]
        Lmap[:, ic:ic + 6] += np.eye(6)
        if j.parent is not None:
            ip = self.node_index[j.parent]
            if j.parent_offset is None:
                r = pos[j.child] - pos[j.parent]
            else:
                b, r_B = j.parent_offset
                r = mo[b].p + mo[b].R @ np.asarray(r_B, float) - pos[j.parent]
            Lmap[:, ip:ip + 6] -= _offset(r)
        # bearing frame: z along the pin axis
        frame = element_frame(np.zeros(3), e, np.array([1.0, 0.0, 0.0]))   # rows: e, y, z
        Rb = np.vstack([frame[1], frame[2], frame[0]])                       # z = axis
        B = np.zeros((6, 6)); B[:3, :3] = Rb; B[3:, 3:] = Rb
        D = B @ Lmap
        K += D.T @ self._kb @ D
        C += D.T @ self._cb @ D
        if j.drive is not None:
            d = self.p.drives[j.drive]
            im = self.motor_index[j.drive]
            l = np.zeros(N)
            l[im] = 1.0 / d.gear_ratio
            l -= e @ Lmap[3:, :]          # theta_R: elastic twist of the joint about its axis
            K += d.reducer_stiffness * np.outer(l, l)
            C += d.reducer_damping * np.outer(l, l)
            M[im, im] += d.rotor_inertia
            K[im, im] += d.servo_stiffness
            C[im, im] += d.motor_damping

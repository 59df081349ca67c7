"""Kineto-elastodynamic model (paper Sec 3, Eq 17-40): the assembly of a structure (data, see
:mod:`weld_robot.flex.structure`) over a robot's rigid motion.

Instantaneous structure (assumption 2): at a configuration q the bodies are fixed in their current
poses and the elastic coordinates U are small motions about them: 6 per node (translations and
rotations, world frame) and one rotor angle per drive.  Substructures:

* beams (Eq 24-36): spatial Euler-Bernoulli elements in their current frames, Rayleigh damping
  C = alpha M + beta K;
* rigid bodies on nodes (lumped masses);
* bearings (Eq 37-38) at joints and pins: a spring-damper between the two sides, stiff in the
  three translations and the two tilts, free about the pin axis;
* drives (Eq 19-23): a rotor coordinate theta_m with I_m, the servo's C_m and K_m to its stator
  (theta_d = 0 in the instantaneous structure), and the reducer K_H, C_H on the twist
  theta_m / i - theta_R, theta_R the joint's elastic rotation about its axis.

Equation (Eq 40): M U'' + C U' + K U = F - M U''_r with F the gravity load and U''_r the nodal
accelerations of the rigid motion (rotors: i phi'').  The rotors' stator motion is neglected in
their kinetic energy (it is 1/i of theirs).
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.flex.beam import element_frame, element_matrices, transformation, tube_section
from weld_robot.flex.structure import Joint, Structure, validate_structure
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.robot.parallelogram import point_kinematics


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def _offset(r: np.ndarray) -> np.ndarray:
    """Displacement [u; theta] of a point at world offset r from a node: T(r) @ node DOFs."""
    T = np.eye(6)
    T[:3, 3:] = -_skew(r)
    return T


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
    """The assembled KED model of ``structure`` on the robot ``dyn``.

    Args:
        dyn: the robot (kinematics of every body its nodes name, open chain and passive links).
        structure: the structure (default: the welding robot's, from ``dyn.params``).

    Attributes:
        nodes: name -> (body, point); elements: (link, node a, node b) per beam; joints;
        node_index: name -> first DOF; motor_index: DOF of each motor's rotor; N: DOF count.
    """

    def __init__(self, dyn: RobotDynamics, structure: Structure | None = None) -> None:
        if structure is None:
            if dyn.params is None:
                raise ValueError("a structure is needed for a robot without the welding robot's parameters")
            from weld_robot.flex.layout import weld_robot_structure
            structure = weld_robot_structure(dyn.params)
        self.dyn, self.structure = dyn, validate_structure(structure)
        s = structure
        self.nodes = {n.name: (n.body, tuple(n.point)) for n in s.nodes}
        self.elements = [(b.link, b.a, b.b) for b in s.beams]
        self.joints: list[Joint] = list(s.joints)
        self.node_index = {n: 6 * i for i, n in enumerate(self.nodes)}
        self.n_nodes = len(self.nodes)
        drives = sorted((j.drive for j in s.joints if j.drive is not None), key=lambda d: d.motor)
        self.drives = drives
        self.motor_index = [6 * self.n_nodes + k for k in range(len(drives))]
        self.gear_ratios = np.array([d.gear_ratio for d in drives])
        self.N = 6 * self.n_nodes + len(drives)
        self._local = []
        for b in s.beams:
            A, Iy, Iz, J = tube_section(b.section.outer_diameter, b.section.wall)
            self._local.append(element_matrices(length=b.length, area=A, Iy=Iy, Iz=Iz, J=J,
                                                E=b.youngs_modulus, G=b.shear_modulus, rho=b.density))
        self._masses = [(m.node, m.mass, np.array(m.com, float) - np.array(self.nodes[m.node][1], float),
                         np.array(m.inertia, float).reshape(3, 3), m.name or m.node) for m in s.masses]
        self._bearing = [(np.diag([j.bearing.stiffness_translation] * 3 + [j.bearing.stiffness_tilt] * 2 + [0.0]),
                          np.diag([j.bearing.damping_translation] * 3 + [j.bearing.damping_rotation] * 2 + [0.0]))
                         for j in s.joints]
        self.G = dyn.G
        if len(drives) and self.G.shape[0] < len(drives):
            raise ValueError(f"the structure drives {len(drives)} motors; the robot has {self.G.shape[0]}")

    def joint_servo(self) -> tuple[np.ndarray, np.ndarray]:
        """The drives' servo stiffness and damping reflected to the joints (n, n) [N m/rad;
        N m s/rad]: G^T diag(K_m i^2) G and G^T diag(C_m i^2) G (rotor angle i G q, the servo a
        spring and damper from each rotor to its stator; joints without a drive get zero)."""
        k = len(self.drives)
        G = self.G[:k]
        Km = np.array([d.servo_stiffness for d in self.drives]) * self.gear_ratios ** 2
        Cm = np.array([d.motor_damping for d in self.drives]) * self.gear_ratios ** 2
        return G.T @ np.diag(Km) @ G, G.T @ np.diag(Cm) @ G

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
        if self.motor_index:
            acc[self.motor_index] = self.gear_ratios * (self.G @ vdot)[:len(self.drives)]
        return acc

    def gravity_field(self) -> np.ndarray:
        """(N,) gravity acceleration on every node's translational z coordinate (m/s^2)."""
        g = np.zeros(self.N)
        g[2:6 * self.n_nodes:6] = self.dyn.plant.gravity_field().gravity_vector()[2]
        return g

    # -- assembly ---------------------------------------------------------------------------------
    def matrices(self, q: np.ndarray, v: np.ndarray | None = None, vdot: np.ndarray | None = None
                 ) -> StructureMatrices:
        """Assemble M, C, K at q and the load F - M U''_r for the rigid motion (q, v, vdot)
        (only gravity when v and vdot are None)."""
        return self._assemble(q, v, vdot)

    def parts(self, q: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
        """Each component's share of K and of M at q, (N, N) each, summing to K and M: beams by
        link (``beam <link>``), bearings by joint (``bearing <joint>``), drives (``reducer <k>``,
        ``servo <k>``, ``rotor <k>``, k from 1) and lumped masses (``mass <name>``, the node's
        name for a mass without one)."""
        stiff, mass = {}, {}
        self._assemble(q, None, None, (stiff, mass))
        return stiff, mass

    def _assemble(self, q, v, vdot, collect=None) -> StructureMatrices:
        N = self.N
        ctx = self.dyn.context(q)
        mo = self.dyn.body_motions(ctx)
        pos = {n: mo[b].p + mo[b].R @ np.asarray(r, float) for n, (b, r) in self.nodes.items()}
        M, K, C = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
        alpha, beta = self.structure.rayleigh_alpha, self.structure.rayleigh_beta

        def share(kind: str, name: str, ix, value) -> None:
            if collect is not None:
                target = collect[0] if kind == "K" else collect[1]
                target.setdefault(name, np.zeros((N, N)))[ix] += value

        for (link_name, a, b), (Me, Ke) in zip(self.elements, self._local):
            body = self.nodes[a][0]
            lam = element_frame(pos[a], pos[b], mo[body].R @ np.array([0.0, 1.0, 0.0]))
            T = transformation(lam)
            Mw, Kw = T.T @ Me @ T, T.T @ Ke @ T
            idx = np.r_[self.node_index[a]:self.node_index[a] + 6, self.node_index[b]:self.node_index[b] + 6]
            ix = np.ix_(idx, idx)
            M[ix] += Mw
            K[ix] += Kw
            C[ix] += alpha * Mw + beta * Kw
            share("K", f"beam {link_name}", ix, Kw)
            share("M", f"beam {link_name}", ix, Mw)
        for node, mass, com, inertia, label in self._masses:
            R = mo[self.nodes[node][0]].R
            i = self.node_index[node]
            Mn = rigid_body_mass(mass, R @ com, R @ inertia @ R.T)
            M[i:i + 6, i:i + 6] += Mn
            share("M", f"mass {label}", (slice(i, i + 6), slice(i, i + 6)), Mn)
        for j, (kb, cb) in zip(self.joints, self._bearing):
            self._add_joint(j, kb, cb, mo, pos, M, C, K, share)
        acc = np.zeros(N) if v is None else self.rigid_accelerations(q, v, vdot)
        load = elastic_load(M, self.gravity_field(), acc)
        tip = np.zeros((6, N))
        iT = self.node_index[self.structure.torch_node]
        r_tip = self.dyn.arm.pose(ctx).translation() - pos[self.structure.torch_node]
        tip[:, iT:iT + 6] = _offset(r_tip)
        return StructureMatrices(M, C, K, load, tip)

    def _add_joint(self, j: Joint, kb: np.ndarray, cb: np.ndarray, mo, pos, M, C, K, share) -> None:
        N = self.N
        e = mo[j.axis.body].R @ np.asarray(j.axis.direction, float)
        # relative displacement (child side - parent side) of the pin, 6 x N
        Lmap = np.zeros((6, N))
        ic = self.node_index[j.child]
        Lmap[:, ic:ic + 6] += np.eye(6)
        if j.parent is not None:
            ip = self.node_index[j.parent]
            if j.parent_point is None:
                r = pos[j.child] - pos[j.parent]
            else:
                b = j.parent_point.body
                r = mo[b].p + mo[b].R @ np.asarray(j.parent_point.point, float) - pos[j.parent]
            Lmap[:, ip:ip + 6] -= _offset(r)
        # bearing frame: z along the pin axis
        frame = element_frame(np.zeros(3), e, np.array([1.0, 0.0, 0.0]))   # rows: e, y, z
        Rb = np.vstack([frame[1], frame[2], frame[0]])                       # z = axis
        B = np.zeros((6, 6)); B[:3, :3] = Rb; B[3:, 3:] = Rb
        D = B @ Lmap
        Kj = D.T @ kb @ D
        K += Kj
        C += D.T @ cb @ D
        everything = (slice(None), slice(None))
        share("K", f"bearing {j.name}", everything, Kj)
        if j.drive is not None:
            d = j.drive
            im = self.motor_index[d.motor]
            l = np.zeros(N)
            l[im] = 1.0 / d.gear_ratio
            l -= e @ Lmap[3:, :]          # theta_R: elastic twist of the joint about its axis
            Kr = d.reducer_stiffness * np.outer(l, l)
            K += Kr
            C += d.reducer_damping * np.outer(l, l)
            M[im, im] += d.rotor_inertia
            K[im, im] += d.servo_stiffness
            C[im, im] += d.motor_damping
            share("K", f"reducer {d.motor + 1}", everything, Kr)
            share("K", f"servo {d.motor + 1}", (im, im), d.servo_stiffness)
            share("M", f"rotor {d.motor + 1}", (im, im), d.rotor_inertia)

"""The passive parallelogram links of the welding robot and the drive coupling they create.

Paper Sec 2: two partial parallelograms.  Left: the left crank (pivot on the shoulder axis, motor 3)
stays parallel to the rotating arm's rear part and the pull rod stays parallel to the rear arm
(L_crank = L_rotating_rear = 0.2 m, L_pull = L_rear = 0.6 m).  Right: the right crank (pivot on the
waist, L_aux behind the shoulder, motor 2) stays parallel to the rear arm and the auxiliary rod keeps
the waist's orientation (L_right = L_rear / 2 = 0.3 m, joining the rear arm's midpoint).

Each passive body moves rigidly with the rotation of one body of the open chain and with one pin
carried by another body, so its pose, twist and acceleration are exact functions of (q, v, vdot):
no loop-closure solve and no lumping.  Its inertia enters the joint torques through its own
Jacobian (Newton-Euler wrench mapped by J^T), i.e. by virtual work.

Drive map: the motor angles phi (link side) follow phi = G q + const.  Motor 2 turns the right crank,
which is parallel to the rear arm: phi_2 = q_2.  Motor 3 turns the left crank, parallel to the
rotating arm: phi_3 = q_2 + q_3.  The other motors act on their joint directly.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable

from weld_robot.robot.params import RobotParams
from weld_robot.robot.sdf import RigidInertia, link_inertia, zero_config_points


@dc.dataclass
class PassiveBody:
    """A link whose motion follows the open chain.

    Its frame is parallel to the world at zero configuration, with its origin on ``anchor``: the
    point ``anchor_point`` (m) fixed in body ``anchor_body`` (a plant body or an earlier passive one).
    It turns with ``orientation_body``.  ``far_pin`` is the other pin in its own frame (m).
    """
    name: str
    orientation_body: str
    anchor_body: str
    anchor_point: np.ndarray
    far_pin: np.ndarray
    inertia: RigidInertia


@dc.dataclass
class BodyMotion:
    """World-frame kinematics of a passive body at one state (units m, rad, s)."""
    R: np.ndarray        # (3, 3) rotation R_WB
    p: np.ndarray        # (3,) origin
    J_w: np.ndarray      # (3, n) angular-velocity Jacobian
    J_v: np.ndarray      # (3, n) origin-velocity Jacobian
    b_w: np.ndarray      # (3,) angular bias acceleration (qddot = 0)
    b_v: np.ndarray      # (3,) origin bias acceleration


def _skew(r: np.ndarray) -> np.ndarray:
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def point_kinematics(m: BodyMotion, r_B: np.ndarray, v: np.ndarray, vdot: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World position, acceleration and the body's angular acceleration at point r_B (body frame)."""
    p, J, b = _shift(m, r_B, v)
    return p, J @ vdot + b, m.J_w @ vdot + m.b_w


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors (np.cross's arithmetic without its per-call overhead)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _shift(m: BodyMotion, r_B: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity Jacobian and bias acceleration of the point r_B (body frame) of m."""
    r = m.R @ r_B
    w = m.J_w @ v
    return m.p + r, m.J_v - _skew(r) @ m.J_w, m.b_v - _skew(r) @ m.b_w + _cross(w, _cross(w, r))


def passive_bodies(p: RobotParams) -> list[PassiveBody]:
    """The four passive links, in an order where every anchor comes first."""
    L, d = p.links, p.geometry.side_offset
    x, y, z = np.eye(3)
    S = zero_config_points(p)["S"]
    lc, pr, rc, ar = L.left_crank, L.pull_rod, L.right_crank, L.auxiliary_rod
    return [
        PassiveBody("left_crank", "rotating_arm", "waist", S + d * y, lc.length * z,
                    link_inertia(lc, z)),
        PassiveBody("pull_rod", "rear_arm", "left_crank", lc.length * z, pr.length * x,
                    link_inertia(pr, x)),
        PassiveBody("right_crank", "rear_arm", "waist", S - ar.length * x - d * y, rc.length * x,
                    link_inertia(rc, x)),
        PassiveBody("auxiliary_rod", "waist", "right_crank", rc.length * x, ar.length * x,
                    link_inertia(ar, x)),
    ]


def drive_map(n: int = 6) -> np.ndarray:
    """G (n, n) of the welding robot: link-side drive angles phi = G q (+ const); see the
    module docstring."""
    G = np.eye(n)
    G[2, 1] = 1.0
    return G


class Parallelogram:
    """Poses of the passive links and their contribution to kinematics and joint torques.

    Every query takes a context of ``plant`` whose state (q, v) the caller has set.

    Args:
        bodies: the passive links (:func:`passive_bodies` for the welding robot), in an order
            where every anchor comes first.
        plant: the finalised open-chain plant carrying the bodies they are attached to.
    """

    def __init__(self, bodies: list[PassiveBody], plant: MultibodyPlant) -> None:
        self.bodies = list(bodies)
        self.plant = plant
        self.n = plant.num_velocities()
        self.gravity = plant.gravity_field().gravity_vector()
        self._W = plant.world_frame()
        # A plant body's frame at zero configuration is parallel to W, origin at its joint; the
        # passive body's anchor point is given in world coordinates at zero configuration for plant
        # anchors, so convert it to the plant body's frame once here.
        ctx0 = plant.CreateDefaultContext()
        self._p_B = {b.name: plant.GetBodyByName(b.anchor_body).EvalPoseInWorld(ctx0).inverse()
                     .multiply(b.anchor_point) for b in self.bodies if plant.HasBodyNamed(b.anchor_body)}

    def plant_motion(self, context, body: str) -> BodyMotion:
        """Kinematics of a body of the open chain (origin of its frame) at the context's state."""
        X, J, bias = self._plant_point(context, body, np.zeros(3))
        return BodyMotion(X.rotation().matrix(), X.translation(), J[:3], J[3:],
                          bias.rotational(), bias.translational())

    def _plant_point(self, context, body: str, p_B: np.ndarray) -> tuple:
        frame = self.plant.GetBodyByName(body).body_frame()
        J = self.plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, frame,
                                                   p_B, self._W, self._W)
        bias = self.plant.CalcBiasSpatialAcceleration(context, JacobianWrtVariable.kV, frame,
                                                      p_B, self._W, self._W)
        X = frame.CalcPoseInWorld(context)
        return X, J, bias

    def motions(self, context) -> dict[str, BodyMotion]:
        """Kinematics of every passive body at the context's state (q, v)."""
        v = self.plant.GetVelocities(context)
        out: dict[str, BodyMotion] = {}
        for b in self.bodies:
            X_o, J_o, bias_o = self._plant_point(context, b.orientation_body, np.zeros(3))
            if b.anchor_body in out:
                p, J_v, b_v = _shift(out[b.anchor_body], b.anchor_point, v)
            else:
                p_B = self._p_B[b.name]
                X_a, J_a, bias_a = self._plant_point(context, b.anchor_body, p_B)
                p, J_v, b_v = X_a.multiply(p_B), J_a[3:], bias_a.translational()
            out[b.name] = BodyMotion(X_o.rotation().matrix(), p, J_o[:3], J_v,
                                     bias_o.rotational(), b_v)
        return out

    def pin_positions(self, context) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """World positions (m) of each passive body's two pins at the context's q."""
        m = self.motions(context)
        return {b.name: (m[b.name].p, m[b.name].p + m[b.name].R @ b.far_pin) for b in self.bodies}

    def torques(self, context, vdot: np.ndarray, gravity: bool = True) -> np.ndarray:
        """Generalised joint torques (n,) N m that the passive links demand at the context's
        (q, v) and the accelerations ``vdot`` (n,)."""
        tau = np.zeros(self.n)
        g = self.gravity if gravity else np.zeros(3)
        v = self.plant.GetVelocities(context)
        for b, m in zip(self.bodies, self.motions(context).values()):
            _, J_c, b_c = _shift(m, b.inertia.com, v)
            I_W = m.R @ b.inertia.inertia @ m.R.T
            w = m.J_w @ v
            alpha = m.J_w @ vdot + m.b_w
            a_c = J_c @ vdot + b_c
            force = b.inertia.mass * (a_c - g)
            moment = I_W @ alpha + _cross(w, I_W @ w)
            tau += J_c.T @ force + m.J_w.T @ moment
        return tau

    def kinetic_energy(self, context) -> float:
        """Kinetic energy (J) of the passive links at the context's state."""
        v = self.plant.GetVelocities(context)
        e = 0.0
        for b, m in zip(self.bodies, self.motions(context).values()):
            _, J_c, _ = _shift(m, b.inertia.com, v)
            w = m.J_w @ v
            vc = J_c @ v
            e += 0.5 * b.inertia.mass * vc @ vc + 0.5 * w @ (m.R @ b.inertia.inertia @ m.R.T) @ w
        return e

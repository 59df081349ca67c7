"""Rigid-body inverse dynamics of the welding robot with its drives (paper Sec 2.3, Eq 15-16).

Joint torques for (q, qdot, qddot) come from three exact parts:

* the MultibodyPlant of the open chain (models/weld_robot.sdf), whose mass matrix carries each
  drive's reflected rotor inertia I_m i^2 on its own joint (``drake:rotor_inertia``,
  ``drake:gear_ratio``), with gravity |g| = 9.8062 m/s^2;
* the passive parallelogram links (:mod:`weld_robot.parallelogram`), by virtual work;
* the drives: motor 3 turns with q2 + q3 (phi = G q), so the rotor inertia matrix is G^T D G
  (D = diag(I_m i^2)); the plant holds diag(D) and the rest, G^T D G - diag(D), is added here; the
  motor damping C_m acts on the motor shaft (speed i phi_dot) and gives G^T diag(C_m i^2) G qdot.

Reported torques:

* ``joint``: generalised joint torques (n,), N m, of the whole system, drives included;
* ``link``: the torque each reducer delivers to its crank or link, G^-T (joint - drive terms);
* ``motor``: the motor's electromagnetic torque, G^-T joint / i (what Eq 58's tau_max limits);
* ``power``: mechanical power of each motor, tau_motor * i * phi_dot (W); sum(power) = joint . qdot.

Neglected, as in the paper: the rotors' gyroscopic coupling with the links that carry them,
friction, and the reducers' damping C_H (it acts on the elastic twist, see the flexible model).
"""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path

import numpy as np
from pydrake.multibody.tree import BodyIndex, MultibodyForces

from weld_robot.kinematics import Arm
from weld_robot.params import RobotParams, load_params
from weld_robot.parallelogram import Parallelogram, drive_map
from weld_robot.robot_model import DEFAULT_SDF, TORCH_FRAME


@dc.dataclass
class DriveTorques:
    """Torques at one sample or along a trajectory; arrays (..., 6): N m, W."""
    joint: np.ndarray
    link: np.ndarray
    motor: np.ndarray
    power: np.ndarray


class RobotDynamics:
    """Kinematics and inverse dynamics of the welding robot with drives and parallelograms.

    Args:
        params: robot parameters (models/params.yaml).
        model_file: the open-chain SDF (default models/weld_robot.sdf).
        frame: the end-effector frame name.
    """

    def __init__(self, params: RobotParams | None = None, model_file: str | Path = DEFAULT_SDF,
                 frame: str = TORCH_FRAME) -> None:
        self.params = load_params() if params is None else params
        self.arm = Arm(model_file, frame, gravity=self.params.gravity)
        self.plant, self.context = self.arm.plant, self.arm.context
        self.n = self.arm.n
        self.parallelogram = Parallelogram(self.params, self.plant, self.context)
        self.G = drive_map(self.n)
        self.G_inv_T = np.linalg.inv(self.G).T
        self.ratio = self.params.gear_ratios
        D = self.params.rotor_inertias * self.ratio**2
        self.rotor_inertia = self.G.T @ np.diag(D) @ self.G            # (n, n) kg m^2
        self.rotor_correction = self.rotor_inertia - np.diag(D)         # the part the plant lacks
        self.damping = self.G.T @ np.diag(self.params.motor_dampings * self.ratio**2) @ self.G
        self._forces = MultibodyForces(self.plant)

    def points(self, q: np.ndarray) -> dict[str, np.ndarray]:
        """World positions (m) of the robot's named pins at q (see models/README.md's sketch):
        shoulder S, rear-arm midpoint M, elbow E, pull-rod pin F, wrist joints W4-W6, torch tip,
        and the passive links' pins O_L, G, F_L (left) and P_R, N, M_R (right)."""
        L = self.params.links
        self.arm.set_state(q)
        X = {n: self.plant.GetBodyByName(n).EvalPoseInWorld(self.context)
             for n in ("rear_arm", "rotating_arm", "forearm", "wrist", "flange")}
        pins = self.parallelogram.pin_positions()
        return {
            "S": X["rear_arm"].translation(),
            "M": X["rear_arm"].multiply([L.right_crank.length, 0.0, 0.0]),
            "E": X["rotating_arm"].translation(),
            "F": X["rotating_arm"].multiply([0.0, 0.0, L.rotating_arm_rear.length]),
            "W4": X["forearm"].translation(),
            "W5": X["wrist"].translation(),
            "W6": X["flange"].translation(),
            "tip": self.arm.frame.CalcPoseInWorld(self.context).translation(),
            "O_L": pins["left_crank"][0], "G": pins["left_crank"][1], "F_L": pins["pull_rod"][1],
            "P_R": pins["right_crank"][0], "N": pins["right_crank"][1], "M_R": pins["auxiliary_rod"][1],
        }

    def body_motions(self, q: np.ndarray, v: np.ndarray) -> dict:
        """BodyMotion (rotation, origin, Jacobians, biases) of every body, open chain and passive,
        at (q, v); frames as in models/weld_robot.sdf and :mod:`weld_robot.parallelogram`."""
        self.arm.set_state(q, v)
        out = {self.plant.get_body(BodyIndex(i)).name(): None for i in range(1, self.plant.num_bodies())}
        for name in out:
            out[name] = self.parallelogram.plant_motion(name)
        out.update(self.parallelogram.motions())
        return out

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Full mass matrix (n, n) kg m^2: plant, passive links and rotors, at q."""
        self.arm.set_state(q)
        M = self.plant.CalcMassMatrix(self.context) + self.rotor_correction
        eye = np.eye(self.n)
        M += np.column_stack([self.parallelogram.torques(eye[i], gravity=False)
                              for i in range(self.n)])
        return M

    def kinetic_energy(self, q: np.ndarray, v: np.ndarray) -> float:
        """Kinetic energy (J) of links, passive links and rotors, computed body by body."""
        self.arm.set_state(q, v)
        e = 0.0
        for i in range(1, self.plant.num_bodies()):  # body 0 is the world
            body = self.plant.get_body(BodyIndex(i))
            V = body.EvalSpatialVelocityInWorld(self.context)
            M = body.CalcSpatialInertiaInBodyFrame(self.context)
            R = body.EvalPoseInWorld(self.context).rotation()
            M_W = M.ReExpress(R)
            # kinetic energy about the body origin: 0.5 V^T M V with M about Bo expressed in W
            e += 0.5 * V.dot(M_W * V)
        phi_dot = self.ratio * (self.G @ v)
        e += 0.5 * float(np.sum(self.params.rotor_inertias * phi_dot**2))
        return e + self.parallelogram.kinetic_energy()

    def joint_torques(self, q: np.ndarray, v: np.ndarray, vdot: np.ndarray,
                      gravity: bool = True, damping: bool = True) -> np.ndarray:
        """Generalised joint torques (n,) N m for one state: links, passive links and drives."""
        self.arm.set_state(q, v)
        self._forces.SetZero()
        if gravity:
            self.plant.CalcForceElementsContribution(self.context, self._forces)
        tau = self.plant.CalcInverseDynamics(self.context, vdot, self._forces)
        tau = tau + self.parallelogram.torques(vdot, gravity=gravity) + self.rotor_correction @ vdot
        if damping:
            tau = tau + self.damping @ v
        return tau

    def drive_torques(self, q: np.ndarray, v: np.ndarray, vdot: np.ndarray) -> DriveTorques:
        """Joint, link-side and motor-side torques and motor power along samples.

        Args:
            q, v, vdot: arrays (n,) or (N, n) in rad, rad/s, rad/s^2.
        """
        q, v, vdot = (np.atleast_2d(np.asarray(a, float)) for a in (q, v, vdot))
        joint = np.array([self.joint_torques(*s) for s in zip(q, v, vdot)])
        drive_terms = vdot @ self.rotor_inertia.T + v @ self.damping.T
        link = (joint - drive_terms) @ self.G_inv_T.T
        motor = (joint @ self.G_inv_T.T) / self.ratio
        power = motor * self.ratio * (v @ self.G.T)
        squeeze = (lambda a: a[0]) if q.shape[0] == 1 and np.ndim(q) == 2 else (lambda a: a)
        return DriveTorques(*(squeeze(a) for a in (joint, link, motor, power)))


def default_dynamics() -> RobotDynamics:
    """The welding robot as described by models/params.yaml and models/weld_robot.sdf."""
    return RobotDynamics(load_params())

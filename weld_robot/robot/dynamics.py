"""Rigid-body inverse dynamics of a serial arm with drives and passive links (paper Sec 2.3, Eq 15-16).

Joint torques for (q, qdot, qddot) come from three exact parts:

* the MultibodyPlant of the open chain, whose mass matrix carries, where the model file says so,
  each drive's reflected rotor inertia I_m i^2 on its own joint (``drake:rotor_inertia``,
  ``drake:gear_ratio``);
* passive links that follow the open chain (the welding robot's parallelograms,
  :mod:`weld_robot.robot.parallelogram`), by virtual work;
* the drives: motor k turns the link-side angle phi_k = (G q)_k through its gear ratio i_k, so the
  rotor inertia matrix is G^T D G (D = diag(I_m i^2)); what the plant does not hold is added here,
  and the motor damping C_m on the motor shaft (speed i phi_dot) gives G^T diag(C_m i^2) G qdot.

Reported torques (:func:`motor_torque`, :func:`motor_power` are the one mapping to the motors):

* ``joint``: generalised joint torques (n,), N m, of the whole system, drives included;
* ``link``: the torque each reducer delivers to its crank or link, G^-T (joint - drive terms);
* ``motor``: the motor's electromagnetic torque, G^-T joint / i (what Eq 58's tau_max limits);
* ``power``: mechanical power of each motor, tau_motor * i * phi_dot (W); sum(power) = joint . qdot.

Neglected, as in the paper: the rotors' gyroscopic coupling with the links that carry them,
friction, and the reducers' damping C_H (it acts on the elastic twist, see the flexible model).

Every query takes a plant context whose state the caller set (:meth:`RobotDynamics.context`).
"""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path

import numpy as np
from pydrake.multibody.tree import BodyIndex, MultibodyForces

from weld_robot.robot.kinematics import Arm
from weld_robot.robot.parallelogram import Parallelogram, PassiveBody, drive_map, passive_bodies
from weld_robot.robot.params import RobotParams, load_params
from weld_robot.robot.sdf import DEFAULT_SDF, TORCH_FRAME
from weld_robot.robot.tool import Tool


@dc.dataclass(frozen=True)
class Drives:
    """The arm's drives: motor k turns phi_k = (G q)_k through gear ratio i_k; arrays (n,)."""
    gear_ratio: np.ndarray      # -, i
    rotor_inertia: np.ndarray   # kg m^2, I_m (motor side)
    motor_damping: np.ndarray   # N m s/rad, C_m (motor shaft)
    G: np.ndarray               # (n, n) drive map, phi = G q


@dc.dataclass
class DriveTorques:
    """Torques at one sample or along a trajectory; arrays (..., n): N m, W."""
    joint: np.ndarray
    link: np.ndarray
    motor: np.ndarray
    power: np.ndarray


def motor_torque(joint: np.ndarray, G_inv_T: np.ndarray, ratio: np.ndarray) -> np.ndarray:
    """Motor-side torques (..., n) N m from generalised joint torques (..., n): G^-T tau / i."""
    return (joint @ G_inv_T.T) / ratio


def motor_speed(v: np.ndarray, G: np.ndarray, ratio: np.ndarray) -> np.ndarray:
    """Motor speeds (..., n) rad/s from joint rates (..., n): i (G qdot)."""
    return ratio * (v @ G.T)


def motor_power(tau_motor: np.ndarray, omega_motor: np.ndarray) -> np.ndarray:
    """Mechanical power of each motor (..., n) W."""
    return tau_motor * omega_motor


class RobotDynamics:
    """Kinematics and inverse dynamics of an arm with drives and (optionally) passive links.

    Args:
        model_file: SDF/URDF of the open chain.  frame: the end-effector (torch) frame.
        gravity: |g| m/s^2 (None: Drake's default).  drives: gear ratios, rotor inertias,
        motor dampings and drive map.  passive: links that follow the open chain.
        params: the welding robot's parameters, when this is the welding robot (else None).
        tool: the payload and TCP on ``frame`` (weld_robot.robot.tool; the torch frame is then the
        TCP).  package_paths: folders of ROS packages for the model's ``package://`` URIs.
    """

    def __init__(self, model_file: str | Path, frame: str, gravity: float | None, drives: Drives,
                 passive: list[PassiveBody] = (), params: RobotParams | None = None,
                 tool: Tool | None = None, package_paths=()) -> None:
        self.params, self.tool, self.package_paths = params, tool, tuple(package_paths)
        self.model_file, self.frame_name, self.gravity = Path(model_file), frame, gravity
        self.arm = Arm(model_file, frame, gravity=gravity, tool=tool, package_paths=self.package_paths)
        self.plant = self.arm.plant
        self.n = n = self.arm.n
        for name in ("gear_ratio", "rotor_inertia", "motor_damping"):
            if np.shape(getattr(drives, name)) != (n,):
                raise ValueError(f"drives.{name} has shape {np.shape(getattr(drives, name))}; ({n},) expected")
        self.drives = drives
        self.parallelogram = Parallelogram(list(passive), self.plant)
        self.G = np.asarray(drives.G, float)
        self.G_inv_T = np.linalg.inv(self.G).T
        self.ratio = np.asarray(drives.gear_ratio, float)
        D = np.asarray(drives.rotor_inertia, float) * self.ratio**2
        self.rotor_inertia = self.G.T @ np.diag(D) @ self.G              # (n, n) kg m^2
        self.rotor_correction = self.rotor_inertia - np.diag(_plant_rotor_inertia(self.plant))
        self.damping = self.G.T @ np.diag(np.asarray(drives.motor_damping) * self.ratio**2) @ self.G
        self._forces = MultibodyForces(self.plant)

    def context(self, q: np.ndarray, v: np.ndarray | None = None):
        """A new plant context at (q, v)."""
        return self.arm.context(q, v)

    def set_state(self, context, q: np.ndarray, v: np.ndarray | None = None) -> None:
        self.arm.set_state(context, q, v)

    def body_motions(self, context) -> dict:
        """BodyMotion (rotation, origin, Jacobians, biases) of every body, open chain and passive,
        at the context's (q, v)."""
        out = {}
        for i in range(1, self.plant.num_bodies()):      # body 0 is the world
            name = self.plant.get_body(BodyIndex(i)).name()
            out[name] = self.parallelogram.plant_motion(context, name)
        out.update(self.parallelogram.motions(context))
        return out

    def mass_matrix(self, context) -> np.ndarray:
        """Full mass matrix (n, n) kg m^2: plant, passive links and rotors, at the context's q."""
        M = self.plant.CalcMassMatrix(context) + self.rotor_correction
        # the passive links' torques are affine in vdot: their columns are M_passive e_i
        bias = self.parallelogram.torques(context, np.zeros(self.n), gravity=False)
        eye = np.eye(self.n)
        M += np.column_stack([self.parallelogram.torques(context, eye[i], gravity=False) - bias
                              for i in range(self.n)])
        return M

    def kinetic_energy(self, context) -> float:
        """Kinetic energy (J) of links, passive links and rotors, computed body by body."""
        e = 0.0
        for i in range(1, self.plant.num_bodies()):
            body = self.plant.get_body(BodyIndex(i))
            V = body.EvalSpatialVelocityInWorld(context)
            M = body.CalcSpatialInertiaInBodyFrame(context)
            R = body.EvalPoseInWorld(context).rotation()
            # kinetic energy about the body origin: 0.5 V^T M V with M about Bo expressed in W
            e += 0.5 * V.dot(M.ReExpress(R) * V)
        phi_dot = self.ratio * (self.G @ self.plant.GetVelocities(context))
        e += 0.5 * float(np.sum(np.asarray(self.drives.rotor_inertia) * phi_dot**2))
        return e + self.parallelogram.kinetic_energy(context)

    def joint_torques(self, context, vdot: np.ndarray, gravity: bool = True,
                      damping: bool = True) -> np.ndarray:
        """Generalised joint torques (n,) N m at the context's (q, v) and ``vdot``: links,
        passive links and drives."""
        self._forces.SetZero()
        if gravity:
            self.plant.CalcForceElementsContribution(context, self._forces)
        tau = self.plant.CalcInverseDynamics(context, vdot, self._forces)
        tau = tau + self.parallelogram.torques(context, vdot, gravity=gravity) + self.rotor_correction @ vdot
        if damping:
            tau = tau + self.damping @ self.plant.GetVelocities(context)
        return tau

    def drive_torques(self, q: np.ndarray, v: np.ndarray, vdot: np.ndarray) -> DriveTorques:
        """Joint, link-side and motor-side torques and motor power along samples.

        Args:
            q, v, vdot: arrays (n,) or (N, n) in rad, rad/s, rad/s^2.
        """
        single = np.ndim(q) == 1
        q, v, vdot = (np.atleast_2d(np.asarray(a, float)) for a in (q, v, vdot))
        ctx = self.plant.CreateDefaultContext()
        joint = []
        for qk, vk, ak in zip(q, v, vdot):
            self.set_state(ctx, qk, vk)
            joint.append(self.joint_torques(ctx, ak))
        joint = np.array(joint)
        drive_terms = vdot @ self.rotor_inertia.T + v @ self.damping.T
        link = (joint - drive_terms) @ self.G_inv_T.T
        motor = motor_torque(joint, self.G_inv_T, self.ratio)
        power = motor_power(motor, motor_speed(v, self.G, self.ratio))
        squeeze = (lambda a: a[0]) if single else (lambda a: a)
        return DriveTorques(*(squeeze(a) for a in (joint, link, motor, power)))


def _plant_rotor_inertia(plant) -> np.ndarray:
    """Reflected rotor inertia I_m i^2 (n,) the plant holds on each joint (0 where unactuated)."""
    out = np.zeros(plant.num_velocities())
    for a in plant.GetJointActuatorIndices():
        act = plant.get_joint_actuator(a)
        out[act.joint().velocity_start()] = act.default_rotor_inertia() * act.default_gear_ratio()**2
    return out


def weld_robot_dynamics(params: RobotParams | None = None, model_file: str | Path = DEFAULT_SDF,
                        frame: str = TORCH_FRAME, tool: Tool | None = None) -> RobotDynamics:
    """The welding robot of ``params`` (default models/params.yaml): its SDF, Table 2's drives,
    the parallelograms' passive links and the drive map of motor 3 (q2 + q3); ``tool``: a payload
    and TCP beyond the lumped torch the parameters hold (geometry.torch_mass)."""
    p = load_params() if params is None else params
    drives = Drives(gear_ratio=p.gear_ratios, rotor_inertia=p.rotor_inertias,
                    motor_damping=p.motor_dampings, G=drive_map(len(p.drives)))
    return RobotDynamics(model_file, frame, p.gravity, drives, passive_bodies(p), params=p, tool=tool)


DRIVE_FIELDS = ("gear_ratio", "rotor_inertia", "motor_damping", "servo_stiffness", "reducer_stiffness",
                "reducer_damping")


def joint_drive(joint: str, defaults=None, drives=()) -> dict[str, float]:
    """The drive values of ``joint`` (DRIVE_FIELDS -> value, NaN where unknown): the entry of
    ``drives`` (objects with ``joint`` and DRIVE_FIELDS, NaN for a field not given) naming it, then
    ``defaults`` (an object with DRIVE_FIELDS) for the rest."""
    entry = next((d for d in drives or () if d.joint == joint), None)
    out = {}
    for f in DRIVE_FIELDS:
        v = float("nan") if entry is None else float(getattr(entry, f))
        if np.isnan(v) and defaults is not None:
            v = float(getattr(defaults, f, float("nan")))
        out[f] = v
    return out


def arm_dynamics(model_file: str | Path, frame: str, gravity: float, defaults=None, drives=(),
                 tool: Tool | None = None, package_paths=()) -> RobotDynamics:
    """Any serial arm: one drive per joint (G = I).  A drive's gear ratio, rotor inertia and motor
    damping come from the joint's entry of ``drives`` (weld_robot.scenario's ``drives:``), else
    from the model file (``drake:gear_ratio``, ``drake:rotor_inertia``, where it gives a rotor
    inertia), else from ``defaults`` (weld_robot.scenario's ``drive_defaults``); the motor damping
    is 0 where none gives it.

    Raises:
        ValueError: a joint without rotor data anywhere; an entry of ``drives`` naming no joint.
    """
    arm = Arm(model_file, frame, gravity=gravity, tool=tool, package_paths=package_paths)
    n = arm.n
    ratio, rotor, damping = np.zeros(n), np.zeros(n), np.zeros(n)
    plant = arm.plant
    names = [plant.get_joint_actuator(a).joint().name() for a in plant.GetJointActuatorIndices()]
    for k, d in enumerate(drives or ()):
        if d.joint not in names:
            raise ValueError(f"drives[{k}].joint = {d.joint!r} is not an actuated joint of {model_file} "
                             f"(joints: {', '.join(names)})")
    for a in plant.GetJointActuatorIndices():
        act = plant.get_joint_actuator(a)
        k = act.joint().velocity_start()
        given = joint_drive(act.joint().name(), None, drives)
        fallback = joint_drive(act.joint().name(), defaults)
        if act.default_rotor_inertia() > 0:
            fallback["gear_ratio"], fallback["rotor_inertia"] = act.default_gear_ratio(), act.default_rotor_inertia()
        value = {f: given[f] if not np.isnan(given[f]) else fallback[f] for f in DRIVE_FIELDS}
        if np.isnan(value["gear_ratio"]) or np.isnan(value["rotor_inertia"]):
            raise ValueError(f"joint {act.joint().name()} of {model_file} has no rotor inertia or gear "
                             "ratio in the model, in drives or in drive_defaults")
        ratio[k], rotor[k] = value["gear_ratio"], value["rotor_inertia"]
        damping[k] = 0.0 if np.isnan(value["motor_damping"]) else value["motor_damping"]
    return RobotDynamics(model_file, frame, gravity, Drives(ratio, rotor, damping, np.eye(n)),
                         tool=tool, package_paths=package_paths)

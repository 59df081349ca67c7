"""Kinematics of any serial arm given as an SDF/URDF file and an end-effector frame name.

Twists, Jacobians and accelerations follow Drake's order: rotational part first,
``[w_x, w_y, w_z, v_x, v_y, v_z]``, expressed in the world frame W, for the end-effector frame's
origin.  Nothing here knows about the welding robot.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.tree import JacobianWrtVariable

from weld_robot.robot.loading import add_visual_model, load_arm_plant, model_parser, package_xml_of  # noqa: F401
from weld_robot.robot.tool import Tool, add_tool  # noqa: F401


class IKError(ValueError):
    """The requested pose is unreachable, or reachable only outside the joint limits."""


def joint_names(plant: MultibodyPlant) -> tuple[str, ...]:
    """The names of the plant's 1-DOF joints as the model file gives them, in the order of the
    positions q."""
    joints = [plant.get_joint(j) for j in plant.GetJointIndices()]
    named = sorted((j.position_start(), j.name()) for j in joints if j.num_positions() == 1)
    return tuple(name for _, name in named)


class Arm:
    """Kinematics of a serial arm: forward kinematics, Jacobians, bias terms and IK.

    Every query takes a plant context explicitly (Drake's convention); :meth:`context` makes one
    at a given state.  Nothing is stored between calls.

    Args:
        model_file: SDF or URDF file of a serial arm (a free root body is welded to the world).
        frame: name of the end-effector frame in that file.
        gravity: |g| in m/s^2, or None for Drake's default.
        tool: the payload and TCP on that frame (weld_robot.robot.tool), or None: then
            :attr:`frame` (the torch frame every query follows) is the TCP, and
            :attr:`model_frame` the model's own frame.
        package_paths: folders of ROS packages for ``package://`` URIs (weld_robot.robot.loading).
    """

    def __init__(self, model_file: str | Path, frame: str, gravity: float | None = None,
                 tool: Tool | None = None, package_paths=()) -> None:
        self.model_file, self.frame_name, self.gravity = Path(model_file), frame, gravity
        self.tool, self.package_paths = tool, tuple(package_paths)
        self.plant = load_arm_plant(model_file, gravity=gravity, frame=frame, tool=tool,
                                    package_paths=self.package_paths)
        self.model_frame = self.plant.GetFrameByName(frame)
        self.frame = self.plant.GetFrameByName(add_tool_frame_name(tool, frame))
        self.n = self.plant.num_positions()
        if self.plant.num_velocities() != self.n:
            raise ValueError(f"{model_file} has {self.n} positions but "
                             f"{self.plant.num_velocities()} velocities; a serial arm of revolute "
                             "or prismatic joints is expected")
        self.q_lower = self.plant.GetPositionLowerLimits()
        self.q_upper = self.plant.GetPositionUpperLimits()
        self._W = self.plant.world_frame()
        self.joint_names = joint_names(self.plant)

    # -- state ---------------------------------------------------------------------------------
    def set_state(self, context, q: np.ndarray, v: np.ndarray | None = None) -> None:
        """Set (q, v) rad, rad/s (v = 0 when None) in a context of :attr:`plant`."""
        q = np.asarray(q, float)
        if q.shape != (self.n,):
            raise ValueError(f"q has shape {q.shape}; ({self.n},) expected")
        self.plant.SetPositions(context, q)
        self.plant.SetVelocities(context, np.zeros(self.n) if v is None else np.asarray(v, float))

    def context(self, q: np.ndarray, v: np.ndarray | None = None):
        """A new plant context at (q, v)."""
        ctx = self.plant.CreateDefaultContext()
        self.set_state(ctx, q, v)
        return ctx

    # -- forward kinematics (at the context's state) ----------------------------------------------
    def pose(self, context) -> RigidTransform:
        """X_WE: the end-effector pose in the world."""
        return self.frame.CalcPoseInWorld(context)

    def euler(self, context) -> np.ndarray:
        """Euler angles (alpha, beta, gamma) of R_WE in rad: Drake's roll-pitch-yaw, i.e.
        R = Rz(gamma) Ry(beta) Rx(alpha) (the convention Fig 12 of the paper is read with)."""
        return RollPitchYaw(self.pose(context).rotation()).vector()

    def jacobian(self, context) -> np.ndarray:
        """Geometric Jacobian J (6, n): twist [w; v] of the end effector = J qdot."""
        return self.plant.CalcJacobianSpatialVelocity(
            context, JacobianWrtVariable.kV, self.frame, np.zeros(3), self._W, self._W)

    def bias(self, context) -> np.ndarray:
        """Jdot qdot (6,): spatial acceleration of the end effector when qddot = 0."""
        return self.plant.CalcBiasSpatialAcceleration(
            context, JacobianWrtVariable.kV, self.frame, np.zeros(3), self._W, self._W
        ).get_coeffs()

    def reach(self) -> tuple[np.ndarray, float]:
        """(the first joint's origin (3,) m, the arm's reach m): the sum of the distances between
        consecutive joint origins and from the last to the torch frame, at zero configuration."""
        ctx = self.plant.CreateDefaultContext()
        joints = sorted((self.plant.get_joint(self.plant.get_joint_actuator(a).joint().index())
                         for a in self.plant.GetJointActuatorIndices()), key=lambda j: j.velocity_start())
        points = [j.frame_on_child().CalcPoseInWorld(ctx).translation() for j in joints]
        points.append(self.frame.CalcPoseInWorld(ctx).translation())
        return points[0], float(sum(np.linalg.norm(b - a) for a, b in zip(points, points[1:])))

    def reach_note(self, p: np.ndarray) -> str:
        """How far ``p`` (m) lies beyond the arm's reach, with a hint at units when it is about a
        hundred or a thousand times too far (empty when within reach)."""
        base, reach = self.reach()
        d = float(np.linalg.norm(np.asarray(p, float) - base))
        if d <= reach:
            return ""
        note = f"; it is {d:.4g} m from the arm's base, {d - reach:.4g} m beyond its reach of {reach:.4g} m"
        if d > 30 * reach and d / 1000 <= reach:
            note += (f" ({d / reach:.0f} times too far: is it written in millimetres or centimetres? a scenario's "
                     "lengths are in metres)")
        return note

    # -- inverse kinematics ---------------------------------------------------------------------
    def ik(self, X_WE: RigidTransform, q_seed: np.ndarray, tol: float = 1e-10,
           max_iter: int = 100, check_limits: bool = True, context=None) -> np.ndarray:
        """Joint angles that put the end effector at ``X_WE``, on the solution branch reached from
        ``q_seed`` by damped Newton iterations (``context``: a scratch plant context to reuse).

        Raises:
            IKError: the pose is not reached (unreachable, or singular on the way), or is reached
                only with joints outside the position limits (named in the message).
        """
        ctx = self.plant.CreateDefaultContext() if context is None else context
        q = np.array(q_seed, float)
        for _ in range(max_iter):
            self.set_state(ctx, q)
            err = pose_error(X_WE, self.pose(ctx))
            if np.linalg.norm(err) < tol:
                break
            J = self.jacobian(ctx)
            lam = 1e-6 + 1e-2 * min(1.0, np.linalg.norm(err))  # damping grows far from the goal
            dq = J.T @ np.linalg.solve(J @ J.T + lam**2 * np.eye(6), err)
            step = np.linalg.norm(dq)
            q += dq * min(1.0, 0.5 / step) if step > 0 else 0.0
        else:
            p_err = np.linalg.norm(err[3:])
            raise IKError(f"pose at p = {np.round(X_WE.translation(), 4).tolist()} m is not reachable "
                          f"from seed {np.round(q_seed, 4).tolist()} rad (residual {p_err:.3g} m, "
                          f"{np.linalg.norm(err[:3]):.3g} rad after {max_iter} iterations)"
                          + self.reach_note(X_WE.translation()))
        if check_limits:
            bad = np.flatnonzero((q < self.q_lower - 1e-9) | (q > self.q_upper + 1e-9))
            if bad.size:
                details = ", ".join(f"joint {i + 1} = {q[i]:.4f} rad ({np.degrees(q[i]):.2f} deg) outside its limits "
                                    f"[{self.q_lower[i]:.4f}, {self.q_upper[i]:.4f}] rad" for i in bad)
                raise IKError(f"pose needs {details}")
        return q


def add_tool_frame_name(tool: Tool | None, frame: str) -> str:
    """The frame an Arm with ``tool`` on ``frame`` follows: the TCP's, or ``frame`` without a tool."""
    from weld_robot.robot.tool import TCP_FRAME
    return frame if tool is None else TCP_FRAME


def rotation_error(R_target: RotationMatrix | np.ndarray, R: RotationMatrix | np.ndarray) -> np.ndarray:
    """Rotation vector (rad, world frame) that turns R into R_target: log(R_target R^T)."""
    Rt = R_target.matrix() if isinstance(R_target, RotationMatrix) else np.asarray(R_target)
    Rc = R.matrix() if isinstance(R, RotationMatrix) else np.asarray(R)
    return rotation_log(Rt @ Rc.T)


def rotation_log(R: np.ndarray) -> np.ndarray:
    """Rotation vector k*phi of a rotation matrix (3, 3); robust near 0 and pi."""
    aa = AngleAxis(np.asarray(R))
    return aa.axis() * aa.angle()


def pose_error(X_target: RigidTransform, X: RigidTransform) -> np.ndarray:
    """[rotation error (rad); position error (m)] (6,), world frame, in the Jacobian's order."""
    return np.concatenate([rotation_error(X_target.rotation(), X.rotation()),
                           X_target.translation() - X.translation()])

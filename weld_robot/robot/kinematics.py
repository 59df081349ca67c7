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
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import FrameIndex, JacobianWrtVariable


class IKError(ValueError):
    """The requested pose is unreachable, or reachable only outside the joint limits."""


def package_xml_of(model_file: str | Path) -> Path | None:
    """The package.xml of the package ``model_file`` belongs to: the nearest one in its folder or
    a parent folder, or None."""
    for folder in Path(model_file).resolve().parents:
        if (folder / "package.xml").is_file():
            return folder / "package.xml"
    return None


def model_parser(plant: MultibodyPlant, model_file: str | Path) -> Parser:
    """A Parser for ``plant`` that resolves the model's ``package://`` URIs through Drake's
    PackageMap: the model's own package.xml (:func:`package_xml_of`) is added unless a package of
    its name is known already.  Every model loader here (the arm's plant, the animation's) uses it.

    Raises:
        ValueError: a package.xml without a <name>, or not XML.
    """
    import xml.etree.ElementTree as ET
    parser = Parser(plant)
    xml = package_xml_of(model_file)
    if xml is not None:
        try:
            name = (ET.parse(xml).getroot().findtext("name") or "").strip()
        except ET.ParseError as err:
            raise ValueError(f"{xml}: not a package.xml ({err}); it names the package of {model_file}") from None
        if not name:
            raise ValueError(f"{xml}: no <name>: the package of {model_file} cannot be resolved")
        if not parser.package_map().Contains(name):
            parser.package_map().AddPackageXml(str(xml))
    return parser


def _mesh_path(uri: str, folder: Path, parser: Parser) -> Path:
    """Where a model's mesh URI points: package://NAME/REST through the parser's PackageMap,
    file://PATH, or a path relative to the model's folder."""
    if uri.startswith("package://"):
        name, _, rest = uri[len("package://"):].partition("/")
        if not parser.package_map().Contains(name):
            return Path("/nonexistent") / uri
        return Path(parser.package_map().GetPath(name)) / rest
    if uri.startswith("file://"):
        return Path(uri[len("file://"):])
    return folder / uri


def add_visual_model(parser: Parser, model_file: str | Path, warn=None) -> list[str]:
    """Add ``model_file`` (URDF or SDF) with its geometry to ``parser``'s plant, dropping every
    visual whose mesh file cannot be found (each named in one warning line through ``warn``,
    default stderr) instead of failing: a plant without geometry (the dynamics) never reads
    them, and a replay can do without a missing mesh.  Mesh URIs are made absolute file:// URIs
    (the model is parsed from a string).  Returns the dropped URIs."""
    import sys
    import xml.etree.ElementTree as ET
    model_file = Path(model_file).resolve()
    tree = ET.parse(model_file)
    dropped = []
    for parent in tree.getroot().iter():
        for visual in [c for c in parent if c.tag == "visual"]:
            for mesh in visual.iter("mesh"):          # URDF <mesh filename=...>, SDF <mesh><uri>
                node = mesh.find("uri")
                uri = (mesh.get("filename") if node is None else node.text or "").strip()
                if not uri:
                    continue
                path = _mesh_path(uri, model_file.parent, parser)
                if not path.is_file():
                    dropped.append(uri)
                    parent.remove(visual)
                    break
                if node is None:
                    mesh.set("filename", path.resolve().as_uri())
                else:
                    node.text = path.resolve().as_uri()
    for uri in dropped:
        (warn or (lambda m: print(m, file=sys.stderr)))(f"warning: {model_file}: mesh {uri} not found; its visual is dropped")
    parser.AddModelsFromString(ET.tostring(tree.getroot(), encoding="unicode"), model_file.suffix.lstrip("."))
    return dropped


def load_arm_plant(model_file: str | Path, plant: MultibodyPlant | None = None,
                   gravity: float | None = None) -> MultibodyPlant:
    """Parse ``model_file`` into ``plant`` (a new continuous plant if None; ``package://`` URIs
    resolved by :func:`model_parser`), weld any free root body to the world, give every
    unactuated 1-DOF joint an actuator (URDFs without transmissions have none), set |g| if given,
    and finalise.
    """
    model_file = Path(model_file)
    if not model_file.is_file():
        raise ValueError(f"model file {model_file} does not exist")
    plant = MultibodyPlant(0.0) if plant is None else plant
    (instance,) = model_parser(plant, model_file).AddModels(str(model_file))[:1]
    children = {int(plant.get_joint(j).child_body().index()) for j in plant.GetJointIndices(instance)}
    for b in plant.GetBodyIndices(instance):
        if int(b) not in children:
            plant.WeldFrames(plant.world_frame(), plant.get_body(b).body_frame())
            break
    actuated = {int(plant.get_joint_actuator(a).joint().index())
                 for a in plant.GetJointActuatorIndices()}  # (by instance: empty before Finalize)
    for j in plant.GetJointIndices(instance):
        joint = plant.get_joint(j)
        if joint.num_velocities() == 1 and int(j) not in actuated:
            plant.AddJointActuator(f"{joint.name()}_actuator", joint)
    if gravity is not None:
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -float(gravity)])
    plant.Finalize()
    return plant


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
    """

    def __init__(self, model_file: str | Path, frame: str, gravity: float | None = None) -> None:
        self.model_file, self.frame_name, self.gravity = Path(model_file), frame, gravity
        self.plant = load_arm_plant(model_file, gravity=gravity)
        if not self.plant.HasFrameNamed(frame):
            names = sorted({self.plant.get_frame(FrameIndex(i)).name()
                            for i in range(self.plant.num_frames())})
            raise ValueError(f"frame {frame!r} is not in {model_file}; frames: {', '.join(names)}")
        self.frame = self.plant.GetFrameByName(frame)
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
                          f"{np.linalg.norm(err[:3]):.3g} rad after {max_iter} iterations)")
        if check_limits:
            bad = np.flatnonzero((q < self.q_lower - 1e-9) | (q > self.q_upper + 1e-9))
            if bad.size:
                details = ", ".join(f"joint {i + 1} = {q[i]:.4f} rad ({np.degrees(q[i]):.2f} deg) outside its limits "
                                    f"[{self.q_lower[i]:.4f}, {self.q_upper[i]:.4f}] rad" for i in bad)
                raise IKError(f"pose needs {details}")
        return q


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

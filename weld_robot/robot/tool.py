"""The tool on the arm's flange: its payload (mass, centre of mass, inertia) and its TCP.

A controller asks for the same two things: the payload a torch, a wire feeder and a cable pack
put on the flange, and the tool centre point (TCP) the seam is written for.  Both are given in
the model's own end-effector frame F (``robot.frame``):

* the payload is a rigid body welded to F (mass kg, centre of mass (3,) m in F, inertia about
  the centre of mass in F's axes, kg m^2: ixx, iyy, izz, ixy, ixz, iyz);
* the TCP is the pose of the torch frame T in F: x, y, z (m), roll, pitch, yaw (rad, Drake's
  R = Rz(yaw) Ry(pitch) Rx(roll)).

:func:`add_tool` adds both to a plant before it is finalised: a body ``TOOL_BODY`` and a frame
``TCP_FRAME``; the kinematics then follow T (weld_robot.robot.kinematics.Arm), the rigid
dynamics carry the payload, and the flexible structure gets it as a lumped mass on its torch node
(weld_robot.flex.tool).
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.tree import FixedOffsetFrame, RotationalInertia, SpatialInertia

TOOL_BODY = "weld_robot_tool"         # the payload's body in the plant
TCP_FRAME = "weld_robot_tcp"          # the TCP's frame in the plant


@dc.dataclass(frozen=True)
class Tool:
    """A tool on frame F: payload and TCP (module docstring).  Arrays as tuples."""
    mass: float = 0.0                                            # kg
    centre_of_mass: tuple[float, ...] = (0.0, 0.0, 0.0)          # m, in F
    inertia: tuple[float, ...] = (0.0,) * 6                      # kg m^2: ixx iyy izz ixy ixz iyz, about the com
    tcp: tuple[float, ...] = (0.0,) * 6                          # m, rad: x y z roll pitch yaw of T in F

    def __post_init__(self) -> None:
        check_tool(self)

    @property
    def X_FT(self) -> RigidTransform:
        """The TCP's pose in F."""
        t = np.asarray(self.tcp, float)
        return RigidTransform(RollPitchYaw(t[3:]), t[:3])

    @property
    def has_tcp(self) -> bool:
        return bool(np.any(np.asarray(self.tcp, float) != 0.0))

    def rotational_inertia(self) -> RotationalInertia:
        """The inertia about the centre of mass, F's axes."""
        ixx, iyy, izz, ixy, ixz, iyz = (float(v) for v in self.inertia)
        return RotationalInertia(ixx, iyy, izz, ixy, ixz, iyz)

    def inertia_matrix(self) -> np.ndarray:
        """(3, 3) kg m^2 about the centre of mass, F's axes."""
        return self.rotational_inertia().CopyToFullMatrix3()

    def spatial_inertia(self) -> SpatialInertia:
        """About F's origin, expressed in F."""
        return SpatialInertia.MakeFromCentralInertia(float(self.mass), np.asarray(self.centre_of_mass, float),
                                                     self.rotational_inertia())

    def scaled(self, factor: float) -> "Tool":
        """The same tool with mass and inertia times ``factor`` (a denser payload of one shape)."""
        return dc.replace(self, mass=self.mass * factor, inertia=tuple(float(v) * factor for v in self.inertia))


def check_tool(tool: Tool, where: str = "robot.tool") -> None:
    """ValueError naming the field unless the tool is physical: mass >= 0, three centre-of-mass
    coordinates, six inertia values of a physically valid inertia, six TCP values."""
    for name, size in (("centre_of_mass", 3), ("inertia", 6), ("tcp", 6)):
        values = getattr(tool, name)
        if len(values) != size or not np.all(np.isfinite(np.asarray(values, float))):
            raise ValueError(f"{where}.{name} = {list(values)}: {size} finite numbers expected")
    if not (np.isfinite(tool.mass) and tool.mass >= 0):
        raise ValueError(f"{where}.mass = {tool.mass} kg must be a finite number >= 0")
    ixx, iyy, izz = tool.inertia[:3]
    if min(ixx, iyy, izz) < 0 or not RotationalInertia(*map(float, tool.inertia)).CouldBePhysicallyValid():
        raise ValueError(f"{where}.inertia = {list(tool.inertia)} kg m^2 (ixx iyy izz ixy ixz iyz about the centre "
                         "of mass) is not a physical inertia: positive moments that satisfy the triangle inequality "
                         "(ixx + iyy >= izz, ...) expected")


def add_tool(plant, frame_name: str, tool: Tool | None):
    """Weld the tool's payload to the plant's frame ``frame_name`` (when it has mass) and add its
    TCP frame; the plant is not finalised.  Returns the name of the frame the kinematics follow
    (``TCP_FRAME``, or ``frame_name`` without a tool)."""
    if tool is None:
        return frame_name
    F = plant.GetFrameByName(frame_name)
    if tool.mass > 0:
        body = plant.AddRigidBody(TOOL_BODY, F.body().model_instance(), tool.spatial_inertia())
        plant.WeldFrames(F, body.body_frame(), RigidTransform())
    plant.AddFrame(FixedOffsetFrame(TCP_FRAME, F, tool.X_FT))
    return TCP_FRAME

"""A flexible structure generated for any serial arm from its URDF/SDF (``structure: auto``).

Rules (all at the arm's zero configuration):

* one beam per moving link, from its joint's origin to the next joint's origin (for the last
  link: to the origin of the model's end-effector frame, robot.frame: the tool beyond it is rigid); a circular tube whose wall is a tenth of its outer diameter,
  sized so that rho A L is the link's mass for the scenario's material (so the beam carries the
  link's mass; the model file's inertia tensor is not used for beams);
* a link shorter than 1 mm is a lumped mass on one node instead, with the model file's mass,
  centre of mass and inertia (a massless one gets the inertia of a 1 cm sphere of 1 g, so that
  its node has mass);
* bodies welded to a link (tool flanges, frames) add their mass as lumped masses on its far node;
* a bearing at every joint (:class:`weld_robot.scenario.schema.BearingDefaults`), and a drive per
  actuated joint: gear ratio, rotor inertia and motor damping from the robot's drives (the model
  file's ``drake:gear_ratio`` / ``drake:rotor_inertia`` where present, else the scenario's
  drive defaults), servo and reducer stiffness and damping from the joint's ``drives`` entry,
  else the drive defaults.
"""
from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import BodyIndex, JointIndex

from weld_robot.flex.structure import Axis, Beam, Bearing, BodyPoint, Drive, Joint, LumpedMass, Node, Section, Structure
from weld_robot.robot.dynamics import RobotDynamics, joint_drive
from weld_robot.robot.tool import TOOL_BODY

MIN_LENGTH = 1e-3           # m: a link shorter than this is a lumped mass
WALL_FRACTION = 0.1         # wall / outer diameter of a generated tube


def _tube_for(mass: float, length: float, density: float) -> Section:
    """The tube (wall = 0.1 D) whose rho A L is ``mass``: A = pi/4 (D^2 - (0.8 D)^2) = 0.09 pi D^2."""
    area = mass / (density * length)
    D = float(np.sqrt(area / (0.09 * np.pi)))
    return Section(D, WALL_FRACTION * D)


def generate_structure(dyn: RobotDynamics, material, drive_defaults, bearing, drives=()) -> Structure:
    """The structure of the arm ``dyn`` (see the module docstring); the tool on the arm
    (``dyn.tool``) is not in it (weld_robot.flex.tool.with_tool adds it to any structure).

    Args:
        material: youngs_modulus, shear_modulus, density, rayleigh_alpha, rayleigh_beta.
        drive_defaults: servo_stiffness, reducer_stiffness, reducer_damping (N m/rad, N m s/rad).
        bearing: stiffness_translation, stiffness_tilt, damping_translation, damping_rotation.
        drives: per-joint entries (joint, and the fields they give; NaN: from drive_defaults).
    """
    arm = _ArmLayout(dyn)
    nodes, beams, masses, near, far = _links(arm, material)
    masses += _welded_masses(arm, far)
    joints = [_joint(arm, k, near, far, drive_defaults, bearing, drives) for k in range(len(arm.revolute))]
    return Structure(nodes=nodes, beams=beams, joints=joints, masses=masses,
                     rayleigh_alpha=material.rayleigh_alpha, rayleigh_beta=material.rayleigh_beta,
                     torch_node=far[len(arm.revolute) - 1])


class _ArmLayout:
    """The arm at its zero configuration: its revolute joints in velocity order, the link each
    moves, their poses, and the model frame's origin (where the last link's beam ends)."""

    def __init__(self, dyn: RobotDynamics) -> None:
        plant = self.plant = dyn.plant
        self.dyn, self.ctx, self.world = dyn, plant.CreateDefaultContext(), plant.world_body()
        revolute = []
        for i in range(plant.num_joints()):
            j = plant.get_joint(JointIndex(i))
            if j.num_velocities() == 1:
                if j.type_name() != "revolute":
                    raise ValueError(f"joint {j.name()} is {j.type_name()}: an auto structure needs revolute joints")
                revolute.append(j)
        self.revolute = sorted(revolute, key=lambda j: j.velocity_start())
        self.moving = [j.child_body() for j in self.revolute]
        self.index = {b.index(): k for k, b in enumerate(self.moving)}
        self.X = {b.index(): b.EvalPoseInWorld(self.ctx) for b in self.moving}
        self.flange_W = dyn.arm.model_frame.CalcPoseInWorld(self.ctx).translation()

    def in_body(self, body, p_W: np.ndarray) -> np.ndarray:
        return self.X[body.index()].inverse().multiply(p_W)

    def origin(self, joint) -> np.ndarray:
        return joint.frame_on_child().CalcPoseInWorld(self.ctx).translation()

    def carrier(self, body):
        """The moving link a body rides on (itself, or the link it is welded to), or None."""
        plant = self.plant
        while body.index() not in self.index:
            joint = next((plant.get_joint(JointIndex(i)) for i in range(plant.num_joints())
                          if plant.get_joint(JointIndex(i)).child_body().index() == body.index()), None)
            if joint is None or joint.parent_body().index() == self.world.index():
                return None
            body = joint.parent_body()
        return body


def _links(arm: _ArmLayout, material):
    """Nodes, beams and lumped masses of the moving links, and each link's near and far node."""
    nodes, beams, masses, near, far = [], [], [], {}, {}
    for k, (j, b) in enumerate(zip(arm.revolute, arm.moving)):
        a_W = arm.origin(j)
        b_W = arm.origin(arm.revolute[k + 1]) if k + 1 < len(arm.revolute) else arm.flange_W
        a_B, b_B = arm.in_body(b, a_W), arm.in_body(b, b_W)
        name = b.name()
        near[k] = f"{name}_a"
        nodes.append(Node(near[k], name, [float(x) for x in a_B]))
        length = float(np.linalg.norm(b_B - a_B))
        mass = b.default_mass()
        if length >= MIN_LENGTH and mass > 0:
            far[k] = f"{name}_b"
            nodes.append(Node(far[k], name, [float(x) for x in b_B]))
            sec = _tube_for(mass, length, material.density)
            beams.append(Beam(link=name, a=near[k], b=far[k], length=length, section=sec,
                              youngs_modulus=material.youngs_modulus, shear_modulus=material.shear_modulus,
                              density=material.density))
        else:
            far[k] = near[k]
            masses.append(_lumped(b, near[k]))
    return nodes, beams, masses, near, far


def _welded_masses(arm: _ArmLayout, far: dict) -> list[LumpedMass]:
    """Bodies welded to a link (not the tool's payload), as lumped masses on its far node."""
    out = []
    for i in range(arm.plant.num_bodies()):
        body = arm.plant.get_body(BodyIndex(i))
        if (body.index() in arm.index or body.index() == arm.world.index() or body.default_mass() <= 0
                or body.name() == TOOL_BODY):
            continue
        link = arm.carrier(body)
        if link is not None:
            out.append(_lumped(body, far[arm.index[link.index()]], link, arm.X, arm.ctx))
    return out


def _joint(arm: _ArmLayout, k: int, near: dict, far: dict, drive_defaults, bearing, drives) -> Joint:
    """Joint k: its bearing, and its drive (per-joint values from ``drives``, else the defaults)."""
    j, b, dyn = arm.revolute[k], arm.moving[k], arm.dyn
    parent = arm.carrier(j.parent_body())
    pin_W = arm.origin(j)
    R_BJ = j.frame_on_child().GetFixedPoseInBodyFrame().rotation().matrix()
    axis = R_BJ @ np.asarray(j.revolute_axis(), float)
    values = joint_drive(j.name(), drive_defaults, drives)
    for f in ("servo_stiffness", "reducer_stiffness", "reducer_damping"):
        if np.isnan(values[f]):
            raise ValueError(f"joint {j.name()} has no {f}: give it in drives or drive_defaults")
    drive = Drive(motor=j.velocity_start(), gear_ratio=float(dyn.ratio[k]),
                  rotor_inertia=float(dyn.drives.rotor_inertia[k]),
                  motor_damping=float(dyn.drives.motor_damping[k]),
                  servo_stiffness=values["servo_stiffness"], reducer_stiffness=values["reducer_stiffness"],
                  reducer_damping=values["reducer_damping"])
    return Joint(
        name=j.name(),
        parent=None if parent is None else far[arm.index[parent.index()]],
        parent_point=None if parent is None else BodyPoint(parent.name(), [float(x) for x in arm.in_body(parent, pin_W)]),
        child=near[k], axis=Axis(b.name(), [float(x) for x in axis / np.linalg.norm(axis)]),
        bearing=Bearing(bearing.stiffness_translation, bearing.stiffness_tilt,
                        bearing.damping_translation, bearing.damping_rotation),
        drive=drive)


def _lumped(body, node: str, link=None, X=None, ctx=None) -> LumpedMass:
    """A body's mass, centre of mass and inertia as a lumped mass on ``node`` (expressed in the
    frame of ``link`` when the body is welded to it)."""
    M = body.default_spatial_inertia()
    mass = body.default_mass()
    com_B = np.asarray(M.get_com(), float)
    I_B = M.Shift(com_B).CalcRotationalInertia().CopyToFullMatrix3()   # about the com, body frame
    if mass <= 0:
        mass, I_B = 1e-3, np.eye(3) * 0.4 * 1e-3 * 0.01**2
    elif np.linalg.eigvalsh(I_B).min() <= 0:
        I_B = I_B + np.eye(3) * 0.4 * mass * 0.01**2
    if link is not None:
        X_LB = X[link.index()].inverse().multiply(body.EvalPoseInWorld(ctx))
        com_B = X_LB.multiply(com_B)
        R = X_LB.rotation().matrix()
        I_B = R @ I_B @ R.T
    return LumpedMass(node, float(mass), [float(x) for x in com_B], [float(x) for x in I_B.ravel()])

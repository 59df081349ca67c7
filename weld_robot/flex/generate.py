"""A flexible structure generated for any serial arm from its URDF/SDF (``structure: auto``).

Rules (all at the arm's zero configuration):

* one beam per moving link, from its joint's origin to the next joint's origin (for the last
  link: to the torch frame's origin); a circular tube whose wall is a tenth of its outer diameter,
  sized so that rho A L is the link's mass for the scenario's material (so the beam carries the
  link's mass; the model file's inertia tensor is not used for beams);
* a link shorter than 1 mm is a lumped mass on one node instead, with the model file's mass,
  centre of mass and inertia (a massless one gets the inertia of a 1 cm sphere of 1 g, so that
  its node has mass);
* bodies welded to a link (tool flanges, frames) add their mass as lumped masses on its far node;
* a bearing at every joint (:class:`weld_robot.scenario.schema.BearingDefaults`), and a drive per
  actuated joint: gear ratio, rotor inertia and motor damping from the robot's drives (the model
  file's ``drake:gear_ratio`` / ``drake:rotor_inertia`` where present, else the scenario's
  drive defaults), servo and reducer stiffness and damping from the drive defaults.
"""
from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import BodyIndex, JointIndex

from weld_robot.flex.structure import Axis, Beam, Bearing, BodyPoint, Drive, Joint, LumpedMass, Node, Section, Structure
from weld_robot.robot.dynamics import RobotDynamics

MIN_LENGTH = 1e-3           # m: a link shorter than this is a lumped mass
WALL_FRACTION = 0.1         # wall / outer diameter of a generated tube


def _tube_for(mass: float, length: float, density: float) -> Section:
    """The tube (wall = 0.1 D) whose rho A L is ``mass``: A = pi/4 (D^2 - (0.8 D)^2) = 0.09 pi D^2."""
    area = mass / (density * length)
    D = float(np.sqrt(area / (0.09 * np.pi)))
    return Section(D, WALL_FRACTION * D)


def generate_structure(dyn: RobotDynamics, material, drive_defaults, bearing) -> Structure:
    """The structure of the arm ``dyn`` (see the module docstring).

    Args:
        material: youngs_modulus, shear_modulus, density, rayleigh_alpha, rayleigh_beta.
        drive_defaults: servo_stiffness, reducer_stiffness, reducer_damping (N m/rad, N m s/rad).
        bearing: stiffness_translation, stiffness_tilt, damping_translation, damping_rotation.
    """
    plant = dyn.plant
    ctx = plant.CreateDefaultContext()
    world = plant.world_body()
    revolute = []
    for i in range(plant.num_joints()):
        j = plant.get_joint(JointIndex(i))
        if j.num_velocities() == 1:
            if j.type_name() != "revolute":
                raise ValueError(f"joint {j.name()} is {j.type_name()}: an auto structure needs revolute joints")
            revolute.append(j)
    revolute.sort(key=lambda j: j.velocity_start())
    moving = [j.child_body() for j in revolute]
    index = {b.index(): k for k, b in enumerate(moving)}

    def carrier(body):
        """The moving link a body rides on (itself, or the link it is welded to), or None."""
        while body.index() not in index:
            joint = next((plant.get_joint(JointIndex(i)) for i in range(plant.num_joints())
                          if plant.get_joint(JointIndex(i)).child_body().index() == body.index()), None)
            if joint is None or joint.parent_body().index() == world.index():
                return None
            body = joint.parent_body()
        return body

    X = {b.index(): b.EvalPoseInWorld(ctx) for b in moving}
    in_body = lambda b, p_W: X[b.index()].inverse().multiply(p_W)
    origin = lambda j: j.frame_on_child().CalcPoseInWorld(ctx).translation()
    torch_W = dyn.arm.pose(ctx).translation()
    nodes, beams, masses, joints = [], [], [], []
    near, far = {}, {}
    for k, (j, b) in enumerate(zip(revolute, moving)):
        a_W = origin(j)
        b_W = origin(revolute[k + 1]) if k + 1 < len(revolute) else torch_W
        a_B, b_B = in_body(b, a_W), in_body(b, b_W)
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
    for i in range(plant.num_bodies()):                    # bodies welded to a link
        body = plant.get_body(BodyIndex(i))
        if body.index() in index or body.index() == world.index() or body.default_mass() <= 0:
            continue
        link = carrier(body)
        if link is not None:
            masses.append(_lumped(body, far[index[link.index()]], link, X, ctx))
    for k, j in enumerate(revolute):
        b = moving[k]
        parent = carrier(j.parent_body())
        pin_W = origin(j)
        R_BJ = j.frame_on_child().GetFixedPoseInBodyFrame().rotation().matrix()
        axis = R_BJ @ np.asarray(j.revolute_axis(), float)
        drive = Drive(motor=j.velocity_start(), gear_ratio=float(dyn.ratio[k]),
                      rotor_inertia=float(dyn.drives.rotor_inertia[k]),
                      motor_damping=float(dyn.drives.motor_damping[k]),
                      servo_stiffness=drive_defaults.servo_stiffness,
                      reducer_stiffness=drive_defaults.reducer_stiffness,
                      reducer_damping=drive_defaults.reducer_damping)
        joints.append(Joint(
            name=j.name(),
            parent=None if parent is None else far[index[parent.index()]],
            parent_point=None if parent is None else BodyPoint(parent.name(), [float(x) for x in in_body(parent, pin_W)]),
            child=near[k], axis=Axis(b.name(), [float(x) for x in axis / np.linalg.norm(axis)]),
            bearing=Bearing(bearing.stiffness_translation, bearing.stiffness_tilt,
                            bearing.damping_translation, bearing.damping_rotation),
            drive=drive))
    return Structure(nodes=nodes, beams=beams, joints=joints, masses=masses,
                     rayleigh_alpha=material.rayleigh_alpha, rayleigh_beta=material.rayleigh_beta,
                     torch_node=far[len(revolute) - 1])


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

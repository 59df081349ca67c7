"""The flexible structure as data: nodes, beam elements, joints (bearings and drives), lumped
masses.  Loaded from a structure file (YAML) with ``yaml_load_typed``; :class:`FlexModel`
assembles it.  Units SI; points and directions in the frame of the body they name (that body's
frame at the robot's zero configuration, origin on its joint).

    nodes:    [{name, body, point}]                     6 DOF each: translations, rotations (world)
    beams:    [{link, a, b, length, section: {outer_diameter, wall}, youngs_modulus,
                shear_modulus, density}]                Eq 24-32, circular tubes
    joints:   [{name, parent, parent_point, child, axis: {body, direction},
                bearing: {stiffness_translation, stiffness_tilt, damping_translation,
                          damping_rotation},
                drive: {motor, gear_ratio, rotor_inertia, motor_damping, servo_stiffness,
                        reducer_stiffness, reducer_damping}}]
              parent: the node on the parent side (omitted: the ground); parent_point: where the
              pin sits on the parent side when that is not the parent node (a body and a point);
              the bearing is stiff in three translations and two tilts, free about the axis;
              a drive (Eq 19-23) adds a rotor coordinate for motor ``motor`` of the robot.
    masses:   [{node, mass, com, inertia, name}]        rigid bodies on nodes; com (3,) in the
              body frame; inertia (9,) row-major about the com, body frame; name optional
              (the scenario's tool is added as the mass named "tool": weld_robot.flex.tool)
    rayleigh_alpha, rayleigh_beta                      beam damping C = alpha M + beta K
    torch_node                                          the node the torch frame rides on
"""

import dataclasses as dc
import math
import typing
from pathlib import Path

import numpy as np

from weld_robot.typed_yaml import load_typed

_NAN = math.nan


@dc.dataclass
class Node:
    name: str = ""
    body: str = ""
    point: list[float] = dc.field(default_factory=list)      # m, body frame


@dc.dataclass
class Section:
    outer_diameter: float = _NAN   # m
    wall: float = _NAN             # m


@dc.dataclass
class Beam:
    link: str = ""                 # the link it belongs to (for reports and figures)
    a: str = ""                    # node at its start
    b: str = ""                    # node at its end
    length: float = _NAN           # m
    section: Section = dc.field(default_factory=Section)
    youngs_modulus: float = _NAN   # Pa
    shear_modulus: float = _NAN    # Pa
    density: float = _NAN          # kg/m^3


@dc.dataclass
class BodyPoint:
    body: str = ""
    point: list[float] = dc.field(default_factory=list)      # m, body frame


@dc.dataclass
class Axis:
    body: str = ""
    direction: list[float] = dc.field(default_factory=list)  # unit vector, body frame


@dc.dataclass
class Bearing:
    stiffness_translation: float = _NAN   # N/m, radial and axial
    stiffness_tilt: float = _NAN          # N m/rad, about the two axes normal to the pin
    damping_translation: float = _NAN     # N s/m
    damping_rotation: float = _NAN        # N m s/rad


@dc.dataclass
class Drive:
    motor: int = -1                  # the robot's motor (0-based): its rotor turns i (G qddot)_motor
    gear_ratio: float = _NAN         # -, i_H
    rotor_inertia: float = _NAN      # kg m^2, I_m
    motor_damping: float = _NAN      # N m s/rad, C_m
    servo_stiffness: float = _NAN    # N m/rad, K_m
    reducer_stiffness: float = _NAN  # N m/rad, K_H (output side)
    reducer_damping: float = _NAN    # N m s/rad, C_H


@dc.dataclass
class Joint:
    name: str = ""
    parent: typing.Optional[str] = None
    parent_point: typing.Optional[BodyPoint] = None
    child: str = ""
    axis: Axis = dc.field(default_factory=Axis)
    bearing: Bearing = dc.field(default_factory=Bearing)
    drive: typing.Optional[Drive] = None


@dc.dataclass
class LumpedMass:
    node: str = ""
    mass: float = _NAN                                          # kg
    com: list[float] = dc.field(default_factory=list)           # m, body frame
    inertia: list[float] = dc.field(default_factory=list)       # kg m^2, 3x3 row-major, body frame
    name: typing.Optional[str] = None                           # what it is (the tool's: "tool"), for parts


@dc.dataclass
class Structure:
    nodes: list[Node] = dc.field(default_factory=list)
    beams: list[Beam] = dc.field(default_factory=list)
    joints: list[Joint] = dc.field(default_factory=list)
    masses: list[LumpedMass] = dc.field(default_factory=list)
    rayleigh_alpha: float = _NAN      # 1/s
    rayleigh_beta: float = _NAN       # s
    torch_node: str = ""


def validate_structure(s: Structure) -> Structure:
    """ValueError naming the first inconsistent or non-physical entry."""
    names = [n.name for n in s.nodes]
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise ValueError(f"nodes: {dup!r} is defined twice")
    known = set(names)
    for i, n in enumerate(s.nodes):
        if len(n.point) != 3:
            raise ValueError(f"nodes[{i}].point has {len(n.point)} values; 3 expected")

    def node(where: str, name: str | None) -> None:
        if name is not None and name not in known:
            raise ValueError(f"{where} = {name!r} is not a node (nodes: {', '.join(names)})")

    for i, b in enumerate(s.beams):
        node(f"beams[{i}].a", b.a)
        node(f"beams[{i}].b", b.b)
        for f in ("length", "youngs_modulus", "shear_modulus", "density"):
            if not getattr(b, f) > 0:
                raise ValueError(f"beams[{i}].{f} = {getattr(b, f)} must be > 0")
        if not (b.section.outer_diameter > 0 and 0 < b.section.wall <= b.section.outer_diameter / 2):
            raise ValueError(f"beams[{i}].section = {dc.asdict(b.section)}: outer_diameter > 0 and "
                             "0 < wall <= outer_diameter / 2 expected")
    motors = []
    for i, j in enumerate(s.joints):
        node(f"joints[{i}].parent", j.parent)
        node(f"joints[{i}].child", j.child)
        if len(j.axis.direction) != 3 or not np.isclose(np.linalg.norm(j.axis.direction), 1.0):
            raise ValueError(f"joints[{i}].axis.direction = {j.axis.direction} must be a unit 3-vector")
        for f in dc.fields(Bearing):
            if not getattr(j.bearing, f.name) >= 0:
                raise ValueError(f"joints[{i}].bearing.{f.name} = {getattr(j.bearing, f.name)} must be >= 0")
        if j.drive is not None:
            d = j.drive
            for f in dc.fields(Drive):
                v = getattr(d, f.name)
                if f.name in ("motor", "motor_damping", "reducer_damping"):
                    if not v >= 0:
                        raise ValueError(f"joints[{i}].drive.{f.name} = {v} must be >= 0")
                elif not v > 0:
                    raise ValueError(f"joints[{i}].drive.{f.name} = {v} must be > 0")
            motors.append(d.motor)
    if sorted(motors) != list(range(len(motors))):
        raise ValueError(f"joints' drives name motors {motors}; each of 0..{len(motors) - 1} once expected")
    for i, m in enumerate(s.masses):
        node(f"masses[{i}].node", m.node)
        if not m.mass > 0 or len(m.com) != 3 or len(m.inertia) != 9:
            raise ValueError(f"masses[{i}]: mass > 0, com (3 values) and inertia (9 values) expected")
    node("torch_node", s.torch_node)
    if not (s.rayleigh_alpha >= 0 and s.rayleigh_beta >= 0):
        raise ValueError(f"rayleigh_alpha = {s.rayleigh_alpha}, rayleigh_beta = {s.rayleigh_beta} must be >= 0")
    return s


def load_structure(path: str | Path) -> Structure:
    """Load and check a structure file; ValueError ``"<path>: <field> ..."`` when it is bad."""
    s = load_typed(Structure, path, what="structure file")
    try:
        return validate_structure(s)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None


def structure_data(s: Structure) -> dict:
    """The structure as plain data (lists, dicts, floats): what a structure file holds."""
    def clean(obj):
        if isinstance(obj, dict):
            return {k: clean(v) for k, v in obj.items() if v is not None}
        if isinstance(obj, list):
            return [clean(v) for v in obj]
        if isinstance(obj, (np.floating, np.integer)):
            return obj.item()
        return obj
    return clean(dc.asdict(s))


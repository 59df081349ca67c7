"""Typed parameters of the welding robot, loaded from ``models/params.yaml``.

Every physical number of the robot is read from that file through these dataclasses (Drake's
``yaml_load_typed``); the weld task (seam, limits, bounds) is a scenario file (weld_robot.scenario).  A file with a missing field, a wrong type or a non-physical value
is refused with a ``ValueError`` that names the field.
"""
import dataclasses as dc
import math
import typing
from pathlib import Path

import numpy as np

from weld_robot.typed_yaml import load_typed, number

from weld_robot import MODELS_DIR
DEFAULT_PARAMS = MODELS_DIR / "params.yaml"

_NAN = math.nan


@dc.dataclass
class Link:
    length: float = _NAN   # m
    com: float = _NAN      # m, centre of mass from the proximal pin
    mass: float = _NAN     # kg
    inertia: float = _NAN  # kg m^2, about the centre of mass, axis of the joint that swings it


@dc.dataclass
class Links:
    left_crank: Link = dc.field(default_factory=Link)
    pull_rod: Link = dc.field(default_factory=Link)
    rotating_arm_rear: Link = dc.field(default_factory=Link)
    rotating_arm_front: Link = dc.field(default_factory=Link)
    rear_arm: Link = dc.field(default_factory=Link)
    auxiliary_rod: Link = dc.field(default_factory=Link)
    right_crank: Link = dc.field(default_factory=Link)
    forearm: Link = dc.field(default_factory=Link)
    wrist: Link = dc.field(default_factory=Link)


@dc.dataclass
class Drive:
    rotor_inertia: float = _NAN      # kg m^2, I_m
    motor_damping: float = _NAN      # N m s/rad, C_m (motor shaft)
    servo_stiffness: float = _NAN    # N m/rad, K_m (motor shaft)
    reducer_damping: float = _NAN    # N m s/rad, C_H
    reducer_stiffness: float = _NAN  # N m/rad, K_H (output side)
    gear_ratio: float = _NAN         # -, i_H


@dc.dataclass
class Bearing:
    stiffness_translation: float = _NAN  # N/m
    stiffness_tilt: float = _NAN         # N m/rad
    damping_translation: float = _NAN    # N s/m
    damping_rotation: float = _NAN       # N m s/rad


@dc.dataclass
class PinStiffness:
    right: float = _NAN   # N/m, radial and axial, pins P, N, M of the right parallelogram (drive 2)
    left: float = _NAN    # N/m, radial and axial, pins O, G, F of the left parallelogram (drive 3)


@dc.dataclass
class Section:
    outer_diameter: float = _NAN  # m
    wall: float = _NAN            # m


@dc.dataclass
class Sections:
    left_crank: Section = dc.field(default_factory=Section)
    pull_rod: Section = dc.field(default_factory=Section)
    rotating_arm_rear: Section = dc.field(default_factory=Section)
    rotating_arm_front: Section = dc.field(default_factory=Section)
    rear_arm: Section = dc.field(default_factory=Section)
    auxiliary_rod: Section = dc.field(default_factory=Section)
    right_crank: Section = dc.field(default_factory=Section)
    forearm: Section = dc.field(default_factory=Section)
    wrist: Section = dc.field(default_factory=Section)


@dc.dataclass
class Flex:
    youngs_modulus: float = _NAN  # Pa
    shear_modulus: float = _NAN   # Pa
    rayleigh_alpha: float = _NAN  # 1/s
    rayleigh_beta: float = _NAN   # s
    sections: Sections = dc.field(default_factory=Sections)


@dc.dataclass
class Geometry:
    shoulder_height: float = _NAN   # m
    shoulder_forward: float = _NAN  # m
    side_offset: float = _NAN       # m
    waist_mass: float = _NAN        # kg
    waist_radius: float = _NAN      # m
    torch_mass: float = _NAN        # kg
    torch_length: float = _NAN      # m


@dc.dataclass
class Limits:
    position_deg: list[float] = dc.field(default_factory=list)  # deg
    velocity: float = _NAN                                      # rad/s
    acceleration: float = _NAN                                  # rad/s^2
    torque: list[float] = dc.field(default_factory=list)        # N m, motor side


@dc.dataclass
class RobotParams:
    gravity: float = _NAN  # m/s^2
    links: Links = dc.field(default_factory=Links)
    drives: list[Drive] = dc.field(default_factory=list)
    bearing: Bearing = dc.field(default_factory=Bearing)
    pins: typing.Optional[PinStiffness] = None     # None: the pins take bearing.stiffness_translation
    flex: Flex = dc.field(default_factory=Flex)
    geometry: Geometry = dc.field(default_factory=Geometry)
    limits: Limits = dc.field(default_factory=Limits)

    @property
    def gear_ratios(self) -> np.ndarray:
        return np.array([d.gear_ratio for d in self.drives])

    @property
    def rotor_inertias(self) -> np.ndarray:
        return np.array([d.rotor_inertia for d in self.drives])

    @property
    def motor_dampings(self) -> np.ndarray:
        return np.array([d.motor_damping for d in self.drives])


# Fields that may be zero or negative (offsets); every other number must be finite and > 0.
_SIGNED = {"geometry.shoulder_forward"}
_NON_NEGATIVE = {"geometry.side_offset", "geometry.torch_mass", "flex.rayleigh_alpha",
                 "flex.rayleigh_beta"}
_LENGTHS = {"limits.position_deg": 6, "limits.torque": 6}


def _check_value(name: str, value: object) -> float:
    v = number(name, value)
    key = name.split("[")[0]
    if key in _SIGNED:
        return v
    if key in _NON_NEGATIVE:
        if v < 0:
            raise ValueError(f"{name} = {v} must be >= 0")
    elif v <= 0:
        raise ValueError(f"{name} = {v} must be > 0")
    return v


def _validate(obj: object, prefix: str = "") -> None:
    for f in dc.fields(obj):
        name = f"{prefix}{f.name}"
        value = getattr(obj, f.name)
        if dc.is_dataclass(value):
            _validate(value, name + ".")
        elif value is None:
            continue
        elif isinstance(value, list):
            if name in _LENGTHS and len(value) != _LENGTHS[name]:
                raise ValueError(f"{name} has {len(value)} values; {_LENGTHS[name]} expected")
            for i, item in enumerate(value):
                if dc.is_dataclass(item):
                    _validate(item, f"{name}[{i}].")
                else:
                    _check_value(f"{name}[{i}]", item)
        else:
            _check_value(name, value)


def validate(params: RobotParams) -> RobotParams:
    """Check every field of ``params``; raise ``ValueError`` naming the first bad one."""
    _validate(params)
    if len(params.drives) != 6:
        raise ValueError(f"drives has {len(params.drives)} entries; 6 expected")
    for name in (f.name for f in dc.fields(Sections)):
        sec = getattr(params.flex.sections, name)
        if 2 * sec.wall > sec.outer_diameter:
            raise ValueError(f"flex.sections.{name}.wall = {sec.wall} exceeds the outer "
                             f"radius {sec.outer_diameter / 2}")
    for name in ("left_crank", "pull_rod", "rear_arm", "auxiliary_rod", "right_crank"):
        link = getattr(params.links, name)
        if link.com > link.length:
            raise ValueError(f"links.{name}.com = {link.com} exceeds its length {link.length}")
    return params


def load_params(path: str | Path = DEFAULT_PARAMS) -> RobotParams:
    """Load and validate a parameters file (YAML).

    Raises:
        ValueError: ``"<path>: <field> ..."`` naming the field that is missing, unknown,
            mistyped or non-physical.
    """
    params = load_typed(RobotParams, path, what="parameters file")
    try:
        return validate(params)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None

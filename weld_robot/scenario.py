"""The weld task as data: a scenario file names the robot, its flexible structure, the seam, the
limits and the optimiser's bounds (README.md documents the schema).

    robot:      model (URDF/SDF, relative to the file), frame (the torch frame), q_start (rad),
                gravity (m/s^2), params (optional: the welding robot's parameter file, which adds
                its parallelogram links, drive map and Table 2 drives)
    structure:  auto (generated from the model: weld_robot.flex.generate) or a structure file
    material, drive_defaults, bearing_defaults: for an auto structure and for drives the model
                file does not describe
    seam:       segments (line: {to}; arc: {via, to} through three points, or {radius,
                centre_hint, to | to_joints, length}), blend_radius (m), orientation (fixed |
                interpolate), weave {amplitude, wavelength} (m)
    limits:     per joint velocity (rad/s), acceleration (rad/s^2), torque (N m, motor side);
                position limits come from the model file
    bounds:     lower, upper: [v_max m/s, a_max m/s^2, j_max m/s^3] along the seam

Everything that can be checked without simulating is checked by :func:`load_scenario` and
:func:`build_task`; a bad file raises ``ValueError`` with one line naming the field, the value
and why.
"""

import dataclasses as dc
import hashlib
import json
import math
import typing
from pathlib import Path

import numpy as np

from weld_robot import MODELS_DIR
from weld_robot.typed_yaml import load_typed

_NAN = math.nan
PAPER_TASK = MODELS_DIR / "paper_task.yaml"
PAPER_LENGTH_TASK = MODELS_DIR / "paper_length_task.yaml"
TASKS = {"reconstructed": PAPER_TASK, "paper-length": PAPER_LENGTH_TASK}


@dc.dataclass
class RobotSpec:
    model: str = ""
    frame: str = ""
    q_start: list[float] = dc.field(default_factory=list)   # rad
    gravity: float = _NAN                                    # m/s^2
    params: typing.Optional[str] = None                      # the welding robot's parameters file


@dc.dataclass
class Material:
    youngs_modulus: float = _NAN     # Pa
    shear_modulus: float = _NAN      # Pa
    density: float = _NAN            # kg/m^3
    rayleigh_alpha: float = 0.0      # 1/s
    rayleigh_beta: float = 2.0e-4    # s


@dc.dataclass
class DriveDefaults:
    gear_ratio: float = _NAN         # -
    rotor_inertia: float = _NAN      # kg m^2
    motor_damping: float = _NAN      # N m s/rad
    servo_stiffness: float = _NAN    # N m/rad
    reducer_stiffness: float = _NAN  # N m/rad
    reducer_damping: float = _NAN    # N m s/rad


@dc.dataclass
class BearingDefaults:
    stiffness_translation: float = 5.0e8   # N/m: a crossed-roller bearing's radial/axial order
    stiffness_tilt: float = 1.0e7          # N m/rad
    damping_translation: float = 500.0     # N s/m (the paper's Table 3)
    damping_rotation: float = 700.0        # N m s/rad (the paper's Table 3)


@dc.dataclass
class LineSpec:
    to: list[float] = dc.field(default_factory=list)        # m


@dc.dataclass
class ArcSpec:
    to: typing.Optional[list[float]] = None                 # m, the end point
    via: typing.Optional[list[float]] = None                # m, a point on the arc
    to_joints: typing.Optional[list[float]] = None          # rad: the end is the torch at these joints
    radius: typing.Optional[float] = None                   # m, with centre_hint instead of via
    centre_hint: typing.Optional[list[float]] = None        # m, fixes the plane and side
    length: typing.Optional[float] = None                   # m, go this far along the circle


@dc.dataclass
class SegmentSpec:
    line: typing.Optional[LineSpec] = None
    arc: typing.Optional[ArcSpec] = None


@dc.dataclass
class WeaveSpec:
    amplitude: float = _NAN      # m
    wavelength: float = _NAN     # m


@dc.dataclass
class SeamSpec:
    segments: list[SegmentSpec] = dc.field(default_factory=list)
    blend_radius: float = 0.0            # m
    orientation: str = "fixed"           # fixed | interpolate
    weave: typing.Optional[WeaveSpec] = None


@dc.dataclass
class LimitsSpec:
    velocity: list[float] = dc.field(default_factory=list)       # rad/s
    acceleration: list[float] = dc.field(default_factory=list)   # rad/s^2
    torque: list[float] = dc.field(default_factory=list)         # N m, motor side


@dc.dataclass
class BoundsSpec:
    lower: list[float] = dc.field(default_factory=list)
    upper: list[float] = dc.field(default_factory=list)


@dc.dataclass
class Scenario:
    """A scenario file's content (see the module docstring), with the file it came from and the
    overrides applied to it (neither is read from the file)."""
    robot: RobotSpec = dc.field(default_factory=RobotSpec)
    structure: str = "auto"
    material: typing.Optional[Material] = None
    drive_defaults: typing.Optional[DriveDefaults] = None
    bearing_defaults: BearingDefaults = dc.field(default_factory=BearingDefaults)
    seam: SeamSpec = dc.field(default_factory=SeamSpec)
    limits: LimitsSpec = dc.field(default_factory=LimitsSpec)
    bounds: BoundsSpec = dc.field(default_factory=BoundsSpec)
    source: str = dc.field(default=".", metadata={"yaml": False})        # the file, absolute
    overrides: str = dc.field(default="", metadata={"yaml": False})      # JSON of the overrides applied

    @property
    def path(self) -> Path:
        """The file the scenario was loaded from."""
        return Path(self.source)

    def file(self, name: str) -> Path:
        """A file the scenario names, relative to the scenario's folder."""
        p = Path(name)
        return p if p.is_absolute() else self.path.parent / p

    @property
    def q_start(self) -> np.ndarray:
        return np.array(self.robot.q_start, float)

    def digest(self) -> str:
        """sha256 of the scenario file, its overrides and every file it names (model, parameters,
        structure)."""
        h = hashlib.sha256(self.path.read_bytes())
        h.update(self.overrides.encode())
        for name in [self.robot.model, self.robot.params,
                     None if self.structure == "auto" else self.structure]:
            if name:
                h.update(self.file(name).read_bytes())
        return h.hexdigest()


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value} must be a finite number > 0")


def _vector(name: str, values, size: int | None = None) -> None:
    if size is not None and len(values) != size:
        raise ValueError(f"{name} has {len(values)} values; {size} expected")


def _validate(s: Scenario) -> Scenario:
    r = s.robot
    for field in ("model", "params") + (() if s.structure == "auto" else ("structure",)):
        name = getattr(r, field, None) if field != "structure" else s.structure
        if name and not s.file(name).is_file():
            label = "structure" if field == "structure" else f"robot.{field}"
            raise ValueError(f"{label} = {name!r}: no such file ({s.file(name)})")
    if not r.frame:
        raise ValueError("robot.frame is missing")
    _positive("robot.gravity", r.gravity)
    if s.structure == "auto" and s.material is None:
        raise ValueError("material is missing: structure auto needs it")
    if s.material is not None:
        for f in ("youngs_modulus", "shear_modulus", "density"):
            _positive(f"material.{f}", getattr(s.material, f))
    if s.drive_defaults is not None:
        for f in dc.fields(DriveDefaults):
            _positive(f"drive_defaults.{f.name}", getattr(s.drive_defaults, f.name))
    for f in dc.fields(BearingDefaults):
        v = getattr(s.bearing_defaults, f.name)
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"bearing_defaults.{f.name} = {v} must be a finite number >= 0")
    seam = s.seam
    if not seam.segments:
        raise ValueError("seam.segments is empty: at least one line or arc is needed")
    for i, seg in enumerate(seam.segments):
        where = f"seam.segments[{i}]"
        if (seg.line is None) == (seg.arc is None):
            raise ValueError(f"{where} must be exactly one of line or arc")
        if seg.line is not None:
            _vector(f"{where}.line.to", seg.line.to, 3)
        else:
            a = seg.arc
            if a.via is not None:
                if a.to is None or a.radius is not None or a.centre_hint is not None or a.to_joints is not None:
                    raise ValueError(f"{where}.arc: via goes with to only (an arc through three points)")
                _vector(f"{where}.arc.via", a.via, 3)
                _vector(f"{where}.arc.to", a.to, 3)
            else:
                if a.radius is None or a.centre_hint is None or (a.to is None) == (a.to_joints is None):
                    raise ValueError(f"{where}.arc: give via and to, or radius, centre_hint and one of "
                                     "to or to_joints")
                _positive(f"{where}.arc.radius", a.radius)
                _vector(f"{where}.arc.centre_hint", a.centre_hint, 3)
                if a.to is not None:
                    _vector(f"{where}.arc.to", a.to, 3)
                if a.length is not None:
                    _positive(f"{where}.arc.length", a.length)
    if not (math.isfinite(seam.blend_radius) and seam.blend_radius >= 0):
        raise ValueError(f"seam.blend_radius = {seam.blend_radius} must be >= 0")
    if seam.orientation not in ("fixed", "interpolate"):
        raise ValueError(f"seam.orientation = {seam.orientation!r} does not exist; choose fixed or interpolate")
    if seam.orientation == "interpolate" and (seam.segments[-1].arc is None or seam.segments[-1].arc.to_joints is None):
        raise ValueError("seam.orientation = 'interpolate' needs the last segment to be an arc with "
                         "to_joints (its torch attitude is the end attitude)")
    if seam.weave is not None:
        _positive("seam.weave.amplitude", seam.weave.amplitude)
        _positive("seam.weave.wavelength", seam.weave.wavelength)
    for name in ("velocity", "acceleration", "torque"):
        for k, v in enumerate(getattr(s.limits, name)):
            _positive(f"limits.{name}[{k}]", v)
    _vector("bounds.lower", s.bounds.lower, 3)
    _vector("bounds.upper", s.bounds.upper, 3)
    for k, (lo, hi) in enumerate(zip(s.bounds.lower, s.bounds.upper)):
        _positive(f"bounds.lower[{k}]", lo)
        if not hi > lo:
            raise ValueError(f"bounds.upper[{k}] = {hi} must be above bounds.lower[{k}] = {lo}")
    return s


def load_scenario(path: str | Path = PAPER_TASK, overrides: dict | None = None) -> Scenario:
    """Load and check a scenario file (see the module docstring).  ``overrides``: dotted fields
    set before the check, e.g. ``{"limits.torque": [...], "bounds.lower": [...]}`` (the one way
    to change a scenario without a new file; they count in its digest).

    Raises:
        ValueError: one line, ``"<file>: <field> ..."``, naming what is wrong.
    """
    path = Path(path)
    s = load_typed(Scenario, path, what="scenario file", overrides=overrides)
    s = dc.replace(s, source=str(path.resolve()),
                   overrides=json.dumps(overrides, sort_keys=True) if overrides else "")
    try:
        return _validate(s)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None


def scenario_for(task: str | None = None, scenario: str | Path | None = None) -> Path:
    """The scenario file for ``--task NAME`` or ``--scenario FILE`` (the paper's task by default)."""
    if task is not None and scenario is not None:
        raise ValueError("give either --task or --scenario")
    if task is not None:
        if task not in TASKS:
            raise ValueError(f"task {task!r} does not exist; choose one of {', '.join(TASKS)}")
        return TASKS[task]
    return Path(scenario) if scenario is not None else PAPER_TASK

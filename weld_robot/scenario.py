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
    measurements: optional, what the robot's modes were measured to be (below); only
                experiments/calibrate.py (and modal_validation.py --calibrate) reads it

Everything that can be checked without simulating is checked by :func:`load_scenario` and
:func:`build_task`; a bad file raises ``ValueError`` with one line naming the field, the value
and why.

Measurements (weld_robot.flex.fit calibrates the structure to them; models/README.md)::

    measurements:
      modes:                      # modal tables: frequencies measured at one pose each
        - frequencies_hz: [6.836, 15.625, 23.438]      # Hz, increasing
          at: {joints: [0.0, 1.5707963267948966, 0.0, 0.0, 0.0, 0.0]}   # rad, or {s: m along the seam}
          damping_ratios: [0.02, 0.03, 0.02]           # optional, one per frequency
          directions: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]   # optional: each mode's acceleration at the
                                                        # torch, in the sensor's axes (pairs by MAC)
          axes: torch             # the sensor's axes: torch (default; it rides on the torch) | world
      recordings:                 # tap tests at the torch (weld_robot.identification.modes)
        - file: tap_p0.csv        # columns t,ax,ay,az (s, m/s^2), relative to this file
          at: {s: 0.1}
          band: [2.0, 40.0]       # optional, Hz: where modes are sought
          start: 0.52             # optional, s: the start of the free decay
          max_modes: 4            # optional: at most this many modes identified (default 4)
          axes: torch             # as above
      held_out: ["modes[0].frequencies_hz[2]", "recordings[1]"]   # optional: only predicted
      fit: ["drive 2", "bearing pin_N+pin_M translation"]        # optional: the parameters fitted

``held_out`` names what is kept out of the fit and only predicted, in the same dotted form as the
rest of the file: a whole modal table (``modes[i]``), one of its frequencies
(``modes[i].frequencies_hz[k]``) or a whole recording (``recordings[i]``); indices from 0.  A
recording's modes are identified, so they are held out together or not at all.  At least one
frequency must be left in the fit.  ``fit`` names the parameters (weld_robot.flex.fit: ``drive K``,
``servo K``, ``reducer K``, ``beam LINK``, ``bearing JOINT[+JOINT...] translation|tilt``);
without it they are chosen by how well they explain the misfit (a stepwise selection).
"""

import dataclasses as dc
import hashlib
import json
import math
import re
import typing
from pathlib import Path

import numpy as np

from weld_robot import MODELS_DIR
from weld_robot.flex.parameter_names import parameter_syntax
from weld_robot.typed_yaml import load_typed

_NAN = math.nan
PAPER_TASK = MODELS_DIR / "paper_task.yaml"
PAPER_LENGTH_TASK = MODELS_DIR / "paper_length_task.yaml"
TABLE4_MEASUREMENTS = MODELS_DIR / "table4_measurements.yaml"   # the paper's task with Table 4 as measurements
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
class MeasurementPose:
    """Where a measurement was made: exactly one of ``joints`` or ``s``."""
    joints: typing.Optional[list[float]] = None    # rad, one per joint
    s: typing.Optional[float] = None               # m along the seam from its start (IK from q_start)


@dc.dataclass
class ModalTable:
    frequencies_hz: list[float] = dc.field(default_factory=list)          # Hz, increasing
    at: typing.Optional[MeasurementPose] = None
    damping_ratios: typing.Optional[list[float]] = None                   # -, one per frequency
    directions: typing.Optional[list[list[float]]] = None                 # (3,) per frequency, sensor axes
    axes: str = "torch"                                                   # the sensor's axes: torch | world


@dc.dataclass
class RecordingSpec:
    file: str = ""                                     # CSV t,ax,ay,az (s, m/s^2), relative to the scenario
    at: typing.Optional[MeasurementPose] = None
    band: typing.Optional[list[float]] = None          # Hz, [low, high]: where modes are sought
    start: typing.Optional[float] = None               # s, the start of the free decay
    max_modes: int = 4                                 # at most this many modes identified
    axes: str = "torch"                                # the sensor's axes: torch | world


@dc.dataclass
class Measurements:
    modes: typing.Optional[list[ModalTable]] = None
    recordings: typing.Optional[list[RecordingSpec]] = None
    held_out: typing.Optional[list[str]] = None        # modes[i], modes[i].frequencies_hz[k], recordings[i]
    fit: typing.Optional[list[str]] = None             # parameter names (weld_robot.flex.fit)

    def held_out_modes(self, kind: str, i: int) -> set[int] | None:
        """What ``held_out`` keeps out of entry ``i`` of ``kind`` (modes | recordings): None when
        the whole entry, else the indices of its frequencies (empty: none)."""
        out: set[int] = set()
        for name in self.held_out or []:
            k, j, f = _held_out_name(name)
            if k == kind and j == i:
                if f is None:
                    return None
                out.add(f)
        return out


_HELD_OUT = re.compile(r"^(modes|recordings)\[(\d+)\](?:\.frequencies_hz\[(\d+)\])?$")


def _held_out_name(name: str) -> tuple[str, int, int | None]:
    """(kind, entry, frequency index or None) of a held_out name; ValueError naming the forms."""
    m = _HELD_OUT.match(str(name).strip())
    if m is None or (m.group(1) == "recordings" and m.group(3) is not None):
        raise ValueError(f"{name!r} names no measurement; modes[i], modes[i].frequencies_hz[k] or "
                         "recordings[i] (indices from 0) expected")
    return m.group(1), int(m.group(2)), None if m.group(3) is None else int(m.group(3))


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
    measurements: typing.Optional[Measurements] = None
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
        structure, recordings)."""
        h = hashlib.sha256(self.path.read_bytes())
        h.update(self.overrides.encode())
        recordings = [r.file for r in (self.measurements.recordings or [])] if self.measurements else []
        for name in [self.robot.model, self.robot.params,
                     None if self.structure == "auto" else self.structure, *recordings]:
            if name:
                h.update(self.file(name).read_bytes())
        return h.hexdigest()


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value} must be a finite number > 0")


def _vector(name: str, values, size: int | None = None) -> None:
    if size is not None and len(values) != size:
        raise ValueError(f"{name} has {len(values)} values; {size} expected")


def _validate_pose(where: str, at: MeasurementPose | None) -> None:
    if at is None:
        raise ValueError(f"{where}.at is missing: give {{joints: [rad, ...]}} or {{s: m along the seam}}")
    if (at.joints is None) == (at.s is None):
        raise ValueError(f"{where}.at must be exactly one of joints (rad) or s (m along the seam)")
    if at.joints is not None and not at.joints:
        raise ValueError(f"{where}.at.joints is empty; one angle per joint (rad) expected")
    if at.s is not None and not at.s >= 0:
        raise ValueError(f"{where}.at.s = {at.s} m must be >= 0")


def _validate_axes(where: str, axes: str) -> None:
    if axes not in ("torch", "world"):
        raise ValueError(f"{where}.axes = {axes!r} does not exist; choose torch or world")


def _validate_measurements(s: Scenario, m: Measurements) -> None:
    """The measurements section (module docstring); ValueError naming the field."""
    tables, recordings = m.modes or [], m.recordings or []
    if not tables and not recordings:
        raise ValueError("measurements has no modes and no recordings; at least one modal table or "
                         "recording expected")
    for i, t in enumerate(tables):
        where = f"measurements.modes[{i}]"
        f = t.frequencies_hz
        if not f:
            raise ValueError(f"{where}.frequencies_hz is empty; one or more frequencies (Hz) expected")
        for k, v in enumerate(f):
            _positive(f"{where}.frequencies_hz[{k}]", v)
        if any(b <= a for a, b in zip(f, f[1:])):
            raise ValueError(f"{where}.frequencies_hz = {f} must increase (they are paired in order with "
                             "the modes the torch sees)")
        if t.damping_ratios is not None:
            _vector(f"{where}.damping_ratios", t.damping_ratios, len(f))
            for k, z in enumerate(t.damping_ratios):
                if not 0 <= z < 1:
                    raise ValueError(f"{where}.damping_ratios[{k}] = {z} must be in [0, 1)")
        if t.directions is not None:
            _vector(f"{where}.directions", t.directions, len(f))
            for k, d in enumerate(t.directions):
                _vector(f"{where}.directions[{k}]", d, 3)
                if not np.linalg.norm(d) > 0:
                    raise ValueError(f"{where}.directions[{k}] = {d} must not be zero")
        _validate_pose(where, t.at)
        _validate_axes(where, t.axes)
    for i, r in enumerate(recordings):
        where = f"measurements.recordings[{i}]"
        if not r.file:
            raise ValueError(f"{where}.file is missing: a CSV t,ax,ay,az expected")
        if not s.file(r.file).is_file():
            raise ValueError(f"{where}.file = {r.file!r}: no such file ({s.file(r.file)})")
        _validate_pose(where, r.at)
        if r.band is not None:
            _vector(f"{where}.band", r.band, 2)
            if not 0 <= r.band[0] < r.band[1]:
                raise ValueError(f"{where}.band = {r.band} Hz: 0 <= low < high expected")
        if r.start is not None and not r.start >= 0:
            raise ValueError(f"{where}.start = {r.start} s must be >= 0")
        if r.max_modes < 1:
            raise ValueError(f"{where}.max_modes = {r.max_modes} must be >= 1")
        _validate_axes(where, r.axes)
    seen: dict[tuple[str, int, int | None], int] = {}
    for n, name in enumerate(m.held_out or []):
        where = f"measurements.held_out[{n}]"
        try:
            kind, i, k = _held_out_name(name)
        except ValueError as err:
            raise ValueError(f"{where} = {err}") from None
        entries = tables if kind == "modes" else recordings
        if i >= len(entries):
            raise ValueError(f"{where} = {name!r}: there {'is' if len(entries) == 1 else 'are'} "
                             f"{len(entries)} {kind} entr{'y' if len(entries) == 1 else 'ies'}")
        if k is not None and k >= len(tables[i].frequencies_hz):
            raise ValueError(f"{where} = {name!r}: modes[{i}] has {len(tables[i].frequencies_hz)} frequencies")
        for key in ((kind, i, k), (kind, i, None)):
            if key in seen:
                raise ValueError(f"{where} = {name!r} is already held out by measurements.held_out[{seen[key]}]")
        if k is None and any(key[:2] == (kind, i) for key in seen):
            first = next(v for key, v in seen.items() if key[:2] == (kind, i))
            raise ValueError(f"{where} = {name!r} overlaps measurements.held_out[{first}]")
        seen[(kind, i, k)] = n
    fitted = sum(1 for i in range(len(recordings)) if m.held_out_modes("recordings", i) is not None)
    for i, t in enumerate(tables):
        held = m.held_out_modes("modes", i)
        fitted += 0 if held is None else len(t.frequencies_hz) - len(held)
    if fitted == 0:
        raise ValueError("measurements.held_out holds out every measured frequency; at least one left "
                         "in the fit expected")
    names: dict[str, int] = {}
    for n, name in enumerate(m.fit or []):
        try:
            parameter_syntax(name)
        except ValueError as err:
            raise ValueError(f"measurements.fit[{n}] = {err}") from None
        if name in names:
            raise ValueError(f"measurements.fit[{n}] = {name!r} is measurements.fit[{names[name]}] again")
        names[name] = n
    if m.fit is not None and not m.fit:
        raise ValueError("measurements.fit is empty; name one or more parameters, or leave it out "
                         "(chosen by the misfit)")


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
    if s.measurements is not None:
        _validate_measurements(s, s.measurements)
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

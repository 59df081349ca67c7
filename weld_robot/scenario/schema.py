"""The scenario's schema: one frozen tree of typed dataclasses, units in each field's comment.

A scenario file names the robot, its flexible structure, the seam, the limits and the optimiser's
bounds; the same tree holds how it is simulated (``simulation``), how finely (``fidelity``: the
path tables, and the stepping of the fast diagram) and what the plan compensates
(``compensation``).  Every value lives in one place here; ``--set KEY=VALUE`` sets any of them
(:func:`weld_robot.scenario.load.load_scenario`).  Lists are tuples: nothing in the tree changes
after it is loaded (a variant is a new tree, :func:`weld_robot.scenario.load.with_overrides`).

    robot:      model (URDF/SDF, relative to the file), frame (the torch frame), q_start (rad),
                gravity (m/s^2), params (optional: the welding robot's parameter file, which adds
                its parallelogram links, drive map and Table 2 drives), tool {mass, centre_of_mass,
                inertia, tcp} (the payload on frame and the TCP the seam is written for),
                package_path (folders of ROS packages)
    structure:  auto (generated from the model: weld_robot.flex.generate) or a structure file
    material, drive_defaults, bearing_defaults: for an auto structure and for drives the model
                file does not describe
    drives:     per joint {joint, gear_ratio, rotor_inertia, motor_damping, servo_stiffness,
                reducer_stiffness, reducer_damping}; drive_defaults for the fields and joints left out
    seam:       segments (line: {to}; arc: {via, to} through three points, or {radius,
                centre_hint, to | to_joints, length}), blend_radius (m), orientation (fixed |
                interpolate), weave {amplitude, wavelength} (m)
    limits:     per joint velocity (rad/s), acceleration (rad/s^2), torque (N m, motor side);
                position limits come from the model file
    bounds:     lower, upper: [v_max m/s, a_max m/s^2, j_max m/s^3] along the seam
    measurements: optional, what the robot's modes were measured to be (weld_robot.scenario.validate);
                only the calibration reads it
    compensation: mode (none | static | dynamic), plan_stiffness_scale (-)
    simulation: the reference diagram's controller and tracking, the plant's step, the hold after
                the stop (s), the structure's Newmark step (s)
    fidelity:   tables (grid points of the path tables, Ritz modes) and stepping (the fast diagram's
                pieces, stepped coordinates and exact integrals)
    program:    optional, a weld program: home (rad), welds (each a start pose in joints, a seam in
                the grammar above, travel_speed m/s, approach and retract m, arc_on_tolerance_mm,
                dwell_start and dwell_end s), the air moves' law and scale, the approach and
                retract moves' law and limits, the welds' ramp; limits.jerk (rad/s^3) with it
"""
from __future__ import annotations

import dataclasses as dc
import hashlib
import json
import math
import typing
from pathlib import Path

import numpy as np

_NAN = math.nan


@dc.dataclass(frozen=True)
class ToolSpec:
    """The payload on robot.frame and the TCP (weld_robot.robot.tool): given in that frame."""
    mass: float = 0.0                                            # kg
    centre_of_mass: tuple[float, ...] = (0.0, 0.0, 0.0)          # m, in robot.frame
    inertia: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # kg m^2 about the com: ixx iyy izz ixy ixz iyz
    tcp: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)      # m, rad: x y z roll pitch yaw of the TCP in robot.frame


@dc.dataclass(frozen=True)
class RobotSpec:
    model: str = ""
    frame: str = ""
    q_start: tuple[float, ...] = ()                          # rad
    gravity: float = _NAN                                    # m/s^2
    params: typing.Optional[str] = None                      # the welding robot's parameters file
    tool: typing.Optional[ToolSpec] = None                   # payload and TCP on frame (the seam is the TCP's)
    package_path: typing.Optional[tuple[str, ...]] = None    # folders of ROS packages (package:// URIs), relative to the file


@dc.dataclass(frozen=True)
class Material:
    youngs_modulus: float = _NAN     # Pa
    shear_modulus: float = _NAN      # Pa
    density: float = _NAN            # kg/m^3
    rayleigh_alpha: float = 0.0      # 1/s
    rayleigh_beta: float = 2.0e-4    # s


@dc.dataclass(frozen=True)
class DriveDefaults:
    gear_ratio: float = _NAN         # -
    rotor_inertia: float = _NAN      # kg m^2
    motor_damping: float = _NAN      # N m s/rad
    servo_stiffness: float = _NAN    # N m/rad
    reducer_stiffness: float = _NAN  # N m/rad
    reducer_damping: float = _NAN    # N m s/rad


@dc.dataclass(frozen=True)
class DriveSpec:
    """One joint's drive; a field left out comes from the model file or drive_defaults."""
    joint: str = ""                  # the joint's name in the model file
    gear_ratio: float = _NAN         # -
    rotor_inertia: float = _NAN      # kg m^2, motor side
    motor_damping: float = _NAN      # N m s/rad, motor shaft
    servo_stiffness: float = _NAN    # N m/rad, motor shaft
    reducer_stiffness: float = _NAN  # N m/rad, output side
    reducer_damping: float = _NAN    # N m s/rad


@dc.dataclass(frozen=True)
class BearingDefaults:
    stiffness_translation: float = 5.0e8   # N/m: a crossed-roller bearing's radial/axial order
    stiffness_tilt: float = 1.0e7          # N m/rad
    damping_translation: float = 500.0     # N s/m (the paper's Table 3)
    damping_rotation: float = 700.0        # N m s/rad (the paper's Table 3)


@dc.dataclass(frozen=True)
class LineSpec:
    to: tuple[float, ...] = ()                              # m


@dc.dataclass(frozen=True)
class ArcSpec:
    to: typing.Optional[tuple[float, ...]] = None           # m, the end point
    via: typing.Optional[tuple[float, ...]] = None          # m, a point on the arc
    to_joints: typing.Optional[tuple[float, ...]] = None    # rad: the end is the torch at these joints
    radius: typing.Optional[float] = None                   # m, with centre_hint instead of via
    centre_hint: typing.Optional[tuple[float, ...]] = None  # m, fixes the plane and side
    length: typing.Optional[float] = None                   # m, go this far along the circle


@dc.dataclass(frozen=True)
class SegmentSpec:
    line: typing.Optional[LineSpec] = None
    arc: typing.Optional[ArcSpec] = None


@dc.dataclass(frozen=True)
class WeaveSpec:
    amplitude: float = _NAN      # m
    wavelength: float = _NAN     # m


@dc.dataclass(frozen=True)
class SeamSpec:
    segments: tuple[SegmentSpec, ...] = ()
    blend_radius: float = 0.0            # m
    orientation: str = "fixed"           # fixed | interpolate
    weave: typing.Optional[WeaveSpec] = None


@dc.dataclass(frozen=True)
class LimitsSpec:
    velocity: tuple[float, ...] = ()       # rad/s
    acceleration: tuple[float, ...] = ()   # rad/s^2
    torque: tuple[float, ...] = ()         # N m, motor side
    jerk: typing.Optional[tuple[float, ...]] = None   # rad/s^3: the air moves' (a program needs it; the seam's laws do not)


@dc.dataclass(frozen=True)
class BoundsSpec:
    lower: tuple[float, ...] = ()          # v_max m/s, a_max m/s^2, j_max m/s^3
    upper: tuple[float, ...] = ()


@dc.dataclass(frozen=True)
class MeasurementPose:
    """Where a measurement was made: exactly one of ``joints`` or ``s``."""
    joints: typing.Optional[tuple[float, ...]] = None   # rad, one per joint
    s: typing.Optional[float] = None                    # m along the seam from its start (IK from q_start)


@dc.dataclass(frozen=True)
class ModalTable:
    frequencies_hz: tuple[float, ...] = ()                                # Hz, increasing
    at: typing.Optional[MeasurementPose] = None
    damping_ratios: typing.Optional[tuple[float, ...]] = None             # -, one per frequency
    directions: typing.Optional[tuple[tuple[float, ...], ...]] = None     # (3,) per frequency, sensor axes
    axes: str = "torch"                                                   # the sensor's axes: torch | world


@dc.dataclass(frozen=True)
class RecordingSpec:
    file: str = ""                                     # CSV t,ax,ay,az (s, m/s^2), relative to the scenario
    at: typing.Optional[MeasurementPose] = None
    band: typing.Optional[tuple[float, ...]] = None    # Hz, [low, high]: where modes are sought
    start: typing.Optional[float] = None               # s, the start of the free decay
    max_modes: int = 4                                 # at most this many modes identified
    axes: str = "torch"                                # the sensor's axes: torch | world


@dc.dataclass(frozen=True)
class Measurements:
    modes: typing.Optional[tuple[ModalTable, ...]] = None
    recordings: typing.Optional[tuple[RecordingSpec, ...]] = None
    held_out: typing.Optional[tuple[str, ...]] = None  # modes[i], modes[i].frequencies_hz[k], recordings[i]
    fit: typing.Optional[tuple[str, ...]] = None       # parameter names (weld_robot.flex.parameter_names)

    def held_out_modes(self, kind: str, i: int) -> set[int] | None:
        """What ``held_out`` keeps out of entry ``i`` of ``kind`` (modes | recordings): None when
        the whole entry, else the indices of its frequencies (empty: none)."""
        from weld_robot.scenario.validate import held_out_name
        out: set[int] = set()
        for name in self.held_out or ():
            k, j, f = held_out_name(name)
            if k == kind and j == i:
                if f is None:
                    return None
                out.add(f)
        return out


#: deflection compensation modes (weld_robot.evaluation.plan.compensated)
COMPENSATION = ("none", "static", "dynamic")


@dc.dataclass(frozen=True)
class CompensationConfig:
    """What the plan commands against the torch's deflection: nothing ("none"), the seam minus
    the predicted static gravity sag ("static"), and also a joint feed-forward against the
    quasi-static deflection under the motion's load ("dynamic"); planned on the structure
    ``plan_stiffness_scale`` times as stiff (what a model that is off by that leaves); with the
    feed-forward, a law whose jerk jumps is averaged over ``feedforward_window`` s so that the
    commanded joint rates have no steps (weld_robot.along_path.feedforward)."""
    mode: str = "none"                   # none | static | dynamic
    plan_stiffness_scale: float = 1.0    # -
    feedforward_window: float = 0.04     # s, the moving averages a dynamically compensated law follows


@dc.dataclass(frozen=True)
class ControllerConfig:
    """The synchronous controller (paper Sec 2.2, Eq 9: CLIK)."""
    kp: float = 20.0                  # 1/s, pose-error gain: the torch error decays as exp(-kp t)
    kv: float = 20.0                  # 1/s, k_v of Eq 9b (kv = kp: qddot_cmd is the derivative of qdot_cmd)
    period: float = 0.002             # s, its discrete update period
    singular_threshold: float = 0.02  # -, smallest singular value of J below which damping starts
    max_damping: float = 0.05         # -, the damped least squares' lambda at a singularity


TRACKING_GAINS = ("drives", "fixed")


@dc.dataclass(frozen=True)
class TrackingConfig:
    """Drake's InverseDynamicsController driving the plant to the command."""
    gains: str = "drives"  # drives: the loop is the structure's servo (kp_i M_ii(q_start) = the reflected servo
                           # stiffness, kd likewise with its damping); fixed: kp, kd below
    kp: float = 400.0      # 1/s^2, fixed joint position gain (and the tracking diagram's, which has no structure)
    kd: float = 40.0       # 1/s, fixed joint velocity gain


STRUCTURE_ACCELERATION = ("plant", "command")


@dc.dataclass(frozen=True)
class SimulationConfig:
    """How the diagrams are simulated."""
    controller: ControllerConfig = dc.field(default_factory=ControllerConfig)
    tracking: TrackingConfig = dc.field(default_factory=TrackingConfig)
    plant_time_step: float = 0.001   # s, discrete MultibodyPlant step
    hold: float = 1.0                # s simulated after the motion ends (the residual vibration's window)
    structure_acceleration: str = "plant"   # the rigid joint acceleration the reference's structure is loaded
                                            # with: the plant's own (its discrete step's, which holds the
                                            # drives' transients), or the CLIK's zero-order-held command
    reference_flex_dt: float = 5e-4  # s, the reference diagram's Newmark step of the full structure


@dc.dataclass(frozen=True)
class TableSettings:
    """The path tables: what is tabulated once per plan."""
    grid: int = 401              # rigid path-table points
    flex_grid: int = 41          # structure path-table points
    modes: int = 10              # modes per configuration in the Ritz basis


@dc.dataclass(frozen=True)
class SteppingSettings:
    """The fast diagram's fidelity: how the structure is stepped and sampled, and what it
    integrates exactly (a plan is tabulated for one of these: weld_robot.evaluation.plan.restep)."""
    flex_step: float = 0.32      # s, the fast diagram's Drake step (the structure's update period)
    samples: int = 64            # pieces of each step: the structure is frozen, stepped and reported on each
    stepped: typing.Optional[int] = None   # Ritz coordinates stepped, the rest condensed statically (None: the
                                           # default, those below weld_robot.along_path.stepping.STEPPED_CUTOFF_HZ)
    log_every: int = 1           # the fast diagram logs every log_every steps
    drive_step: float = 0.04     # s: the drives (energy, Eq 58's constraints) are evaluated at most this far
                                 # apart, 16 times in each of the law's pieces at least and at its breakpoints
                                 # (0: at the structure's pieces; weld_robot.along_path.rigid.drive_samples)
    ringing: bool = True         # the structure integrates the cruise and residual RMS and Eq 57 exactly
                                 # over its pieces (false: the trapezoid of the samples)
    eq57_integrals: bool = True  # with ringing, Eq 57's too (false: Eq 57 from the samples)

    @property
    def piece(self) -> float:
        """s, the structure's piece: it is frozen, stepped exactly and sampled every piece."""
        return self.flex_step / self.samples

    def describe(self) -> str:
        """One phrase: the pieces, the Drake step, the stepped coordinates and the integrals."""
        return (f"{self.piece * 1e3:g} ms pieces ({self.samples} to a {self.flex_step * 1e3:g} ms step), "
                f"{self.stepped or 'the default'} Ritz coordinates stepped, "
                + ("RMS from the samples" if not self.ringing else "RMS integrated exactly over the pieces"
                   + ("" if self.eq57_integrals else ", Eq 57 from the samples")))


@dc.dataclass(frozen=True)
class FidelityConfig:
    """How finely a plan is tabulated and stepped (the experiments' defaults; an optimisation
    problem's stepping is the step guard's choice: weld_robot.evaluation.fidelity)."""
    tables: TableSettings = dc.field(default_factory=TableSettings)
    stepping: SteppingSettings = dc.field(default_factory=SteppingSettings)


@dc.dataclass(frozen=True)
class WeldSpec:
    """One weld of a program: its seam from the torch's pose at ``start``, laid at
    ``travel_speed``, with the approach onto its start and the retract from its end along the
    torch's axis (weld_robot.evaluation.program_plan)."""
    start: tuple[float, ...] = ()           # rad: the torch's pose at these joints is the seam's start
    seam: SeamSpec = dc.field(default_factory=SeamSpec)   # the segment grammar of ``seam``, from that pose
    travel_speed: float = _NAN              # m/s along the seam, the welding procedure's
    approach: float = 0.02                  # m along the torch's axis onto the seam's start
    retract: float = 0.02                   # m along the torch's axis away from the seam's end
    arc_on_tolerance_mm: float = 0.1        # mm: the torch within this of the seam's start before the arc strikes
    dwell_start: float = 0.0                # s with the arc on at the start before the torch moves
    dwell_end: float = 0.0                  # s with the arc on at the end (crater fill)


@dc.dataclass(frozen=True)
class AirMoves:
    """The joint-space moves between welds: the law along the line in joint space (ruckig:
    Ruckig's time-optimal jerk-limited move; a family of weld_robot.trajectory.families timed by
    its limits; best: the one that reaches a settled torch first) and the fraction of the joint
    limits it moves at (none: the largest that holds Eq 58's torques)."""
    law: str = "best"                       # best | ruckig | a family timed by (v_max, a_max, j_max)
    scale: typing.Optional[tuple[float, ...]] = None   # -, (velocity, acceleration, jerk) fractions of the limits, in (0, 1]


@dc.dataclass(frozen=True)
class LineMoves:
    """The approach and retract moves along the torch's axis: a law and its limits."""
    law: str = "synced_double_s"            # a family timed by (v_max, a_max, j_max)
    v_max: float = 0.05                     # m/s
    a_max: float = 0.25                     # m/s^2
    j_max: float = 2.5                      # m/s^3


@dc.dataclass(frozen=True)
class WeldRamp:
    """How a weld reaches its travel speed: a law with the travel speed as its v_max."""
    law: str = "double_s"                   # a family timed by (v_max, a_max, j_max)
    a_max: float = 0.05                     # m/s^2
    j_max: float = 0.5                      # m/s^3


@dc.dataclass(frozen=True)
class ProgramSpec:
    """A weld program: from ``home`` through the welds in order and back (air moves, approach,
    the settle before the arc, the weld at travel speed, retract)."""
    home: tuple[float, ...] = ()            # rad
    welds: tuple[WeldSpec, ...] = ()
    air: AirMoves = dc.field(default_factory=AirMoves)
    lines: LineMoves = dc.field(default_factory=LineMoves)
    ramp: WeldRamp = dc.field(default_factory=WeldRamp)
    tables: TableSettings = dc.field(default_factory=lambda: TableSettings(grid=101, flex_grid=11))   # the welds'


def file_label(path: str | Path) -> str:
    """A file as messages name it: relative to the working folder where it lies under it, else
    absolute."""
    p = Path(path).resolve()
    try:
        return str(p.relative_to(Path.cwd()))
    except ValueError:
        return str(p)


@dc.dataclass(frozen=True)
class Scenario:
    """A scenario file's content (see the module docstring), with the file it came from and the
    overrides applied to it (neither is read from the file)."""
    robot: RobotSpec = dc.field(default_factory=RobotSpec)
    structure: str = "auto"
    material: typing.Optional[Material] = None
    drive_defaults: typing.Optional[DriveDefaults] = None
    drives: typing.Optional[tuple[DriveSpec, ...]] = None
    bearing_defaults: BearingDefaults = dc.field(default_factory=BearingDefaults)
    seam: SeamSpec = dc.field(default_factory=SeamSpec)
    limits: LimitsSpec = dc.field(default_factory=LimitsSpec)
    bounds: BoundsSpec = dc.field(default_factory=BoundsSpec)
    measurements: typing.Optional[Measurements] = None
    compensation: CompensationConfig = dc.field(default_factory=CompensationConfig)
    simulation: SimulationConfig = dc.field(default_factory=SimulationConfig)
    fidelity: FidelityConfig = dc.field(default_factory=FidelityConfig)
    program: typing.Optional[ProgramSpec] = None
    source: str = dc.field(default=".", metadata={"yaml": False})        # the file, absolute
    overrides: str = dc.field(default="", metadata={"yaml": False})      # JSON of the overrides applied

    @property
    def path(self) -> Path:
        """The file the scenario was loaded from."""
        return Path(self.source)

    @property
    def label(self) -> str:
        """The file as messages name it (:func:`file_label`)."""
        return file_label(self.source)

    def blame(self, message: str) -> str:
        """Where an error ``message`` about this scenario lies: its file (:attr:`label`), and the
        override that set the field the message names when one did."""
        from weld_robot.typed_yaml import blamed
        return blamed(self.label, message, self._overrides())

    def error(self, message: str) -> ValueError:
        """A one-line error about this scenario: ``"<where (:meth:`blame`)>: <message>"``."""
        return ValueError(f"{self.blame(message)}: {message}")

    def unblamed(self, text: str) -> str:
        """``text`` without the prefix :meth:`error` gave it (for a message said again inside another)."""
        from weld_robot.typed_yaml import blamed
        for where in [self.label] + [blamed(self.label, key, {key: value}) for key, value in self._overrides().items()]:
            if text.startswith(where + ": "):
                return text[len(where) + 2:]
        return text

    def _overrides(self) -> dict:
        return json.loads(self.overrides) if self.overrides else {}

    def file(self, name: str) -> Path:
        """A file the scenario names, relative to the scenario's folder."""
        p = Path(name)
        return p if p.is_absolute() else self.path.parent / p

    @property
    def q_start(self) -> np.ndarray:
        """robot.q_start (n,) rad."""
        return np.array(self.robot.q_start, float)

    def digest(self) -> str:
        """sha256 of the scenario file, its overrides and every file it names (model, parameters,
        structure, recordings)."""
        h = hashlib.sha256(self.path.read_bytes())
        h.update(self.overrides.encode())
        recordings = [r.file for r in (self.measurements.recordings or ())] if self.measurements else []
        for name in [self.robot.model, self.robot.params,
                     None if self.structure == "auto" else self.structure, *recordings]:
            if name:
                h.update(self.file(name).read_bytes())
        return h.hexdigest()

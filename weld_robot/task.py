"""A scenario made concrete: the robot's dynamics, its structure, the seam as a pose path, the
joint limits and the optimiser's bounds.  What a plan (weld_robot.evaluation.plan), the studies
and the tracking diagram take."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.flex.generate import generate_structure
from weld_robot.flex.parameters import check_disjoint, structure_parameter
from weld_robot.flex.structure import Structure, load_structure
from weld_robot.flex.tool import with_tool
from weld_robot.robot.dynamics import RobotDynamics, arm_dynamics, weld_robot_dynamics
from weld_robot.robot.kinematics import IKError
from weld_robot.robot.params import load_params
from weld_robot.scenario import Scenario, load_scenario
from weld_robot.scenario.validate_robot import tool_of
from weld_robot.trajectory.path import ArcPath, Circle, Line, PosePath, round_corners


@dc.dataclass(frozen=True)
class JointLimits:
    """Eq 58's limits per joint (n,): position range from the model (rad), velocity rad/s,
    acceleration rad/s^2, motor-side torque N m."""
    lower: np.ndarray
    upper: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    torque: np.ndarray


@dc.dataclass(frozen=True, eq=False)
class Task:
    """A scenario built: its robot's dynamics, structure, seam (a pose path from the torch at
    ``q_start``) and Eq 58's limits.  The optimiser's bounds stay the scenario's (``bounds``)."""
    scenario: Scenario
    dyn: RobotDynamics
    structure: Structure
    path: PosePath
    q_start: np.ndarray
    limits: JointLimits

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The scenario's bounds (lower, upper) of (v_max m/s, a_max m/s^2, j_max m/s^3)."""
        b = self.scenario.bounds
        return np.array(b.lower, float), np.array(b.upper, float)


def robot_dynamics(s: Scenario) -> RobotDynamics:
    """The scenario's robot: its model with the tool on robot.frame, its drives (per joint, then
    the defaults), its package paths."""
    r = s.robot
    model = s.file(r.model)
    tool = tool_of(s)
    try:
        if r.params:
            return weld_robot_dynamics(load_params(s.file(r.params)), model, r.frame, tool=tool)
        return arm_dynamics(model, r.frame, r.gravity, s.drive_defaults, s.drives or (), tool=tool,
                            package_paths=[s.file(p) for p in r.package_path or ()])
    except ValueError as err:
        if "frame" in str(err) and "is not in" in str(err):
            raise ValueError(f"robot.frame = {r.frame!r} is not a frame of {r.model} "
                             f"({str(err).split('frames: ', 1)[-1]})") from None
        raise


def seam_path(s: Scenario, dyn: RobotDynamics, q_start: np.ndarray) -> PosePath:
    """The seam of ``s`` from the torch pose at ``q_start`` (see weld_robot.scenario)."""
    arm = dyn.arm
    X0 = arm.pose(arm.context(q_start))
    seam = s.seam
    segments, p, X_end = [], X0.translation(), None
    arcs = []
    for i, seg in enumerate(seam.segments):
        where = f"seam.segments[{i}]"
        points = {"line.to": seg.line.to} if seg.line is not None else {
            f"arc.{k}": getattr(seg.arc, k) for k in ("via", "to") if getattr(seg.arc, k) is not None}
        for name, point in points.items():
            note = arm.reach_note(np.asarray(point, float))
            if note:
                raise ValueError(f"{where}.{name} = {list(point)} m is not reachable{note}")
        try:
            if seg.line is not None:
                segments.append(Line(p, seg.line.to))
            elif seg.arc.via is not None:
                segments.append(Circle.through(p, seg.arc.via, seg.arc.to))
            else:
                a = seg.arc
                from pydrake.math import RigidTransform
                X_to = (arm.pose(arm.context(np.asarray(a.to_joints, float))) if a.to_joints is not None
                        else RigidTransform(X0.rotation(), np.asarray(a.to, float)))
                here = RigidTransform(X0.rotation(), p)
                arc = ArcPath(here, X_to, a.radius, a.centre_hint, a.length)
                arcs.append(arc)
                segments.append(arc.segments[0])
                if a.to_joints is not None:
                    X_end = X_to
        except ValueError as err:
            raise ValueError(f"{where}: {err}") from None
        p = segments[-1].frame(segments[-1].length)[0]
    interpolate = seam.orientation == "interpolate"
    weave = None if seam.weave is None else (seam.weave.amplitude, seam.weave.wavelength)
    if (len(segments) == 1 and arcs and interpolate and weave is None
            and np.allclose(arcs[0].X_start.translation(), X0.translation())):
        return ArcPath(X0, X_end, seam.segments[0].arc.radius, seam.segments[0].arc.centre_hint,
                       seam.segments[0].arc.length)
    segments = round_corners(segments, seam.blend_radius)
    path = PosePath(segments, X0.rotation().matrix(),
                    X_end.rotation().matrix() if interpolate else None, weave)
    if weave is not None:
        path.position(np.linspace(0.0, path.length, 200))      # refuses a weave with no direction
    return path


def check_measurements(s: Scenario, dyn: RobotDynamics, structure: Structure, path: PosePath) -> None:
    """What load_scenario cannot check of the measurements section without the robot: each
    pose's joint count and limits, each s within the seam, each fitted parameter in the
    structure and no two on one component.  ValueError naming the field."""
    m = s.measurements
    if m is None:
        return
    n, lo, hi = dyn.n, dyn.arm.q_lower, dyn.arm.q_upper
    entries = [(f"measurements.modes[{i}]", t.at) for i, t in enumerate(m.modes or [])]
    entries += [(f"measurements.recordings[{i}]", r.at) for i, r in enumerate(m.recordings or [])]
    for where, at in entries:
        if at.joints is not None:
            q = np.asarray(at.joints, float)
            if q.shape != (n,):
                raise ValueError(f"{where}.at.joints has {q.size} values; the arm in {s.robot.model} has {n} joints")
            bad = np.flatnonzero((q < lo) | (q > hi))
            if bad.size:
                k = bad[0]
                raise ValueError(f"{where}.at.joints[{k}] = {q[k]} rad is outside joint {k + 1}'s limits "
                                 f"[{lo[k]:.4g}, {hi[k]:.4g}] rad")
        elif at.s > path.length:
            raise ValueError(f"{where}.at.s = {at.s} m is beyond the seam's end (its length is {path.length:.4g} m)")
    params = []
    for k, name in enumerate(m.fit or []):
        try:
            params.append(structure_parameter(name, structure))
        except ValueError as err:
            raise ValueError(f"measurements.fit[{k}]: {err}") from None
    try:
        check_disjoint(params)
    except ValueError as err:
        raise ValueError(f"measurements.fit: {err}") from None


def scenario_structure(s: Scenario, dyn: RobotDynamics) -> Structure:
    """The structure the scenario names (a file, or generated for ``structure: auto``), without
    its tool (:func:`weld_robot.flex.tool.with_tool` adds it)."""
    if s.structure == "auto":
        if s.drive_defaults is None and not s.drives:
            raise ValueError("drive_defaults is missing: structure auto needs it (or drives for every joint)")
        return generate_structure(dyn, s.material, s.drive_defaults, s.bearing_defaults, s.drives or ())
    return load_structure(s.file(s.structure))


def build_task(scenario: Scenario | str) -> Task:
    """Everything a scenario describes, built and checked (IK along the seam is the path
    tables' job: :func:`weld_robot.along_path.rigid.rigid_tables`).

    Raises:
        ValueError: one line naming the scenario's field, the value and why.
    """
    s = load_scenario(scenario) if not isinstance(scenario, Scenario) else scenario
    try:
        dyn = robot_dynamics(s)
        n = dyn.n
        q0 = s.q_start
        if q0.shape != (n,):
            raise ValueError(f"robot.q_start has {q0.size} values; the arm in {s.robot.model} has {n} joints")
        lo, hi = dyn.arm.q_lower, dyn.arm.q_upper
        bad = np.flatnonzero((q0 < lo) | (q0 > hi))
        if bad.size:
            k = bad[0]
            raise ValueError(f"robot.q_start[{k}] = {q0[k]} rad is outside joint {k + 1}'s limits "
                             f"[{lo[k]:.4g}, {hi[k]:.4g}] rad")
        for name in ("velocity", "acceleration", "torque"):
            if len(getattr(s.limits, name)) != n:
                raise ValueError(f"limits.{name} has {len(getattr(s.limits, name))} values; the arm has {n} joints")
        structure = with_tool(scenario_structure(s, dyn), dyn, dyn.tool)
        path = seam_path(s, dyn, q0)
        check_measurements(s, dyn, structure, path)
    except (ValueError, IKError) as err:
        raise s.error(str(err)) from None
    limits = JointLimits(lo, hi, np.array(s.limits.velocity, float), np.array(s.limits.acceleration, float),
                         np.array(s.limits.torque, float))
    return Task(s, dyn, structure, path, q0, limits)

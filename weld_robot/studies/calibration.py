"""A scenario's structure calibrated to its measurements (the ``measurements`` section,
weld_robot.scenario): each measurement's pose made concrete (joints as given, or IK along the seam
to ``s``), each recording's modes identified (weld_robot.identification.modes), the modal
tables taken as they are, and the fit of weld_robot.flex.fit.  What experiments/calibrate.py and
modal_validation.py --calibrate compute; weld_robot.reports.calibration writes it.

A recording's identified modes are sorted by frequency and paired with the model's by frequency
and direction (MAC); a modal table's frequencies in order with the modes the torch sees, or by
direction when it gives them.  The sensor's axes are the torch frame's at the pose (``axes:
torch``, the default) or the world's.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.flex.fit import StructureFit, fit_structure
from weld_robot.flex.pairing import MeasuredModes
from weld_robot.flex.parameters import structure_parameter
from weld_robot.flex.structure import Structure
from weld_robot.identification.modes import IdentifiedMode, identify_modes
from weld_robot.identification.recording import read_recording
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.robot.kinematics import IKError
from weld_robot.scenario import MeasurementPose, Scenario
from weld_robot.task import Task

IK_STEP = 0.002          # m: the IK to a pose along the seam walks from its start in steps this long


@dc.dataclass(frozen=True, eq=False)
class Measurement:
    """One entry of the measurements section made concrete: ``label`` (``modes[i]`` or
    ``recordings[i]``), the configuration ``q`` (n,) rad, ``s`` (m along the seam, when the pose
    was given so), the recording's file (absolute) and the modes identified in it (strongest
    first, as identify_modes gives them), and the modes as the fit takes them."""
    label: str
    q: np.ndarray
    s: float | None
    file: str | None
    identified: list[IdentifiedMode] | None
    modes: MeasuredModes


NEAR_BOUND = 1.5           # a fitted value within this factor of a bound is named when a fit fails


def _nearest_bound(parameters) -> str:
    """" (the nearest: NAME at x1.06 of its lower bound)" for the parameter nearest a bound (as a
    factor) when within NEAR_BOUND of it, else ""."""
    near = [(p.value / p.lower, "lower", p) for p in parameters if p.lower > 0] + \
           [(p.upper / p.value, "upper", p) for p in parameters if p.value > 0]
    if not near:
        return ""
    factor, side, p = min(near, key=lambda x: x[0])
    if factor > NEAR_BOUND:
        return ""
    return f" (the nearest: {p.name} at x{factor if side == 'lower' else 1 / factor:.3g} of its {side} bound)"


@dc.dataclass(frozen=True, eq=False)
class Calibration:
    """The scenario, its measurements and the fit."""
    scenario: Scenario
    measurements: list[Measurement]
    fit: StructureFit

    def verdict(self, tolerance: float = 0.05) -> tuple[bool, str]:
        """(passed, one line): every fitted frequency within ``tolerance`` (relative) and every
        held-out one within twice that; else the worst miss and the parameters at a bound."""
        worst, excess = None, 0.0
        for m in self.fit.modes:
            limit = tolerance if m.role == "fitted" else 2 * tolerance
            if abs(m.relative_error) / limit > excess:
                worst, excess = m, abs(m.relative_error) / limit
        bound = [p.name for p in self.fit.parameters if p.at_bound]
        if worst is None or excess <= 1.0:
            return True, (f"every fitted frequency within {tolerance:.1%} and every held-out one within "
                          f"{2 * tolerance:.1%}")
        limit = tolerance if worst.role == "fitted" else 2 * tolerance
        return False, (f"the calibrated model misses {worst.label}[{worst.index}] ({worst.role}, measured "
                       f"{worst.measured_hz:.4g} Hz) by {worst.relative_error:+.1%}, beyond {limit:.1%}; "
                       + (f"{', '.join(bound)} at {'its bound' if len(bound) == 1 else 'their bounds'}"
                          if bound else "no parameter at a bound" + _nearest_bound(self.fit.parameters))
                       + "; calibration.json says more (no calibrated scenario written)")

    def suggested_drive_defaults(self) -> dict[str, float] | None:
        """For an auto structure rescaled before the fit: the drive_defaults' servo and reducer
        stiffness that start where the fit started (N m/rad), else None."""
        d = self.scenario.drive_defaults
        if self.fit.start_scale == 1.0 or self.scenario.structure != "auto" or d is None:
            return None
        k = self.fit.start_scale
        return {"servo_stiffness": d.servo_stiffness * k, "reducer_stiffness": d.reducer_stiffness * k}


def configuration_at(task: Task, s: float) -> np.ndarray:
    """The joints (n,) rad that put the torch at ``s`` m along the task's seam: IK from
    ``q_start`` in steps of at most IK_STEP, each seeded by the last (the branch the path
    tables follow)."""
    path, arm = task.path, task.dyn.arm
    ctx = task.dyn.plant.CreateDefaultContext()
    q = task.q_start.copy()
    for si in np.linspace(0.0, s, max(2, int(np.ceil(s / IK_STEP)) + 1))[1:]:
        q = arm.ik(path.pose(float(si)), q, context=ctx)
    return q


def _configuration(task: Task, at: MeasurementPose, where: str) -> tuple[np.ndarray, float | None]:
    if at.joints is not None:
        return np.asarray(at.joints, float), None
    try:
        return configuration_at(task, float(at.s)), float(at.s)
    except IKError as err:
        raise ValueError(f"{where}.at.s = {at.s} m: {err}") from None


def _sensor_rotation(dyn: RobotDynamics, q: np.ndarray, axes: str) -> np.ndarray:
    """The sensor's axes in the world frame (3, 3), columns x, y, z."""
    if axes == "world":
        return np.eye(3)
    return dyn.arm.pose(dyn.arm.context(q)).rotation().matrix()


def measurements_of(task: Task, dyn: RobotDynamics | None = None) -> list[Measurement]:
    """The task's measurements made concrete, in the order modes, recordings (ValueError naming
    the entry when a recording cannot be read or identified, or a pose along the seam cannot be
    reached).  ``dyn``: the robot whose torch frame gives the sensor's axes (default the task's)."""
    s, dyn = task.scenario, dyn or task.dyn
    m = s.measurements
    if m is None:
        raise ValueError("measurements is missing: a calibration needs modal tables or recordings")
    out = []
    for i, t in enumerate(m.modes or []):
        label = f"modes[{i}]"
        q, s_m = _configuration(task, t.at, f"measurements.{label}")
        held = m.held_out_modes("modes", i)
        fitted = [held is not None and k not in held for k in range(len(t.frequencies_hz))]
        out.append(Measurement(label, q, s_m, None, None, MeasuredModes(
            label, q, t.frequencies_hz, fitted, t.damping_ratios, t.directions, _sensor_rotation(dyn, q, t.axes))))
    for i, r in enumerate(m.recordings or []):
        label = f"recordings[{i}]"
        where = f"measurements.{label}"
        q, s_m = _configuration(task, r.at, where)
        path = s.file(r.file)
        try:
            rec = read_recording(path)
            found = identify_modes(rec.t, rec.acceleration, max_modes=r.max_modes,
                                   band=None if r.band is None else tuple(r.band), start=r.start)
        except ValueError as err:
            raise ValueError(f"{where}: {err}") from None
        ascending = sorted(found, key=lambda x: x.frequency_hz)
        fitted = m.held_out_modes("recordings", i) is not None
        out.append(Measurement(label, q, s_m, str(path.resolve()), found, MeasuredModes(
            label, q, [x.frequency_hz for x in ascending], fitted, [x.damping_ratio for x in ascending],
            [x.direction for x in ascending], _sensor_rotation(dyn, q, r.axes))))
    return out


def calibrate_task(task: Task, dyn: RobotDynamics | None = None, structure: Structure | None = None,
                   starts: int = 4, seed: int = 0) -> Calibration:
    """Fit the task's structure (or ``structure``, on ``dyn``) to its measurements: the
    parameters its ``measurements.fit`` names, or those chosen by the misfit
    (weld_robot.flex.fit's stepwise selection).

    Raises:
        ValueError: one line, ``"<scenario>: measurements...: ..."``.
    """
    s = task.scenario
    dyn, structure = dyn or task.dyn, structure or task.structure
    try:
        measured = measurements_of(task, dyn)
        params = None
        if s.measurements.fit:
            params = []
            for k, name in enumerate(s.measurements.fit):
                try:
                    params.append(structure_parameter(name, structure))
                except ValueError as err:
                    raise ValueError(f"measurements.fit[{k}]: {err}") from None
        try:
            fit = fit_structure(dyn, structure, [x.modes for x in measured], params, starts=starts, seed=seed)
        except ValueError as err:
            raise ValueError(f"measurements: {err}") from None
    except ValueError as err:
        raise s.error(str(err)) from None
    return Calibration(s, measured, fit)

"""What a scenario must satisfy beyond its schema (:mod:`weld_robot.scenario.schema`): every
check that needs no robot, each raising ``ValueError`` with one line naming the field, the value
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
import math
import re

import numpy as np

from weld_robot.flex.parameter_names import parameter_syntax
from weld_robot.scenario.program_checks import validate_program
from weld_robot.scenario.validate_robot import validate_robot
from weld_robot.scenario.schema import (COMPENSATION, STRUCTURE_ACCELERATION, TRACKING_GAINS, BearingDefaults,
                                        DriveDefaults, MeasurementPose, Measurements, Scenario, SeamSpec)

_HELD_OUT = re.compile(r"^(modes|recordings)\[(\d+)\](?:\.frequencies_hz\[(\d+)\])?$")


def held_out_name(name: str) -> tuple[str, int, int | None]:
    """(kind, entry, frequency index or None) of a held_out name; ValueError naming the forms."""
    m = _HELD_OUT.match(str(name).strip())
    if m is None or (m.group(1) == "recordings" and m.group(3) is not None):
        raise ValueError(f"{name!r} names no measurement; modes[i], modes[i].frequencies_hz[k] or "
                         "recordings[i] (indices from 0) expected")
    return m.group(1), int(m.group(2)), None if m.group(3) is None else int(m.group(3))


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
    tables, recordings = m.modes or (), m.recordings or ()
    if not tables and not recordings:
        raise ValueError("measurements has no modes and no recordings; at least one modal table or "
                         "recording expected")
    for i, t in enumerate(tables):
        _validate_table(f"measurements.modes[{i}]", t)
    for i, r in enumerate(recordings):
        _validate_recording(s, f"measurements.recordings[{i}]", r)
    _validate_held_out(m, tables, recordings)
    _validate_fit(m)


def _validate_table(where: str, t) -> None:
    """One modal table of the measurements."""
    f = t.frequencies_hz
    if not f:
        raise ValueError(f"{where}.frequencies_hz is empty; one or more frequencies (Hz) expected")
    for k, v in enumerate(f):
        _positive(f"{where}.frequencies_hz[{k}]", v)
    if any(b <= a for a, b in zip(f, f[1:])):
        raise ValueError(f"{where}.frequencies_hz = {list(f)} must increase (they are paired in order with "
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
                raise ValueError(f"{where}.directions[{k}] = {list(d)} must not be zero")
    _validate_pose(where, t.at)
    _validate_axes(where, t.axes)


def _validate_recording(s: Scenario, where: str, r) -> None:
    """One recording of the measurements."""
    if not r.file:
        raise ValueError(f"{where}.file is missing: a CSV t,ax,ay,az expected")
    if not s.file(r.file).is_file():
        raise ValueError(f"{where}.file = {r.file!r}: no such file ({s.file(r.file)})")
    _validate_pose(where, r.at)
    if r.band is not None:
        _vector(f"{where}.band", r.band, 2)
        if not 0 <= r.band[0] < r.band[1]:
            raise ValueError(f"{where}.band = {list(r.band)} Hz: 0 <= low < high expected")
    if r.start is not None and not r.start >= 0:
        raise ValueError(f"{where}.start = {r.start} s must be >= 0")
    if r.max_modes < 1:
        raise ValueError(f"{where}.max_modes = {r.max_modes} must be >= 1")
    _validate_axes(where, r.axes)


def _validate_held_out(m: Measurements, tables, recordings) -> None:
    """measurements.held_out: each name an entry that exists, none twice, one frequency left."""
    seen: dict[tuple[str, int, int | None], int] = {}
    for n, name in enumerate(m.held_out or ()):
        where = f"measurements.held_out[{n}]"
        try:
            kind, i, k = held_out_name(name)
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


def _validate_fit(m: Measurements) -> None:
    """measurements.fit: parameter names in the grammar, none twice."""
    names: dict[str, int] = {}
    for n, name in enumerate(m.fit or ()):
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


def validate(s: Scenario) -> Scenario:
    """``s`` when every check holds; ValueError (one line, the field first) for the first that fails."""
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
    _validate_seam("seam", s.seam)
    for name in ("velocity", "acceleration", "torque"):
        for k, v in enumerate(getattr(s.limits, name)):
            _positive(f"limits.{name}[{k}]", v)
    _vector("bounds.lower", s.bounds.lower, 3)
    _vector("bounds.upper", s.bounds.upper, 3)
    for k, (lo, hi) in enumerate(zip(s.bounds.lower, s.bounds.upper)):
        _positive(f"bounds.lower[{k}]", lo)
        if not hi > lo:
            raise ValueError(f"bounds.upper[{k}] = {hi} must be above bounds.lower[{k}] = {lo}")
    validate_robot(s)
    if s.measurements is not None:
        _validate_measurements(s, s.measurements)
    _validate_settings(s)
    validate_program(s, _validate_seam)
    return s


def _validate_seam(prefix: str, seam: SeamSpec) -> None:
    """A seam in the segment grammar (the scenario's, or a program weld's under ``prefix``)."""
    if not seam.segments:
        raise ValueError(f"{prefix}.segments is empty: at least one line or arc is needed")
    for i, seg in enumerate(seam.segments):
        where = f"{prefix}.segments[{i}]"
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
        raise ValueError(f"{prefix}.blend_radius = {seam.blend_radius} must be >= 0")
    if seam.orientation not in ("fixed", "interpolate"):
        raise ValueError(f"{prefix}.orientation = {seam.orientation!r} does not exist; choose fixed or interpolate")
    if seam.orientation == "interpolate" and (seam.segments[-1].arc is None or seam.segments[-1].arc.to_joints is None):
        raise ValueError(f"{prefix}.orientation = 'interpolate' needs the last segment to be an arc with "
                         "to_joints (its torch attitude is the end attitude)")
    if seam.weave is not None:
        _positive(f"{prefix}.weave.amplitude", seam.weave.amplitude)
        _positive(f"{prefix}.weave.wavelength", seam.weave.wavelength)


def _validate_settings(s: Scenario) -> None:
    """The compensation, simulation and fidelity sections."""
    c = s.compensation
    if c.mode not in COMPENSATION:
        raise ValueError(f"compensation.mode = {c.mode!r} does not exist; choose one of {', '.join(COMPENSATION)}")
    _positive("compensation.plan_stiffness_scale", c.plan_stiffness_scale)
    _positive("compensation.feedforward_window", c.feedforward_window)
    sim = s.simulation
    if sim.tracking.gains not in TRACKING_GAINS:
        raise ValueError(f"simulation.tracking.gains = {sim.tracking.gains!r} does not exist; choose one of "
                         f"{', '.join(TRACKING_GAINS)}")
    for section in ("controller", "tracking"):
        for f in dc.fields(getattr(sim, section)):
            if f.name != "gains":
                _positive(f"simulation.{section}.{f.name}", getattr(getattr(sim, section), f.name))
    if sim.structure_acceleration not in STRUCTURE_ACCELERATION:
        raise ValueError(f"simulation.structure_acceleration = {sim.structure_acceleration!r} does not exist; "
                         f"choose one of {', '.join(STRUCTURE_ACCELERATION)}")
    _positive("simulation.plant_time_step", sim.plant_time_step)
    _positive("simulation.reference_flex_dt", sim.reference_flex_dt)
    if not (math.isfinite(sim.hold) and sim.hold >= 0):
        raise ValueError(f"simulation.hold = {sim.hold} s must be a finite number >= 0")
    t, st = s.fidelity.tables, s.fidelity.stepping
    for name, v, least in (("tables.grid", t.grid, 3), ("tables.flex_grid", t.flex_grid, 3), ("tables.modes", t.modes, 1),
                           ("stepping.samples", st.samples, 1), ("stepping.log_every", st.log_every, 1)):
        if v < least:
            raise ValueError(f"fidelity.{name} = {v} must be >= {least}")
    if st.stepped is not None and st.stepped < 1:
        raise ValueError(f"fidelity.stepping.stepped = {st.stepped} must be >= 1 (or left out: the default)")
    _positive("fidelity.stepping.flex_step", st.flex_step)
    if not (math.isfinite(st.drive_step) and st.drive_step >= 0):
        raise ValueError(f"fidelity.stepping.drive_step = {st.drive_step} s must be >= 0")

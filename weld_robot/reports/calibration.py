"""A calibration's files (experiments/calibrate.py): ``calibration.json`` (every measured mode
against the calibrated model, the fitted parameters with their bounds, each measurement's pose and
what was identified in it), ``structure.yaml`` (the calibrated structure, a structure file a
scenario can name) and ``calibrated_scenario.yaml`` (the scenario with ``structure:`` pointing at
it and every file it names made absolute, so that any experiment runs on it)."""
from __future__ import annotations

import json
from pathlib import Path

import yaml

from weld_robot.atomic import write_atomic
from weld_robot.studies.calibration import Calibration
from weld_robot.flex.fit import SENSITIVE
from weld_robot.reports.files import plain
from weld_robot.reports.model_files import structure_text
from weld_robot.typed_yaml import apply_overrides, read_yaml

STRUCTURE_FILE = "structure.yaml"
SCENARIO_FILE = "calibrated_scenario.yaml"
METHOD = (
    "weld_robot.flex.fit: the parameters (a scale of a drive's, a servo's, a reducer's or a link's "
    "beams' stiffness, or an absolute bearing stiffness, each within physical bounds) are fitted in "
    "log space by least squares of the fitted modes' relative frequency errors, from several starts; "
    "modes are paired as a hammer test at the torch sees them (torch translation >= 5 % of the "
    "largest; by frequency and MAC when a measurement gives directions); held-out modes are "
    "predicted.  Without measurements.fit the parameters are chosen stepwise by the misfit: added "
    "while the linearised, bounded fit improves (to 0.2 %), then dropped while the refit stays "
    "within 0.5 % (or loses less than 5 % of its misfit); fewer than the fitted modes.")


def calibration_data(cal: Calibration, tolerance: float = 0.05) -> dict:
    """What calibration.json holds (plain data)."""
    fit, s = cal.fit, cal.scenario
    passed, verdict = cal.verdict(tolerance)
    rows = [f"{m.label}[{m.index}]" for m in fit.modes]
    fitted = [abs(m.relative_error) for m in fit.role("fitted")]
    predicted = [abs(m.relative_error) for m in fit.role("predicted")]
    return plain({
        "scenario": s.source,
        "overrides": json.loads(s.overrides) if s.overrides else None,
        "method": METHOD,
        "status": "calibrated" if passed else "failed",
        "verdict": verdict,
        "tolerance": {"fitted": tolerance, "held_out": 2 * tolerance},
        "warnings": list(fit.warnings),
        "starting_scale": {"definition": "every drive's servo and reducer stiffness times this before the fit "
                                         "(1: the structure as given)", "factor": fit.start_scale,
                           "lowest_fitted_model_hz_before_after": list(fit.start_hz),
                           "drive_defaults_to_start_there": cal.suggested_drive_defaults()},
        "parameters_chosen_by": fit.chosen_by,
        "starts": fit.starts,
        "cost": fit.cost,
        "parameters": [{"name": p.name, "kind": p.kind, "unit": p.unit, "starting_value": p.nominal,
                        "value": p.value, "lower": p.lower, "upper": p.upper, "at_bound": p.at_bound,
                        "structure_fields": p.fields} for p in fit.parameters],
        "measurements": [{
            "entry": f"measurements.{m.label}", "joints_rad": m.q, "s_m": m.s, "file": m.file,
            "sensor_axes_in_world": m.modes.sensor_rotation,
            "identified": None if m.identified is None else [
                {"frequency_hz": x.frequency_hz, "frequency_se_hz": x.frequency_se_hz, "damping_ratio": x.damping_ratio,
                 "damping_ratio_se": x.damping_ratio_se, "amplitude_m_s2": x.amplitude,
                 "direction": x.direction} for x in m.identified]} for m in cal.measurements],
        "modes": [{
            "measurement": f"measurements.{m.label}", "index": m.index, "role": m.role,
            "measured_hz": m.measured_hz, "model_hz": m.model_hz, "relative_error": m.relative_error,
            "starting_model_hz": m.nominal_hz, "starting_relative_error": m.nominal_relative_error,
            "model_mode_index": m.model_mode, "measured_damping_ratio": m.measured_damping_ratio,
            "model_damping_ratio": m.model_damping_ratio, "mac": m.mac, "at_bound": list(m.at_bound)}
            for m in fit.modes],
        "largest_error": {"fitted": max(fitted) if fitted else None,
                          "predicted": max(predicted) if predicted else None},
        "sensitivity": {"definition": f"d ln f / d ln p at the solution (a mode depends on p when >= {SENSITIVE})",
                        "modes": rows, "parameters": [p.name for p in fit.parameters],
                        "d_ln_f_d_ln_p": fit.sensitivity},
        "structure_file": STRUCTURE_FILE if passed else None,
        "calibrated_scenario": SCENARIO_FILE if passed else None,
    })


def calibrated_scenario_text(cal: Calibration, structure: Path) -> str:
    """The scenario file (with its overrides applied) naming ``structure`` (absolute), with
    every file it names made absolute."""
    s = cal.scenario
    raw = read_yaml(s.path, "scenario file")
    if s.overrides:
        raw = apply_overrides(raw, json.loads(s.overrides))
    raw["structure"] = str(Path(structure).resolve())
    robot = raw["robot"]
    tool = next((p for p in cal.fit.parameters if p.kind == "tool"), None)
    if tool is not None:
        robot.setdefault("tool", {})["mass"] = float(tool.value)      # the plant carries the fitted payload too
    if robot.get("package_path"):
        robot["package_path"] = [str(s.file(f).resolve()) for f in robot["package_path"]]
    for key in ("model", "params"):
        if robot.get(key):
            robot[key] = str(s.file(robot[key]).resolve())
    for r in (raw.get("measurements") or {}).get("recordings") or []:
        r["file"] = str(s.file(r["file"]).resolve())
    header = (f"# {s.path.name} with the structure calibrated by weld-robot calibrate "
              f"({STRUCTURE_FILE}; calibration.json beside it says how).\n")
    return header + yaml.safe_dump(raw, sort_keys=False, width=110, default_flow_style=None)


def write_calibration(cal: Calibration, out: str | Path, tolerance: float = 0.05) -> list[Path]:
    """Write calibration.json, structure.yaml and calibrated_scenario.yaml into ``out`` (each
    atomically, all composed before the first is written); when the calibration fails its
    ``tolerance`` (Calibration.verdict), calibration.json alone, and any structure.yaml or
    calibrated_scenario.yaml a previous run left there is removed.  Returns the paths written."""
    out = Path(out)
    structure = out / STRUCTURE_FILE
    if not cal.verdict(tolerance)[0]:
        for stale in (structure, out / SCENARIO_FILE):
            stale.unlink(missing_ok=True)
        return [write_atomic(out / "calibration.json", json.dumps(calibration_data(cal, tolerance), indent=2))]
    header = (f"# A structure calibrated to the measurements of {cal.scenario.path} by experiments/calibrate.py\n"
              "# (weld_robot.flex.structure documents the schema; calibration.json beside it lists the fitted "
              "parameters).\n")
    texts = {structure: structure_text(cal.fit.structure, header),
             out / "calibration.json": json.dumps(calibration_data(cal, tolerance), indent=2),
             out / SCENARIO_FILE: calibrated_scenario_text(cal, structure)}
    return [write_atomic(path, text) for path, text in texts.items()]


def summary_lines(cal: Calibration) -> list[str]:
    """A few lines for the terminal: the starting scale, each parameter, each mode, each warning."""
    lines = []
    if cal.fit.start_scale != 1.0:
        f0, f1 = cal.fit.start_hz
        hint = cal.suggested_drive_defaults()
        lines.append(f"  the starting structure's lowest fitted mode was {f0:.4g} Hz: every drive's stiffness scaled "
                     f"x{cal.fit.start_scale:.3g} first ({f1:.4g} Hz)"
                     + ("" if hint is None else f"; to start there, set drive_defaults.servo_stiffness = "
                        f"{hint['servo_stiffness']:.3g} and reducer_stiffness = {hint['reducer_stiffness']:.3g} N m/rad"))
    for p in cal.fit.parameters:
        bound = " (at a bound)" if p.at_bound else ""
        if p.unit == "-":
            lines.append(f"  {p.name}: x{p.value:.4g} of the starting structure's, bounds "
                         f"[x{p.lower:.4g}, x{p.upper:.4g}]{bound}")
        else:
            lines.append(f"  {p.name}: {p.nominal:.4g} -> {p.value:.4g} {p.unit}, bounds "
                         f"[{p.lower:.4g}, {p.upper:.4g}] {p.unit}{bound}")
    for m in cal.fit.modes:
        lines.append(f"  {m.label}[{m.index}] {m.role:9s} measured {m.measured_hz:8.3f} Hz, model {m.model_hz:8.3f} Hz "
                     f"({m.relative_error:+.2%}; before {m.nominal_relative_error:+.2%})"
                     + (f", depends on {', '.join(m.at_bound)} at a bound" if m.at_bound else ""))
    lines += [f"  warning: {w}" for w in cal.fit.warnings]
    return lines


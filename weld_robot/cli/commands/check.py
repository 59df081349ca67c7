"""Check an exported plan: replay its joint samples, interpolated as a controller does, on any
scenario's model (--scenario OTHER.yaml: the robot as it is, a calibrated model; default the
plan's own), or compare a measured torch path with the seam (--measured TORCH.csv).

--mode reference (default): the reference diagram's plant loop tracks the samples' quintic
interpolant and the full structure rides on it; --mode quick: forward kinematics plus the model's
quasi-static deflection at the samples (no vibration).  Writes OUT/check.json (the torch path
error max/RMS/end in mm and mrad over the weld, Eq 58 on that model, the ringing, the binding
constraint, the export's prediction beside it) and OUT/check.png (the error along the seam).

--measured TORCH.csv: a CSV with a header, columns t (s, the device's clock), x, y, z (m, the
robot's base frame) and optionally qw, qx, qy, qz (unit quaternion); reports the cross-track
error (to the nearest seam point, smoothed against the noise), the clock offset it estimates and
the along-track lag.  A bad file: one line, exit 2.

A folder weld-robot program wrote (program.json, trajectory.csv, seam.csv): every weld's part of
the cycle, from its air move's start to the weld's end, checked the same way; check.json gives
per weld the arc-on error (the torch's distance from the seam's start when the arc starts)
against its tolerance and the export's prediction, and the path error over the weld.
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from weld_robot.cli.args import OneLineParser, check_before_work, fail, overrides_of


def _check_program(ap, args, prog: str) -> int:
    """A weld program's export checked weld by weld (the module docstring)."""
    from weld_robot.reports.check import write_program_check
    from weld_robot.scenario import load_scenario
    from weld_robot.studies.program_check import check_program
    if args.measured is not None:
        ap.error("argument --measured: a measured torch path is compared with one plan's seam; give the folder "
                 "weld-robot export wrote for that seam")
    try:
        source = args.scenario or json.loads((args.plan / "program.json").read_text())["scenario"]
        scenario = load_scenario(source, overrides_of(args) or None)
        result = check_program(scenario, args.plan, args.mode, log=print)
        write_program_check(result, args.out)
    except (ValueError, RuntimeError, KeyError) as err:
        return fail(prog, err if not isinstance(err, KeyError) else ValueError(f"program.json has no {err}"))
    for w in result["welds"]:
        e = w["torch_path_error"]
        pred = w.get("arc_on_error_predicted_mm")
        print(f"weld {w['weld']}: arc-on error {w['arc_on_error_mm']:.4g} mm when the arc strikes, "
              f"{w['largest_over_arc_on_window_mm']:.4g} mm at most over the next {w['arc_on_window_s']:.3g} s "
              f"(tolerance {w['arc_on_tolerance_mm']:g} mm"
              + ("" if pred is None else f"; program.json's settle residue {pred:.4g} mm") + f"), path error over the "
              f"weld max {e['path_error_max_mm']:.4g} mm; feasible under Eq 58 {w['feasible_under_eq58']}")
    print(f"{args.mode} check on {Path(str(scenario.source)).name}: every arc within its tolerance "
          f"{result['every_arc_within_tolerance']}, feasible under Eq 58 {result['feasible_under_eq58']}; wrote "
          f"{args.out / 'check.json'}, check.png")
    return 0


def main(argv: list[str] | None = None, prog: str = "check") -> int:
    """Check the plan and write check.json and check.png; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("plan", type=Path, metavar="PLAN_DIR",
                    help="the folder weld-robot export (or weld-robot program) wrote")
    ap.add_argument("--scenario", default=None, metavar="FILE",
                    help="the model to check on (default: the scenario plan.json names)")
    ap.add_argument("--set", action="append", default=None, metavar="KEY=VALUE", help="override a field of it")
    ap.add_argument("--mode", choices=("reference", "quick"), default=None,
                    help="reference (the default): replay on the reference diagram; quick: forward kinematics plus "
                         "the quasi-static deflection; not with --measured, which replays nothing")
    ap.add_argument("--measured", type=Path, default=None, metavar="TORCH.csv",
                    help="a measured torch path (t s; x, y, z m in the base frame; optional qw, qx, qy, qz)")
    ap.add_argument("--out", type=Path, default=None, metavar="FOLDER", help="output folder (default PLAN_DIR)")
    args = ap.parse_args(argv)
    if args.measured is not None and args.mode is not None:
        ap.error(f"--mode {args.mode} with --measured: a measured path is compared with the seam, nothing is "
                 "replayed (give one of them)")
    args.mode = args.mode or "reference"
    if args.out is None:
        args.out = args.plan
    check_before_work(ap, args)
    from weld_robot.reports.check import write_check
    from weld_robot.scenario import load_scenario
    from weld_robot.studies.check import check_samples, read_plan
    from weld_robot.studies.program_check import is_program_export
    if (args.plan / "plan.json").is_file() and (args.plan / "program.json").is_file():
        ap.error(f"{args.plan} holds both a plan's export (plan.json) and a program's (program.json); export each "
                 "into a folder of its own")
    if is_program_export(args.plan):
        return _check_program(ap, args, prog)
    try:
        samples = read_plan(args.plan)
        if args.measured is not None:
            from weld_robot.studies.measured import read_measured
            measured = read_measured(args.measured)
        source = args.scenario or json.loads((args.plan / "plan.json").read_text())["scenario"]
        scenario = load_scenario(source, overrides_of(args) or None)
        if args.measured is not None:
            from weld_robot.studies.measured import compare_measured
            from weld_robot.task import build_task
            result = compare_measured(build_task(scenario).path, measured, samples.t, samples.s, samples.weld_window)
            result |= {"format": {"kind": "weld_robot.check", "version": 1}, "plan": str(args.plan),
                       "scenario": str(scenario.source), "mode": "measured"}
        else:
            result = check_samples(scenario, samples, args.mode)
        write_check(result, args.out)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    if args.measured is not None:
        c, a, o = result["cross_track"], result["along_track"], result.get("orientation")
        print(f"measured {result['samples']} samples: cross-track max {c['max_mm']:.4g} mm, RMS {c['rms_mm']:.4g} mm "
              f"over the weld (noise {c['noise_rms_mm']:.3g} mm RMS across the seam); clock offset "
              f"{result['clock_offset_s'] * 1e3:.2f} ms; along-track lag max {a['lag_max_mm']:.4g} mm, mean "
              f"{a['lag_mean_mm']:.4g} mm" + ("" if o is None else f"; attitude max {o['max_mrad']:.4g} mrad")
              + f"; wrote {args.out / 'check.json'}, check.png")
        for w in result.get("warnings", []):
            print(f"warning: {w}", file=sys.stderr)
        return 0
    e = result["torch_path_error"]
    pred = result.get("max_over_predicted")
    print(f"{args.mode} check on {Path(str(scenario.source)).name}: torch path error max {e['path_error_max_mm']:.4g} mm, "
          f"RMS {e['path_error_rms_mm']:.4g} mm over the weld, {e['path_error_end_mm']:.4g} mm at the stop, max "
          f"{e['path_error_max_mrad']:.4g} mrad" + ("" if pred is None else f" ({pred:.4f} x the export's prediction"
                                                    + (", which holds the vibration the quick check leaves out)"
                                                       if args.mode == "quick" else ")"))
          + f"; feasible under Eq 58 {result['feasible_under_eq58']} ({result['binding_constraint']}); wrote "
          f"{args.out / 'check.json'}, check.png")
    return 0

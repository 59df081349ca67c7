"""The program command's job: the study, its files, and (asked for) the optimisation of its air
moves and the reference diagram's confirmation of its arc starts, each written as it ends."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _problems(study) -> list[str]:
    """Why the chosen program may not be exported (empty: it may)."""
    r = study.chosen
    out = [f"{m.label} breaks Eq 58: {m.binding}" for m in r.moves if not m.feasible]
    out += [f"weld {a.weld + 1}'s torch never settles within {a.tolerance_mm:g} mm" for a in r.arc_starts
            if not np.isfinite(a.wait_s)]
    return out


def _print(study, summary: dict, written: list[Path]) -> None:
    r, c = study.chosen, summary["air_moves"]
    for e in r.timeline:
        if e["duration_s"] > 0 or e["kind"] == "settle":
            print(f"  {e['start_s']:8.3f} s  {e['duration_s']:7.3f} s  {e['label']}")
    print(f"cycle {r.cycle_s:.3f} s (the sum of its parts), energy {r.energy_J:.1f} J, "
          + ("feasible under Eq 58" if r.feasible else "INFEASIBLE under Eq 58"))
    for a in r.arc_starts:
        print(f"weld {a.weld + 1}: wait {a.wait_s:.3f} s, arc-on error {a.arc_on_mm:.4f} mm (tolerance "
              f"{a.tolerance_mm:g} mm), path error over the weld {a.path_error_mm:.4f} mm "
              f"({a.own_mm:.4f} mm without the ringing left at arc on)")
    t = c["to_weld_starts"]
    print(f"air moves to the weld starts with their waits: {t['chosen_s']:.3f} s against Ruckig's and a wait "
          f"{t['ruckig_and_wait_s']:.3f} s ({t['cut']:.1%} less); cycle {c['cycle']['chosen_s']:.3f} s against "
          f"{c['cycle']['ruckig_and_wait_s']:.3f} s; wrote " + ", ".join(str(p) for p in written))


def run_program(scenario, args, laws, prog: str) -> int:
    """Study the scenario's program into args.out (the command's docstring); the exit status."""
    from weld_robot.cli.args import fail
    from weld_robot.reports.program import write_program
    from weld_robot.studies.program import DEFAULT_FAMILIES, program_study
    from weld_robot.studies.program_export import program_export
    from weld_robot.studies.program_summary import program_summary
    from weld_robot.trajectory.interpolation import breaking
    out = Path(args.out)
    study = program_study(scenario, families=laws or DEFAULT_FAMILIES, log=print)
    problems = _problems(study)
    export = program_export(study.program, study.air_plans, study.chosen, args.rate)
    checked = export["summary"]
    if not checked["within_limits_as_interpolated"]:
        problems.append("the exported samples as a controller interpolates them break Eq 58's limits: "
                        + (breaking(checked["interpolation"]) or
                           f"positions {checked['position_beyond_range']:.3g} of the range beyond it")
                        + f" (a higher --rate than {args.rate:g} Hz)")
    summary = program_summary(study, checked | {"exported_despite": problems})
    formats = ("csv", "ros2") if args.format == "ros2" else ("csv",)
    written = write_program(summary, study.chosen, study.baseline,
                            export if (not problems or args.allow_infeasible) else None, out, formats)
    _print(study, summary, written)
    if args.optimize:
        from weld_robot.cli.program_optimise import optimise_program
        optimise_program(study, args, out / "optimize")
    if args.reference:
        from weld_robot.reports.files import write_json
        from weld_robot.studies.program_reference import confirm_on_reference
        confirmed = confirm_on_reference(study, log=print)
        write_json(confirmed, out / "reference.json")
        print(f"reference diagram: wrote {out / 'reference.json'}")
    if problems and not args.allow_infeasible:
        return fail(prog, ValueError("the program is not exported (no trajectory.csv): " + "; ".join(problems)))
    return 0

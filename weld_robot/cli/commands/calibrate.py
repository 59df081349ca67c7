"""Calibrate a scenario's flexible structure (auto or a file) to its measurements: the modes of
each tap-test recording identified (weld_robot.identification), its modal tables taken as they
are, a few physical parameters fitted within their bounds (weld_robot.flex.fit: the ones
measurements.fit names, else chosen by the misfit), held-out modes predicted.

Writes OUT/calibration.json (per measured mode: measured, fitted or predicted, relative error,
which parameter at a bound it depends on; the fitted parameters with their bounds; the pose of
each measurement), OUT/structure.yaml (the calibrated structure file) and
OUT/calibrated_scenario.yaml (the scenario naming it, every path absolute: run any other
experiment with --scenario OUT/calibrated_scenario.yaml).

A calibration that misses a fitted frequency by more than --tolerance, or a held-out one by more
than twice that, fails: calibration.json is written (the misfit can be read), no structure.yaml
or calibrated_scenario.yaml, exit status 2 with one line naming the worst mode and the parameters
at a bound.  A parameter that ends at a bound or more than x2 from its start is warned about,
with what it may be absorbing.  A structure whose lowest mode is far from the measured one has
its drives rescaled before the fit (weld_robot.flex.fit_checks).
"""
from __future__ import annotations

from weld_robot.cli.args import (OneLineParser, add_out_argument, add_task_arguments, check_before_work, fail,
                                 positive_float, positive_int, scenario_of)


def main(argv: list[str] | None = None, prog: str = "calibrate") -> int:
    """Calibrate and write the three files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_task_arguments(ap)
    add_out_argument(ap, "results/calibration")
    ap.add_argument("--starts", type=positive_int, default=4,
                    help="least-squares starts: the structure's values, the bounds' centre, seeded draws")
    ap.add_argument("--seed", type=int, default=0, help="seed of the drawn starts")
    ap.add_argument("--tolerance", type=positive_float, default=0.05,
                    help="largest relative error of a fitted frequency (a held-out one: twice this), e.g. 0.05: 5 %%")
    args = ap.parse_args(argv)
    check_before_work(ap, args)
    from weld_robot.studies.calibration import calibrate_task
    from weld_robot.reports.calibration import summary_lines, write_calibration
    from weld_robot.task import build_task
    try:
        task = build_task(scenario_of(args))
        if task.scenario.measurements is None:
            raise ValueError(f"{task.scenario.label}: measurements is missing: a calibration needs modal "
                             "tables or recordings (weld_robot.scenario documents the section)")
        cal = calibrate_task(task, starts=args.starts, seed=args.seed)
        paths = write_calibration(cal, args.out, args.tolerance)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    print(f"fitted {len(cal.fit.parameters)} parameter(s), chosen by {cal.fit.chosen_by}, best of "
          f"{cal.fit.starts} starts:")
    for line in summary_lines(cal):
        print(line)
    for p in paths:
        print(f"wrote {p}")
    passed, verdict = cal.verdict(args.tolerance)
    if not passed:
        return fail(prog, ValueError(verdict))
    return 0

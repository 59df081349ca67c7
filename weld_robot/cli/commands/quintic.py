"""Dual-S scheme B against a quintic of the same duration (paper Sec 5.2, Fig 18), plus the dual-S
shaped by ZV/ZVD input shapers tuned to the first mode and the time-optimal dual-S at the upper
bounds; and the first-mode sweep: both laws on the structure with every stiffness scaled so that
its first mode sits at each of --sweep's frequencies.  Scheme B comes from --schemes (an
optimisation's schemes.json) or Table 6.  Writes OUT/compare.json and fig18_compare.png.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.cli.args import (OneLineParser, add_out_argument, add_task_arguments, check_before_work, fail,
                                 positive_float, read_scheme, scenario_of)
from weld_robot.studies.compare import SWEEP_HZ


def main(argv: list[str] | None = None, prog: str = "compare_quintic") -> int:
    """Compare the laws at scheme B and write compare.json and Fig 18; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("--schemes", type=Path, default=None,
                    help="schemes.json of an optimisation; default Table 6's scheme B")
    ap.add_argument("--sweep", type=positive_float, nargs=3, default=None, metavar=("LOW", "HIGH", "POINTS"),
                    help="the first-mode sweep: POINTS frequencies from LOW to HIGH Hz (default 3 to 12 Hz every "
                         "0.25 Hz: the residual's ratio swings with a period of about 0.75 Hz)")
    add_out_argument(ap, "results/compare")
    add_task_arguments(ap)
    args = ap.parse_args(argv)
    sweep = SWEEP_HZ
    if args.sweep is not None:
        low, high, points = args.sweep
        if not (high > low and points >= 2 and float(points).is_integer()):
            ap.error(f"argument --sweep: {low:g} {high:g} {points:g}: LOW < HIGH Hz and a whole number of POINTS >= 2")
        sweep = tuple(np.linspace(low, high, int(points)))
    if args.schemes is not None:
        v, a, j = read_scheme(ap, args.schemes, "B")
    else:
        p = paper.TABLE6["B"]
        v, a, j = p["v_max"], p["a_max"], p["j_max"]
    check_before_work(ap, args)
    from weld_robot.evaluation.plan import make_plan
    from weld_robot.reports.compare import write_compare
    from weld_robot.studies.compare import compare
    try:
        plan = make_plan(scenario_of(args))
        out, records = compare(plan, {"v_max_m_s": v, "a_max_m_s2": a, "j_max_m_s3": j}, plan.task.bounds[1],
                               sweep_hz=sweep)
        write_compare(out, records, args.out)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    for name, row in out["laws"].items():
        print(f"{name:28s} T {row['duration_s']:7.3f} s  energy {row['energy_J']:7.3f} J  "
              f"Ob3 {row['Ob3_mm']:.4g} mm  residual {row['residual_rms_mm']:.3g} mm")
    print(out["verdict"])
    return 0

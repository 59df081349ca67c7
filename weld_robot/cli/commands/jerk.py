"""The fastest jerk-limited timing of the seam against the dual-S (beyond the paper).

At each --jerks value (m/s^3): the fastest dual-S over the fast regime's (v_max, a_max) box that
meets Eq 58 (a grid 2.5 mm/s by 0.05 m/s^2 over 0.05-0.4 m/s, 0.1-4 m/s^2), the jerk-limited
time-optimal law (family jerk_limited: the least duration under Eq 58 and |d3s/dt3| <= j_max) and
its robust variant (robust_jerk_limited), each with its cruise and residual ringing and their
worst case with the model's frequencies off by up to +-BAND, beside the time-optimal bound (no
jerk limit) and a lower bound with it; and the duration against j_max at --sweep.  Writes
OUT/jerk_limited.json and jerk_limited.png.
"""
from __future__ import annotations

from weld_robot.cli.args import (OneLineParser, add_out_argument, add_task_arguments, check_before_work, fail,
                                 positive_float, scenario_of)


def main(argv: list[str] | None = None, prog: str = "jerk_limited") -> int:
    """Run the comparison and write its files; the exit status."""
    from weld_robot.studies.jerk_limited import JERKS, SWEEP
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("--jerks", type=positive_float, nargs="+", default=list(JERKS), metavar="J",
                    help="the path jerk limits compared, m/s^3")
    ap.add_argument("--sweep", type=positive_float, nargs="+", default=list(SWEEP), metavar="J",
                    help="the path jerk limits of the duration figure, m/s^3")
    ap.add_argument("--band", type=positive_float, default=0.1,
                    help="the frequency error of the worst cases, a fraction (0.1: +-10 %%; 5 points)")
    add_task_arguments(ap)
    add_out_argument(ap, "results/jerk_limited")
    args = ap.parse_args(argv)
    if not args.band < 0.5:
        ap.error(f"argument --band: {args.band} must be < 0.5 (a fraction: 0.1 is 10 %)")
    check_before_work(ap, args)
    from weld_robot.evaluation.plan import make_plan
    from weld_robot.reports.jerk_limited import write_jerk
    from weld_robot.studies.jerk_limited import compare_jerk
    try:
        result = write_jerk(compare_jerk(make_plan(scenario_of(args)), tuple(args.jerks), args.band,
                                         tuple(args.sweep)), args.out)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    print(result["verdict"])
    print(f"wrote {args.out / 'jerk_limited.json'} and jerk_limited.png")
    return 0

"""Which family of timing laws wins (beyond the paper): structure-aware timing against the dual-S.

NSGA-II for the dual-S, the mode-synchronised dual-S, the ZV- and ZVD-shaped dual-S and the
quintic (a duration-only family), on the cruise vibration and on the residual vibration after the
stop, in two regimes: the scenario's bounds (the paper's) and a fast one reaching the arm's limits
(0.05-0.4 m/s, 0.1-4 m/s^2, 1-40 m/s^3).  Writes OUT/laws.json (each family's front, hypervolume in
one fixed frame per problem, the best vibration at scheme B's duration +- 1 %, every family at
scheme B and the verdict) and laws.png (time against cruise and against residual vibration, all
families).  Each run checkpoints under OUT/runs: run again with the same --out to resume.
Quick by default (population 20, 10 generations); the paper's 50 x 50 with --pop 50 --gen 50.
"""
from __future__ import annotations

from weld_robot.cli.args import (OneLineParser, add_out_argument, add_run_arguments, add_task_arguments,
                                 check_before_work, fail, positive_float, scenario_of)
from weld_robot.studies.compare_laws import ALLOWED, COMPARED


def main(argv: list[str] | None = None, prog: str = "compare_laws") -> int:
    """Optimise each family, write laws.json and laws.png; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_run_arguments(ap, pop=20, gen=10)
    ap.add_argument("--families", nargs="+", default=list(COMPARED), choices=ALLOWED,
                    help="the families of timing laws compared (robust_double_s, jerk_limited and robust_jerk_limited "
                         "solve an optimisation for each law: benchmarks/README.md gives the cost; laws.png draws the "
                         "time-optimal bound beside the fronts)")
    ap.add_argument("--uncertainty", type=positive_float, default=None, metavar="BAND",
                    help="also each family's robust front: its worst case with the model's frequencies off by up "
                         "to +-BAND (0.1: 10 %%), five times the cost")
    ap.add_argument("--regimes", nargs="+", default=["paper", "fast"], choices=["paper", "fast"],
                    help="paper: the scenario's bounds; fast: 0.05-0.4 m/s, 0.1-4 m/s^2, 1-40 m/s^3")
    add_task_arguments(ap)
    add_out_argument(ap, "results/laws")
    args = ap.parse_args(argv)
    check_before_work(ap, args)
    from weld_robot.cli.jobs import optimise
    from weld_robot.reports.laws import write_laws
    from weld_robot.studies.compare_laws import CompareSettings, compare_laws
    try:
        cs = CompareSettings(scenario=scenario_of(args), pop=args.pop, gen=args.gen, seed=args.seed,
                             workers=args.workers, families=tuple(args.families), regimes=tuple(args.regimes),
                             uncertainty=args.uncertainty or 0.0)
        write_laws(compare_laws(cs, args.out, optimise=optimise), args.out)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    print(f"wrote {args.out / 'laws.json'} and laws.png")
    return 0

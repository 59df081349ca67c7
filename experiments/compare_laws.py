"""Which family of timing laws wins (beyond the paper; the issue of structure-aware timing).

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

from pathlib import Path

from weld_robot.cli.args import OneLineParser, add_run_arguments, add_task_arguments, fail, scenario_of
from weld_robot.optimisation.compare_laws import COMPARED, CompareSettings, compare_laws
from weld_robot.reports.laws import write_laws
from weld_robot.reports.optimisation import optimise


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="compare_laws", description=__doc__)
    add_run_arguments(ap, pop=20, gen=10)
    ap.add_argument("--families", nargs="+", default=list(COMPARED), choices=COMPARED)
    ap.add_argument("--regimes", nargs="+", default=["paper", "fast"], choices=["paper", "fast"])
    add_task_arguments(ap)
    ap.add_argument("--out", type=Path, default=Path("results/laws"))
    args = ap.parse_args(argv)
    try:
        cs = CompareSettings(scenario=scenario_of(args), pop=args.pop, gen=args.gen, seed=args.seed,
                             workers=args.workers, families=tuple(args.families), regimes=tuple(args.regimes))
        write_laws(compare_laws(cs, args.out, optimise=optimise), args.out)
    except (ValueError, RuntimeError) as err:
        return fail("compare_laws", err)
    print(f"wrote {args.out / 'laws.json'} and laws.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

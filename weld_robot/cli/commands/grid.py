"""The ground-truth Pareto front that the NSGA-II run of Fig 11 is held to.

Evaluates every point of an N x N x N grid over the bounds of (v_max, a_max, j_max) (default 30:
27,000 candidates) with the optimiser's problem and runner, in the hypervolume frame the
optimisation derives from the same problem.  Writes OUT/grid.csv (every point: variables,
objectives, constraints, status), front.csv (the non-dominated feasible points), frame.json,
grid.json (counts, hypervolume, seconds) and front.png.  Interrupted, it resumes from
OUT/grid_checkpoint.npz when run again with the same --out.  Pass OUT to
`weld-robot optimize --exhaustive OUT` to report the NSGA-II front's hypervolume as a fraction
of this front's and overlay the two in Fig 11.
"""
from __future__ import annotations

import numpy as np

from weld_robot.cli.args import (OneLineParser, add_bounds_arguments, add_out_argument, add_scheduler_argument,
                                 add_task_arguments, add_workers_argument, check_before_work, fail,
                                 positive_int, scenario_of)


def main(argv: list[str] | None = None, prog: str = "exhaustive_front") -> int:
    """Score the grid and write its files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("--grid", type=positive_int, default=30, help="points per variable (>= 2)")
    add_workers_argument(ap)
    add_scheduler_argument(ap)
    add_task_arguments(ap)
    add_bounds_arguments(ap)
    add_out_argument(ap, "results/exhaustive")
    args = ap.parse_args(argv)
    if args.grid < 2:
        ap.error(f"argument --grid: {args.grid} points per variable; at least 2 are needed (the corners)")
    check_before_work(ap, args)
    from weld_robot.optimisation.config import prepare_problem
    from weld_robot.reports.exhaustive import write_exhaustive
    from weld_robot.reports.optimisation import plot_front
    from weld_robot.studies.exhaustive import exhaustive_front
    try:
        problem = prepare_problem(scenario_of(args), log=print)   # as the optimisation
        res = exhaustive_front(problem, args.grid, args.out, workers=args.workers, scheduler=args.scheduler)
        summary = write_exhaustive(res, args.out, args.grid, problem)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    front = {"F": res["F"][res["front"]], "G": np.zeros((len(res["front"]), 1))}
    plot_front(front, {}, args.out / "front.png", problem.objectives,
               title=f"Exhaustive {args.grid}^3 grid: the non-dominated feasible points",
               front_label="the grid's non-dominated feasible points")
    print(f"{summary['points']} points ({summary['feasible']} feasible, {summary['failed']} failed) in "
          f"{summary['seconds']:.1f} s; front of {summary['front_size']}, hypervolume "
          f"{summary['hypervolume']:.4f}")
    print(f"wrote {args.out / 'grid.csv'}, front.csv, frame.json, grid.json, front.png")
    return 0

"""NSGA-II over (v_max, a_max, j_max) of the dual-S timing (paper Sec 4.5, 5.1-5.2, Fig 11, Table 6).

Paper settings by default: population 50, 50 generations, SBX and PM with eta = 20, the dual-S and
Eq 57.  --law picks another family (synced_double_s, synced2_double_s, zv_double_s, zvd_double_s:
the same three limits; quintic: its duration, bounded by the dual-S's durations at the bounds'
corners; jerk_limited and robust_jerk_limited: j_max alone, within the bounds on j_max, the
speed and acceleration set by Eq 58; each law is solved for, the robust one the longer: see
benchmarks/README.md) and --vibration another vibration objective (cruise: the oscillation through the
constant-speed phase; residual: after the stop).  --algorithm sms-emoa keeps, beyond the paper,
the population that adds the most hypervolume (SMS-EMOA, the same operators) instead of NSGA-II's
crowding distance.  The fast diagram's step and reduction are
chosen for the problem by the step-halving guard at its bounds' corners (printed, fidelity.json).  The population
is simulated in batches, in a local process pool (--workers) or on a Dask cluster (--scheduler
tcp://host:port).  A checkpoint is written after every generation: run again with the same --out to
resume.  Writes OUT/pareto.csv, schemes.json, history.csv, evaluations.csv, frame.json,
fig11_pareto.png, hypervolume.png; with --exhaustive GRID_DIR (from weld-robot grid) also
exhaustive.json and the grid front overlaid in Fig 11.
"""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path

from weld_robot.cli.args import (OneLineParser, add_bounds_arguments, add_compensation_arguments, add_out_argument,
                                 add_run_arguments, add_scheduler_argument, add_task_arguments, check_before_work, fail,
                                 positive_float, positive_int, scenario_of)
from weld_robot.evaluation.metrics import VIBRATION
from weld_robot.optimisation.algorithms import ALGORITHMS
from weld_robot.trajectory.families import KEYS, OPTIMISABLE


def main(argv: list[str] | None = None, prog: str = "optimize_trajectory") -> int:
    """Run the optimisation and write its files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_run_arguments(ap)
    ap.add_argument("--batch", type=positive_int, default=None,
                    help="candidates per batch (default: the population split over the workers)")
    add_scheduler_argument(ap)
    ap.add_argument("--algorithm", default="nsga2", choices=ALGORITHMS,
                    help="nsga2 (the paper's) or sms-emoa (keeps the most hypervolume)")
    ap.add_argument("--law", default="double_s", choices=OPTIMISABLE, help="the family of timing laws")
    ap.add_argument("--vibration", default="eq57", choices=list(VIBRATION),
                    help="the vibration objective: eq57 (mm + rad), cruise or residual (mm RMS), path_error "
                         "(the torch's largest distance from the seam over the weld, mm)")
    add_compensation_arguments(ap)
    ap.add_argument("--uncertainty", type=positive_float, default=None, metavar="BAND",
                    help="robust objective: the vibration's worst case with the model's frequencies off by up to "
                         "+-BAND (0.1: 10 %%; 5 points, the same batch on each); cruise, residual or path_error")
    add_task_arguments(ap)
    add_bounds_arguments(ap)
    ap.add_argument("--exhaustive", type=Path, default=None, metavar="GRID_DIR",
                    help="a folder written by exhaustive_front.py for the same problem: report the "
                         "front's hypervolume as a fraction of the grid front's (exhaustive.json) "
                         "and overlay the two in Fig 11")
    add_out_argument(ap, "results/optimize")
    args = ap.parse_args(argv)
    check_before_work(ap, args)
    from weld_robot.cli.jobs import optimisation_outputs, optimise
    from weld_robot.optimisation.config import prepare_problem
    from weld_robot.optimisation.run import RunSettings, precheck_checkpoint
    from weld_robot.reports.exhaustive import check_same_problem, read_front, write_front_quality
    from weld_robot.reports.files import write_json
    from weld_robot.studies.exhaustive import against_exhaustive
    try:
        scenario = scenario_of(args)
        precheck_checkpoint(args.out, {"pop": args.pop, "seed": args.seed, "gen": args.gen, "algorithm": args.algorithm},
                            {"scenario": scenario.source, "scenario_sha256": scenario.digest(), "law": args.law,
                             "vibration": args.vibration, "compensation": dc.asdict(scenario.compensation),
                             "uncertainty": args.uncertainty or 0.0})
        problem = prepare_problem(scenario, law=args.law, vibration=args.vibration, uncertainty=args.uncertainty or 0.0,
                                  log=print)                    # a bad scenario is refused before the run
        if scenario.compensation.mode == "dynamic" and args.vibration != "path_error":
            print(f"note: with --compensate dynamic the {args.vibration} objective measures the structure's deflection "
                  "relative to the commanded pose, which the feed-forward leaves; --vibration path_error scores the "
                  "torch's distance from the seam, which it reduces")
        if args.exhaustive is not None:
            check_same_problem(args.exhaustive, problem)       # refused before the run
        run = RunSettings(problem, pop=args.pop, gen=args.gen, seed=args.seed, workers=args.workers,
                          scheduler=args.scheduler, batch=args.batch, algorithm=args.algorithm)
        res = optimise(run, args.out)
        write_json({"stepping": dc.asdict(problem.stepping), **problem.guard, "objectives": problem.objectives,
                    "compensation": dc.asdict(problem.scenario.compensation), "uncertainty": problem.uncertainty},
                   args.out / "fidelity.json")
        quality = None
        if args.exhaustive is not None:
            quality = against_exhaustive(res, read_front(args.exhaustive), args.exhaustive, problem.vibration)
            write_front_quality(quality, args.out)
        schemes = optimisation_outputs(res, problem.plan(), args.out, problem.law, problem.vibration,
                                       overlay=None if quality is None else quality["front"])
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    vib = VIBRATION[problem.vibration].metric
    for name, s in schemes.items():
        x = " ".join(f"{v} {s[KEYS[v]]:.4f}" for v in problem.variables)
        print(f"scheme {name}: {x} -> T {s['Ob1_s']:.3f} s, {s['Ob2_J']:.2f} J, {vib} {s[vib]:.3g}")
    if quality is not None:
        sub = quality.get("grid_subset_of_final_size")
        print(f"hypervolume vs the exhaustive front: final front {quality['final_front']['fraction']:.3f}, "
              f"every evaluation {quality['every_evaluation']['fraction']:.3f}"
              + (f"; the best {sub['points']} points of the exhaustive front (greedy) {sub['fraction']:.3f}" if sub else "")
              + " (exhaustive.json)")
    print(f"wrote {args.out / 'pareto.csv'}, schemes.json, evaluations.csv, history.csv, frame.json, "
          "fidelity.json, fig11_pareto.png, hypervolume.png")
    return 0

"""How fast candidates are scored, and how good the paper's full NSGA-II run is for the time.

Measures, on this machine: the experiments' candidate diagram one at a time and as a batch, the
reference diagram (unless --skip-reference), the optimiser's throughput (its settings, its
process pool), the exhaustive grid over the bounds, and the paper's full run (population 50,
50 generations, seed 1) held to the grid's front, and the scale that holding has: the fraction
of the grid front's hypervolume that as many points of it as the run's final front reach
(chosen greedily).  With --seeds N the full run is repeated with seeds 2..N (untimed) and their
fractions printed too: one seed's fraction is one draw of NSGA-II's search.  --algorithm sms-emoa
runs SMS-EMOA (beyond the paper) instead of NSGA-II, at the same budget.  Prints, last and in
this order:

    batched: K candidates/s
    exhaustive 30^3 grid: N s
    hypervolume vs exhaustive front: X
    full 50x50 run: N s

Usage: python benchmarks/bench_evaluation.py [--skip-reference] [--grid 30] [--workers 2] [--seeds 1]
       [--algorithm nsga2|sms-emoa] [--out DIR]
"""
from __future__ import annotations

import argparse
import os
import platform
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from weld_robot.evaluation.plan import law_on, make_plan
from weld_robot.evaluation.simulate import evaluate
from weld_robot.optimisation.algorithms import ALGORITHMS
from weld_robot.optimisation.config import prepare_problem
from weld_robot.optimisation.run import RunSettings, run_optimisation
from weld_robot.optimisation.runner import BatchRunner
from weld_robot.reports.exhaustive import read_front, write_exhaustive
from weld_robot.studies.exhaustive import against_exhaustive, exhaustive_front


def machine() -> str:
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    return f"{os.cpu_count()} cores, {cpu}, Python {platform.python_version()}"


def experiments_diagram(skip_reference: bool) -> None:
    """Seconds per candidate of the experiments' diagram (5 ms pieces) and of the reference one."""
    t = time.perf_counter()
    ev = make_plan()
    print(f"plan set-up (path tables, reduced structure): {time.perf_counter() - t:.2f} s")
    rng = np.random.default_rng(0)
    laws = [law_on(ev, "double_s", *x) for x in rng.uniform(ev.task.bounds[0], ev.task.bounds[1], size=(25, 3))]
    evaluate(ev, [laws[0]])[0]
    t = time.perf_counter()
    for law in laws:
        evaluate(ev, [law])[0]
    single = (time.perf_counter() - t) / len(laws)
    print(f"experiments' candidate diagram, one at a time: {single:.4f} s per candidate")
    t = time.perf_counter()
    evaluate(ev, laws)
    print(f"experiments' candidate diagram, a batch of {len(laws)}: "
          f"{len(laws) / (time.perf_counter() - t):.1f} candidates/s")
    if not skip_reference:
        t = time.perf_counter()
        evaluate(ev, [law_on(ev, "double_s", 0.035, 0.036, 0.016)], reference=True)[0]
        print(f"reference candidate diagram (CLIK, plant, 132-DOF structure): "
              f"{time.perf_counter() - t:.1f} s per candidate")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skip-reference", action="store_true")
    ap.add_argument("--grid", type=int, default=30)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=1, help="also run seeds 2..SEEDS and print their fractions")
    ap.add_argument("--algorithm", default="nsga2", choices=ALGORITHMS)
    ap.add_argument("--out", type=Path, default=None, help="keep the grid's and the full run's files here")
    args = ap.parse_args()
    if args.seeds < 1:
        ap.error(f"--seeds {args.seeds}: give 1 (seed 1 alone) or more")
    if args.out is not None and args.out.exists() and any(args.out.iterdir()):
        ap.error(f"--out {args.out} is not empty: the runs would resume from its checkpoints, not be timed")
    print(f"machine: {machine()}")
    experiments_diagram(args.skip_reference)
    t = time.perf_counter()
    problem = prepare_problem()                      # the paper's problem, the guard's settings
    print(f"problem prepared (path tables, step guard): {time.perf_counter() - t:.1f} s; "
          f"{problem.stepping.describe()}")
    out = Path(tempfile.mkdtemp()) if args.out is None else args.out
    try:
        with BatchRunner(problem, args.workers, batch=25) as runner:
            X = np.random.default_rng(1).uniform(*problem.bounds(), size=(1000, 3))
            runner(X[:50])                                         # the workers are up
            t = time.perf_counter()
            runner(X)
            rate = len(X) / (time.perf_counter() - t)
        t = time.perf_counter()
        grid = exhaustive_front(problem, args.grid, out / "exhaustive", workers=args.workers, log=lambda s: None)
        grid_s = time.perf_counter() - t
        write_exhaustive(grid, out / "exhaustive", args.grid, problem)
        def full_run(seed: int, where: str) -> dict:
            return run_optimisation(RunSettings(problem, pop=50, gen=50, seed=seed, workers=args.workers,
                                                algorithm=args.algorithm), out / where, log=lambda s: None)
        t = time.perf_counter()
        res = full_run(1, "optimize")
        full_s = time.perf_counter() - t
        front = read_front(out / "exhaustive")
        held = against_exhaustive(res, front, out / "exhaustive")
        others = {seed: against_exhaustive(full_run(seed, f"optimize_seed{seed}"), front, out / "exhaustive")
                  ["final_front"]["fraction"] for seed in range(2, args.seeds + 1)}
    finally:
        if args.out is None:
            shutil.rmtree(out)
    print(f"full run ({args.algorithm}): {res['n_eval']} evaluations on {args.workers} workers, "
          f"settings {problem.stepping}")
    sub = held["grid_subset_of_final_size"]
    print(f"exhaustive front: {held['grid_front_size']} points; the run's final front {held['final_front']['points']} "
          f"points; every evaluation's front {held['every_evaluation']['points']} points, "
          f"hypervolume fraction {held['every_evaluation']['fraction']:.3f}; the best {sub['points']} points "
          f"of the exhaustive front (greedy) reach {sub['fraction']:.3f}")
    if others:
        fr = [held["final_front"]["fraction"], *others.values()]
        print(f"hypervolume vs exhaustive front, seeds 1..{args.seeds}: {', '.join(f'{f:.3f}' for f in fr)} "
              f"(mean {np.mean(fr):.3f}, range {min(fr):.3f}-{max(fr):.3f})")
    print(f"batched: {rate:.0f} candidates/s")
    print(f"exhaustive {args.grid}^3 grid: {grid_s:.1f} s")
    print(f"hypervolume vs exhaustive front: {held['final_front']['fraction']:.3f}")
    print(f"full 50x50 run: {full_s:.1f} s")


if __name__ == "__main__":
    main()

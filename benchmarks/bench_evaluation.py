"""Seconds per candidate evaluation (the fast candidate diagram, one candidate and a batch, and
the full reference diagram), then the wall time of the paper's full NSGA-II run (population 50,
50 generations) on 2 workers.

Usage: python benchmarks/bench_evaluation.py [--skip-reference] [--skip-full] [--out DIR]
The last line printed is `full 50x50 run: N s`.
"""
from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.optimisation.run import RunSettings, run_nsga2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--skip-reference", action="store_true")
    ap.add_argument("--skip-full", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=None, help="keep the full run's files here")
    args = ap.parse_args()
    t = time.perf_counter()
    ev = CandidateEvaluator()
    print(f"evaluator set-up (path tables, reduced structure): {time.perf_counter() - t:.2f} s")
    rng = np.random.default_rng(0)
    lo, hi = ev.task.lower, ev.task.upper
    laws = [ev.law("double_s", *x) for x in rng.uniform(lo, hi, size=(25, 3))]
    ev.evaluate(laws[0])
    t = time.perf_counter()
    for law in laws:
        ev.evaluate(law)
    single = (time.perf_counter() - t) / len(laws)
    durations = [law.duration for law in laws]
    print(f"fast candidate diagram, one at a time: {single:.4f} s per candidate (mean of {len(laws)}; "
          f"motions {min(durations):.1f}-{max(durations):.1f} s plus {ev.config.hold} s hold)")
    t = time.perf_counter()
    ev.evaluate_batch(laws)
    batch = time.perf_counter() - t
    print(f"fast candidate diagram, a batch of {len(laws)}: {batch:.3f} s ({len(laws) / batch:.1f} candidates/s)")
    if not args.skip_reference:
        law = ev.law("double_s", 0.035, 0.036, 0.016)
        t = time.perf_counter()
        ev.evaluate(law, reference=True)
        print(f"reference candidate diagram (CLIK, plant, 132-DOF structure): "
              f"{time.perf_counter() - t:.1f} s per candidate")
    if not args.skip_full:
        out = Path(tempfile.mkdtemp()) if args.out is None else args.out
        t = time.perf_counter()
        res = run_nsga2(RunSettings(pop=50, gen=50, seed=1, workers=args.workers), out, log=lambda s: None)
        wall = time.perf_counter() - t
        print(f"full run: {res['n_eval']} evaluations on {args.workers} workers")
        if args.out is None:
            shutil.rmtree(out)
        print(f"full 50x50 run: {wall:.1f} s")


if __name__ == "__main__":
    main()

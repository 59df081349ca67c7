"""Seconds per candidate evaluation (the fast candidate diagram, and the full reference diagram),
then the wall time of the paper's full NSGA-II run (population 50, 50 generations) on 2 workers.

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

from weld_robot.candidate import CandidateEvaluator
from weld_robot.optimize import RunSettings, run_nsga2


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
    lo, hi = np.array(ev.params.task.lower), np.array(ev.params.task.upper)
    xs = rng.uniform(lo, hi, size=(20, 3))
    ev.evaluate(ev.law("double_s", *xs[0]))
    times, durations = [], []
    for x in xs:
        law = ev.law("double_s", *x)
        t = time.perf_counter()
        ev.evaluate(law)
        times.append(time.perf_counter() - t)
        durations.append(law.duration)
    print(f"fast candidate diagram: {np.mean(times):.4f} s per candidate (mean of {len(xs)}; "
          f"motions {min(durations):.1f}-{max(durations):.1f} s plus {ev.config.hold} s hold)")
    if not args.skip_reference:
        law = ev.law("double_s", 0.035, 0.036, 0.016)
        t = time.perf_counter()
        ev.evaluate(law, reference=True)
        print(f"reference candidate diagram (CLIK, plant, 132-DOF structure): "
              f"{time.perf_counter() - t:.1f} s per candidate")
    if not args.skip_full:
        out = Path(tempfile.mkdtemp()) if args.out is None else args.out
        t = time.perf_counter()
        res = run_nsga2(RunSettings(pop=50, gen=50, seed=1, workers=args.workers), out,
                        log=lambda s: None)
        wall = time.perf_counter() - t
        print(f"full run: {res['n_eval']} evaluations on {args.workers} workers")
        if args.out is None:
            shutil.rmtree(out)
        print(f"full 50x50 run: {wall:.1f} s")


if __name__ == "__main__":
    main()

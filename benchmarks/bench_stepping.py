"""How exact the fast diagram's stepping is at the optimiser's settings, and what compare_laws costs.

For each regime (the paper's bounds and compare_laws' fast one), 100 random dual-S candidates are
scored at the settings the step guard chooses for each objective the optimiser runs there (Eq 57,
the cruise and the residual vibration in both), and again with 1 ms pieces
and the default stepped coordinates (those up to 200 Hz, 12 of 32 on the paper's task; stepping
the 0.5-1.3 kHz coordinates too is wrong at any piece length, see ``along_path.stepping.tabulate``).
Errors are relative: Ob3 to each candidate's own value; the cruise and residual vibration, which a
law can drive to zero, to their largest value over the candidates (the guard's scale), with the
per-candidate relative error beside it.  Prints, last:

    stepping error at the optimiser's step, 100 candidates, paper and fast regimes: Ob3 X %, cruise Y %, residual Z %
    full 50x50 run with --compensate static: N s against M s uncompensated (xR)   (with --compensation-cost,
    full 50x50 run with --compensate dynamic: N s against M s uncompensated (xR)    measured in one run)
    compare_laws fast regime 50x50: N s (xR the paper's full 50x50 run, M s, around it)   (with --compare-laws)

The machines these run on are shared, and the same job's seconds vary from hour to hour
(benchmarks/README.md): the ratio to the paper's full run, timed just before and just after, is
what compares between sessions.  ``--no-errors`` skips the stepping errors (the longest part).

Usage: python benchmarks/bench_stepping.py [--candidates 100] [--compensation-cost] [--compare-laws] [--no-errors] [--workers 2]
"""
from __future__ import annotations

import argparse
import dataclasses as dc
import os
import platform
import tempfile
import time

import numpy as np

from weld_robot.evaluation.fidelity import piece_settings
from weld_robot.evaluation.plan import law_at, restep
from weld_robot.evaluation.simulate import evaluate
from weld_robot.optimisation.config import bounds_overrides, prepare_problem
from weld_robot.studies.compare_laws import FAST

REGIMES = {"paper": {}, "fast": {"overrides": bounds_overrides(*FAST)}}
OBJECTIVES = {"paper": ("eq57", "cruise", "residual"), "fast": ("eq57", "cruise", "residual")}
METRIC = {"eq57": "Ob3_mm", "cruise": "cruise_vibration_rms_mm", "residual": "residual_rms_mm"}


def machine() -> str:
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    return f"{os.cpu_count()} cores, {cpu}, Python {platform.python_version()}"


def stepping_errors(regime: str, count: int, seed: int = 0) -> dict[str, tuple[float, float]]:
    """{objective: (worst relative error, worst error relative to the largest value)} of the
    guard's settings against 1 ms pieces, over ``count`` random candidates in the regime."""
    out = {}
    for vib in OBJECTIVES[regime]:
        t = time.perf_counter()
        problem = prepare_problem(vibration=vib, **REGIMES[regime])
        ev = problem.plan()
        reference = restep(ev, dc.replace(piece_settings(problem.stepping, 1e-3), stepped=None))
        lower, upper = problem.bounds()
        x = np.random.default_rng(seed).uniform(lower, upper, size=(count, 3))
        laws = [law_at(ev, "double_s", xi) for xi in x]
        key = METRIC[vib]
        a = np.array([m.value(key) for m, _ in evaluate(ev, laws)])
        b = np.array([m.value(key) for m, _ in evaluate(reference, laws)])
        own, scaled = np.abs(a - b) / np.abs(b), np.abs(a - b) / np.abs(b).max()
        out[vib] = (float(own.max()), float(scaled.max()))
        print(f"{regime} / {vib}: guard's {problem.stepping.describe()}; {key} worst error "
              f"{own.max():.2%} of its own value, {scaled.max():.2%} of the largest "
              f"({time.perf_counter() - t:.0f} s)", flush=True)
    return out


def full_run_seconds(problem, workers: int) -> float:
    """Seconds of a full 50 x 50 run of a prepared ``problem`` (as bench_evaluation's)."""
    from weld_robot.optimisation.run import RunSettings, run_optimisation
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        run_optimisation(RunSettings(problem, pop=50, gen=50, seed=1, workers=workers), d, log=lambda s: None)
        return time.perf_counter() - t


def compare_laws_seconds(workers: int) -> float:
    """Seconds of compare_laws' fast regime at population 50, 50 generations."""
    from weld_robot.studies.compare_laws import CompareSettings, compare_laws
    from weld_robot.reports.optimisation import optimise
    from weld_robot.scenario import load_scenario
    from weld_robot.scenario import PAPER_TASK
    cs = CompareSettings(scenario=load_scenario(PAPER_TASK), pop=50, gen=50, workers=workers, regimes=("fast",))
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        compare_laws(cs, d, log=lambda *a: None, optimise=optimise)
        return time.perf_counter() - t


def compensation_cost(workers: int, repeats: int = 2) -> dict[str, float]:
    """Median seconds of the paper's full 50 x 50 run without and with --compensate static and
    dynamic, alternated ``repeats`` times (each run builds its workers' compensated path tables)."""
    problems = {mode: prepare_problem(overrides={"compensation.mode": mode}) for mode in ("none", "static", "dynamic")}
    times: dict[str, list[float]] = {mode: [] for mode in problems}
    for _ in range(repeats):
        for name, problem in problems.items():
            times[name].append(full_run_seconds(problem, workers))
    return {mode: float(np.median(x)) for mode, x in times.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--candidates", type=int, default=100)
    ap.add_argument("--compare-laws", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--compensation-cost", action="store_true")
    ap.add_argument("--no-errors", action="store_true", help="skip the stepping errors")
    args = ap.parse_args()
    print(f"machine: {machine()}")
    if not args.no_errors:
        worst: dict[str, float] = {}
        for regime in REGIMES:
            for vib, (own, scaled) in stepping_errors(regime, args.candidates).items():
                worst[vib] = max(worst.get(vib, 0.0), own if vib == "eq57" else scaled)
        print(f"stepping error at the optimiser's step, {args.candidates} candidates, paper and fast regimes: "
              f"Ob3 {worst['eq57']:.2%}, cruise {worst['cruise']:.2%}, residual {worst['residual']:.2%}")
    if args.compensation_cost:
        cost = compensation_cost(args.workers)
        for mode in ("static", "dynamic"):
            print(f"full 50x50 run with --compensate {mode}: {cost[mode]:.1f} s against {cost['none']:.1f} s "
                  f"uncompensated (x{cost[mode] / cost['none']:.2f})")
    if args.compare_laws:
        paper_problem = prepare_problem()
        before = full_run_seconds(paper_problem, args.workers)
        seconds = compare_laws_seconds(args.workers)
        paper = 0.5 * (before + full_run_seconds(paper_problem, args.workers))
        print(f"compare_laws fast regime 50x50: {seconds:.0f} s (x{seconds / paper:.1f} the paper's full 50x50 run, "
              f"{paper:.1f} s, around it)")


if __name__ == "__main__":
    main()

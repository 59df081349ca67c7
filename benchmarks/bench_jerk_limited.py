"""The jerk-limited time-optimal law on the paper's seam, how long it takes, and the comparison a
user needs, on this machine.

Builds the paper task's plan, then the jerk-limited optimum at j_max = 8 m/s^3 from its tables
(the time-optimal bound's profile first, as the warm start, then the sequence of convex
programmes), and prints

    jerk-limited optimum at 8 m/s^3: N s (computed in M s)

with M the wall time of both (the bound's and the law's own also apart).  Then, unless
--skip-comparison, `weld-robot jerk`'s comparison: at 8, 20 and 50 m/s^3 the fastest feasible
dual-S over the fast regime's (v, a) box (by grid) beside the jerk-limited law, its robust variant,
the bound and the lower bound with the jerk limit, with the ringing of each (nominal and worst
over +-10 % frequency error), and the duration against j_max; writes OUT/jerk_limited.json and
jerk_limited.png.

Usage: python benchmarks/bench_jerk_limited.py [--skip-comparison] [--out results/bench_jerk_limited]
"""
from __future__ import annotations

import argparse
import os
import platform
import time
from pathlib import Path

from weld_robot.along_path.time_optimal import time_optimal_bound
from weld_robot.evaluation.plan import make_plan
from weld_robot.trajectory.jerk_limited import JerkLimitedOptimum
from weld_robot.trajectory.path_limits import PathLimits


def machine() -> str:
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    return f"{os.cpu_count()} cores, {cpu}, Python {platform.python_version()}"


def headline(plan) -> None:
    """The law at 8 m/s^3, timed from the tables (nothing cached)."""
    r, lim = plan.tables.rigid, plan.limits
    args = (r.s, r.q1, r.q2, r.tau_a, r.tau_b, r.tau_d, r.tau_g, lim.velocity, lim.acceleration, lim.torque)
    time_optimal_bound(*args)                                   # toppra imported outside the timing
    JerkLimitedOptimum(PathLimits(*args), 1.0)                  # and Drake's solvers
    start = time.perf_counter()
    bound = time_optimal_bound(*args)
    law = JerkLimitedOptimum(PathLimits(*args, warm=bound.sdot), 8.0)
    total = time.perf_counter() - start
    print(f"time-optimal bound (the warm start): {bound.duration_s:.4f} s in {bound.computed_in_s:.3f} s")
    print(f"law: {law.solution.solves} convex programmes on {len(law.solution.s)} grid points, {law.rounds} round(s), "
          f"its own {law.computed_in_s:.3f} s; peak jerk {law.ratios['jerk']:.4f} m/s^3, largest limit ratios "
          + ", ".join(f"{q} {law.ratios[q]:.5f}" for q in ("speed", "acceleration", "torque")))
    print(f"machine: {machine()}")
    print(f"jerk-limited optimum at 8 m/s^3: {law.duration:.4f} s (computed in {total:.2f} s)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skip-comparison", action="store_true", help="only the headline line")
    ap.add_argument("--out", type=Path, default=Path("results/bench_jerk_limited"))
    args = ap.parse_args()
    t = time.perf_counter()
    plan = make_plan()
    print(f"plan (path tables): {time.perf_counter() - t:.2f} s")
    headline(plan)
    if args.skip_comparison:
        return
    from weld_robot.reports.jerk_limited import write_jerk
    from weld_robot.studies.jerk_limited import compare_jerk
    t = time.perf_counter()
    result = write_jerk(compare_jerk(plan), args.out)
    b = result["time_optimal_bound"]["duration_s"]
    print(f"comparison in {time.perf_counter() - t:.0f} s; time-optimal bound {b:.4f} s")
    print(f"{'j_max':>7} {'law':<22} {'T (s)':>7} {'vs dual-S':>9} {'x bound':>7} {'cruise um':>10} {'worst':>8} "
          f"{'resid um':>9} {'worst':>8}")
    for p in result["points"]:
        for name, row in p["laws"].items():
            print(f"{p['j_max']:7g} {name:<22} {row['duration_s']:7.4f} {-row['faster_than_double_s']:+9.1%} "
                  f"{row['duration_s'] / b:7.3f} {row['cruise_vibration_rms_mm'] * 1e3:10.3g} {row['worst_cruise_mm'] * 1e3:8.3g} "
                  f"{row['residual_rms_mm'] * 1e3:9.3g} {row['worst_residual_mm'] * 1e3:8.3g}")
        g = p["double_s_grid"]
        print(f"{'':7} dual-S at v {g['v_max']:.4g} m/s, a {g['a_max']:.3g} m/s^2 ({g['checked']} of {g['grid_points']} "
              f"grid points checked); lower bound with the jerk limit {p['lower_bound_s']:.4f} s "
              f"({p['lower_bound_s'] / p['laws']['double_s']['duration_s'] - 1:+.1%} of the dual-S)")
    print("duration against j_max: " + ", ".join(f"{r['j_max']:g}: {r['jerk_limited_s']:.4f} s" for r in result["sweep"]))
    print(result["verdict"])
    print(f"wrote {args.out / 'jerk_limited.json'} and jerk_limited.png")


if __name__ == "__main__":
    main()

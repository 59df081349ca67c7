"""The time-optimal bound of the paper's seam and how long it takes, on this machine.

Builds the paper task's plan (its path tables), then computes the minimum rest-to-rest time
of the seam under the joint speed, joint acceleration and motor torque limits (Eq 58) with
:func:`weld_robot.along_path.time_optimal.time_optimal_bound`.  Prints, with the binding limits,
the viscous term's effect and the machine:

    time-optimal bound: N s (computed in M s)

Usage: python benchmarks/bench_time_optimal.py
"""
from __future__ import annotations

import os
import platform
import time

import numpy as np

from weld_robot.along_path.time_optimal import time_optimal_bound
from weld_robot.evaluation.plan import make_plan
from weld_robot.evaluation.plan import time_optimal_bound


def machine() -> str:
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    return f"{os.cpu_count()} cores, {cpu}, Python {platform.python_version()}"


def main() -> None:
    t = time.perf_counter()
    plan = make_plan()
    print(f"plan set-up (path tables): {time.perf_counter() - t:.2f} s")
    r, lim = plan.tables.rigid, plan.limits
    bound = time_optimal_bound(r.s, r.q1, r.q2, r.tau_a, r.tau_b, r.tau_d, r.tau_g,
                               *(np.asarray(x, float) for x in (lim.velocity, lim.acceleration, lim.torque)))
    print(f"method: {bound.method}")
    print(f"grid: {len(bound.s)} points over {bound.s[-1]:.4f} m")
    print(f"viscous term: {bound.viscous}")
    print(f"without the viscous term: {bound.duration_without_viscous_s:.4f} s")
    print(f"largest |quantity| / limit of the profile: {bound.max_limit_ratio:.9f}")
    for line in bound.binding:
        print(f"binding: {line}")
    print(f"machine: {machine()}")
    print(f"time-optimal bound: {bound.duration_s:.4f} s (computed in {bound.computed_in_s:.3f} s)")


if __name__ == "__main__":
    main()

"""The exports as a controller interpolates them, and the reference diagram on them.

For each compensation (none, static, dynamic) and rate (250, 500 Hz) at one point of the law
(default the fast point, 0.18 m/s, 0.8 m/s^2, 8 m/s^3, on the paper's task): the largest joint
velocity and acceleration of the quintic and cubic interpolants over Eq 58's limits, and the
samples' disagreement with their central differences over the limits.  With ``--reference``, the
reference diagram's torch path error for each compensation (the dynamic one over the
uncompensated).  Prints its figures and the machine.

    python benchmarks/bench_export.py [--scenario S] [--point V A J] [--reference]
"""
from __future__ import annotations

import argparse
import platform
import time

import numpy as np

from weld_robot.scenario import PAPER_TASK, load_scenario, with_overrides
from weld_robot.studies.export import export_plan


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scenario", default=str(PAPER_TASK))
    ap.add_argument("--point", type=float, nargs=3, default=(0.18, 0.8, 8.0))
    ap.add_argument("--rates", type=float, nargs="+", default=(250.0, 500.0))
    ap.add_argument("--reference", action="store_true")
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_version()}")
    base = load_scenario(args.scenario)
    for mode in ("none", "static", "dynamic"):
        scenario = with_overrides(base, {"compensation.mode": mode})
        for rate in args.rates:
            t0 = time.perf_counter()
            x = export_plan(scenario, "double_s", tuple(args.point), rate, allow_infeasible=True)
            p = x["plan"]
            i = p["interpolation"]
            c = i["sample_consistency"]
            print(f"{mode:8s} {rate:5.0f} Hz: T {p['duration_s']:.4f} s; quintic v/vmax {max(i['quintic']['velocity_over_limit']):.4f} "
                  f"a/amax {max(i['quintic']['acceleration_over_limit']):.4f}; cubic v/vmax {max(i['cubic']['velocity_over_limit']):.4f} "
                  f"a/amax {max(i['cubic']['acceleration_over_limit']):.4f}; samples vs differences: v {max(c['velocity_over_limit']):.2e} "
                  f"a {max(c['acceleration_over_limit']):.2e} of the limits; within {i['within_limits']}; "
                  f"predicted path error max {p['torch_path_error']['with_this_plan']['path_error_max_mm']:.4g} mm "
                  f"({time.perf_counter() - t0:.0f} s)")
    if args.reference:
        from weld_robot.evaluation.plan import law_on, make_plan
        from weld_robot.evaluation.simulate import evaluate
        errs = {}
        for mode in ("none", "dynamic"):
            t0 = time.perf_counter()
            plan = make_plan(with_overrides(base, {"compensation.mode": mode}))
            law = law_on(plan, "double_s", *args.point)
            m_fast = evaluate(plan, [law])[0][0]
            m_ref = evaluate(plan, [law], reference=True)[0][0]
            errs[mode] = m_ref.path_error["path_error_max_mm"]
            print(f"reference {mode}: path error max {errs[mode]:.4g} mm (fast diagram {m_fast.path_error['path_error_max_mm']:.4g} mm), "
                  f"T {law.duration:.4f} s, feasible {m_ref.feasible} ({time.perf_counter() - t0:.0f} s)")
        print(f"reference dynamic / none: {errs['dynamic'] / errs['none'] * 100:.2f} %")


if __name__ == "__main__":
    main()

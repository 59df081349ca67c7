"""The weld program's speed on this machine: `weld-robot program` for the paper robot's example
(models/paper_program.yaml) end to end, and its optimisation at population x generations on the
local pool; and what the structure-aware air moves save against Ruckig's moves and a wait.

Prints, with the machine:

    weld-robot program: N s wall (the study M s), cycle C s, cut X % (air moves to the weld starts with their waits)
      air move: Ruckig at the torque-holding limits T s, the jerk-limited optimum under Eq 58 T s
    optimisation P x G on W workers: N s wall (prepared in M s), least feasible cycle C s

Usage: python benchmarks/bench_program.py [--scenario FILE] [--pop 40] [--gen 40] [--workers 2]
       [--skip-optimisation] [--jerk J ...] (the cut at other jerk limits, rad/s^3 on every joint)
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def machine() -> str:
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
               platform.processor()) if os.path.exists("/proc/cpuinfo") else platform.processor()
    return f"{os.cpu_count()} cores, {cpu}, Python {platform.python_version()}"


def command(scenario: Path, out: Path, *extra: str) -> tuple[float, dict]:
    exe = Path(sys.executable).parent / "weld-robot"
    t0 = time.perf_counter()
    r = subprocess.run([str(exe), "program", "--scenario", str(scenario), "--out", str(out), *extra],
                       capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise SystemExit(r.stderr)
    return wall, json.loads((out / "program.json").read_text())


def _jerk_limited(scenario: Path) -> None:
    """Ruckig's move at the torque-holding limits against the jerk-limited optimum under Eq 58
    along the same line (`jerk_limited`, at the line's jerk limit), per air move."""
    import numpy as np
    from weld_robot.evaluation.air_laws import air_law, limits_at, torque_scale
    from weld_robot.evaluation.moves import drive_results
    from weld_robot.evaluation.plan import law_on
    from weld_robot.evaluation.program_plan import make_program_plan
    from weld_robot.scenario import load_scenario
    program = make_program_plan(load_scenario(scenario))
    for k, label in enumerate(program.air_labels()):
        plan = program.air_plan(k)
        ruckig = air_law(plan, "ruckig", torque_scale(plan, program.jerk), program.jerk)
        optimum = law_on(plan, "jerk_limited", j_max=limits_at(plan, (1.0, 1.0, 1.0), program.jerk)[2])
        ok = [drive_results(plan, [law])[0]["feasible"] for law in (ruckig, optimum)]
        print(f"  {label}: Ruckig at the torque-holding limits {ruckig.duration:.3f} s (feasible {ok[0]}), the "
              f"jerk-limited optimum under Eq 58 {optimum.duration:.3f} s (feasible {ok[1]})")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", type=Path, default=ROOT / "models" / "paper_program.yaml")
    ap.add_argument("--pop", type=int, default=40)
    ap.add_argument("--gen", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-optimisation", action="store_true")
    ap.add_argument("--jerk", type=float, nargs="*", default=[])
    args = ap.parse_args()
    print(f"machine: {machine()}")
    with tempfile.TemporaryDirectory() as tmp:
        wall, p = command(args.scenario, Path(tmp) / "program")
        cut = p["air_moves"]["to_weld_starts"]
        print(f"weld-robot program: {wall:.1f} s wall (the study {p['seconds']:.1f} s), cycle {p['cycle_s']:.3f} s "
              f"against {p['ruckig_and_wait']['cycle_s']:.3f} s with Ruckig's moves and a wait, cut "
              f"{cut['cut']:.1%} (air moves to the weld starts with their waits: {cut['chosen_s']:.3f} s against "
              f"{cut['ruckig_and_wait_s']:.3f} s)")
        for jerk in args.jerk:
            _, pj = command(args.scenario, Path(tmp) / f"jerk{jerk:g}", "--rate", "500",   # room for the interpolation
                            "--set", f"limits.jerk=[{','.join([str(jerk)] * 6)}]")
            c = pj["air_moves"]["to_weld_starts"]
            print(f"  jerk {jerk:g} rad/s^3: cut {c['cut']:.1%} ({c['chosen_s']:.3f} s against {c['ruckig_and_wait_s']:.3f} s)")
    _jerk_limited(args.scenario)
    if args.skip_optimisation:
        return
    from weld_robot.optimisation.program_problem import prepare_program_problem
    from weld_robot.optimisation.program_run import ProgramRunSettings, run_program_optimisation
    from weld_robot.scenario import load_scenario
    import numpy as np
    t0 = time.perf_counter()
    problem = prepare_program_problem(load_scenario(args.scenario))
    prepared = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        t1 = time.perf_counter()
        res = run_program_optimisation(ProgramRunSettings(problem, pop=args.pop, gen=args.gen, workers=args.workers),
                                       tmp, log=lambda s: None)
        run = time.perf_counter() - t1
    F, G = res["F"], res["G"]
    ok = np.all(G <= 0, axis=1)
    best = float(F[ok, 0].min()) if ok.any() else float("nan")
    print(f"optimisation {args.pop} x {args.gen} on {args.workers} workers: {prepared + run:.1f} s wall (prepared in "
          f"{prepared:.1f} s, the run {run:.1f} s), {res['n_eval']} evaluations, least feasible cycle {best:.3f} s")


if __name__ == "__main__":
    main()

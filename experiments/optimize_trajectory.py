"""NSGA-II over (v_max, a_max, j_max) of the dual-S timing (paper Sec 4.5, 5.1-5.2, Fig 11, Table 6).

Paper settings by default: population 50, 50 generations, SBX and PM with eta = 20.  Evaluations run
in a local process pool (--workers) or on a Dask cluster (--scheduler tcp://host:port).  A
checkpoint is written after every generation: run again with the same --out to resume.
Writes OUT/pareto.csv, schemes.json, history.csv, evaluations.csv, fig11_pareto.png.
"""
from __future__ import annotations

from pathlib import Path

from weld_robot.candidate import CandidateEvaluator
from weld_robot.optimize import RunSettings, run_nsga2
from weld_robot.study import OneLineParser, optimization_outputs


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="optimize_trajectory", description=__doc__)
    ap.add_argument("--pop", type=int, default=50)
    ap.add_argument("--gen", type=int, default=50)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scheduler", default=None, help="Dask scheduler address")
    ap.add_argument("--out", type=Path, default=Path("results/optimize"))
    args = ap.parse_args(argv)
    for name in ("pop", "gen", "workers"):
        if getattr(args, name) < 1:
            ap.error(f"argument --{name}: {getattr(args, name)} must be >= 1")
    run = RunSettings(pop=args.pop, gen=args.gen, seed=args.seed, workers=args.workers,
                      scheduler=args.scheduler)
    res = run_nsga2(run, args.out)
    schemes = optimization_outputs(res, CandidateEvaluator(), args.out)
    for name, s in schemes.items():
        print(f"scheme {name}: v {s['v_max_m_s']:.4f} a {s['a_max_m_s2']:.4f} j {s['j_max_m_s3']:.4f} -> "
              f"T {s['Ob1_s']:.3f} s, {s['Ob2_J']:.2f} J, Ob3 {s['Ob3_mm']:.3g} mm")
    print(f"wrote {args.out / 'pareto.csv'}, schemes.json, history.csv, fig11_pareto.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

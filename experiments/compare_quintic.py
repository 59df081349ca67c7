"""Dual-S scheme B against a quintic of the same duration (paper Sec 5.2, Fig 18), plus the dual-S
shaped by ZV/ZVD input shapers tuned to the first mode and the time-optimal dual-S at the upper
bounds.  Scheme B comes from --schemes (an optimisation's schemes.json) or Table 6.
Writes OUT/compare.json and fig18_compare.png.
"""
from __future__ import annotations

import json
from pathlib import Path

from weld_robot import paper
from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.cli.args import OneLineParser, add_task_arguments, fail, scenario_of
from weld_robot.reports.compare import write_compare


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="compare_quintic", description=__doc__)
    ap.add_argument("--schemes", type=Path, default=None, help="schemes.json of an optimisation")
    ap.add_argument("--out", type=Path, default=Path("results/compare"))
    add_task_arguments(ap)
    args = ap.parse_args(argv)
    if args.schemes is not None:
        if not args.schemes.is_file():
            ap.error(f"argument --schemes: {args.schemes} does not exist")
        b = json.loads(args.schemes.read_text())["B"]
    else:
        p = paper.TABLE6["B"]
        b = {"v_max_m_s": p["v_max"], "a_max_m_s2": p["a_max"], "j_max_m_s3": p["j_max"]}
    try:
        ev = CandidateEvaluator(scenario_of(args))
        out = write_compare(ev, b, ev.task.upper, args.out)
    except (ValueError, RuntimeError) as err:
        return fail("compare_quintic", err)
    for name, row in out["laws"].items():
        print(f"{name:28s} T {row['duration_s']:7.3f} s  energy {row['energy_J']:7.3f} J  "
              f"Ob3 {row['Ob3_mm']:.4g} mm  residual {row['residual_rms_mm']:.3g} mm")
    print(out["verdict"])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

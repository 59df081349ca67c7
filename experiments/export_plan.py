"""Export a chosen plan for a controller: the trajectory at a fixed rate, the planned torch pose
with the predicted elastic deviation, and a summary (issue: any arm, any seam).

The plan is a scheme of an optimisation (--scheme A|B|C from --schemes schemes.json; for the
paper's tasks Table 6 when no file is given) or explicit limits (--vmax --amax --jmax).  Writes
OUT/trajectory.csv (t, q1..qn, qd1..qdn, qdd1..qddn), OUT/torch.csv
(t, x, y, z, qw, qx, qy, qz, dx, dy, dz) and OUT/plan.json (limits, objectives, scenario hash).
"""
from __future__ import annotations

import json
from pathlib import Path

from weld_robot import paper
from weld_robot.scenario import TASKS
from weld_robot.cli.args import OneLineParser, add_task_arguments, fail, positive_float, scenario_file, scenario_of
from weld_robot.reports.export import export_plan
from weld_robot.trajectory.families import LAWS


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="export_plan", description=__doc__)
    add_task_arguments(ap)
    ap.add_argument("--scheme", choices=["A", "B", "C"], default=None)
    ap.add_argument("--schemes", type=Path, default=None, help="an optimisation's schemes.json")
    ap.add_argument("--vmax", type=positive_float, default=None, help="m/s")
    ap.add_argument("--amax", type=positive_float, default=None, help="m/s^2")
    ap.add_argument("--jmax", type=positive_float, default=None, help="m/s^3")
    ap.add_argument("--law", default="double_s", help=f"one of {', '.join(LAWS)}")
    ap.add_argument("--rate", type=positive_float, required=True, help="Hz, 100 to 1000")
    ap.add_argument("--out", type=Path, required=True)
    args = ap.parse_args(argv)
    if args.law not in LAWS:
        ap.error(f"argument --law: {args.law!r} does not exist; choose one of {', '.join(LAWS)}")
    explicit = (args.vmax, args.amax, args.jmax)
    if args.scheme is not None and any(x is not None for x in explicit):
        ap.error("give either --scheme or --vmax/--amax/--jmax")
    if args.scheme is None and None in explicit:
        ap.error("give --scheme A|B|C, or all of --vmax, --amax and --jmax")
    scenario = scenario_file(args)
    if args.scheme is not None:
        if args.schemes is not None:
            if not args.schemes.is_file():
                ap.error(f"argument --schemes: {args.schemes} does not exist")
            s = json.loads(args.schemes.read_text())[args.scheme]
            explicit = (s["v_max_m_s"], s["a_max_m_s2"], s["j_max_m_s3"])
        elif Path(scenario).resolve() in {p.resolve() for p in TASKS.values()}:
            p = paper.TABLE6[args.scheme]
            explicit = (p["v_max"], p["a_max"], p["j_max"])
        else:
            ap.error("argument --scheme: this scenario's schemes come from its optimisation: give --schemes FILE")
    try:
        plan = export_plan(scenario_of(args), args.law, explicit, args.rate, args.out)
    except (ValueError, RuntimeError) as err:
        return fail("export_plan", err)
    m = plan["objectives"]
    print(f"{args.law} over {plan['seam_length_m']:.4f} m: T = {plan['duration_s']:.3f} s, {plan['samples']} samples at "
          f"{args.rate:g} Hz, energy {m['Ob2_J']:.2f} J, Ob3 {m['Ob3_mm']:.3g} mm, feasible {m['feasible']}; "
          f"wrote {args.out / 'trajectory.csv'}, torch.csv, plan.json")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

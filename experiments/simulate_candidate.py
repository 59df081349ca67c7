"""Simulate one candidate timing of the weld arc (paper Sec 4.3-4.4, Fig 13-17).

Writes OUT/candidate.json (Ob1-Ob3 with the six vibration components, Eq 58's constraints, the
weld-quality metrics: cruise vibration, residual vibration and settling time; peak motor torques)
and joints.png, torch_vibration.png.  --law picks the family, the structure-aware ones included
(synced_double_s: jerk phases of whole periods of the local first mode).  --reference runs the
full diagram (CLIK, plant, full 132-DOF structure) instead of the fast path-projected one.
"""
from __future__ import annotations

from pathlib import Path

from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.reports.candidate import evaluate_and_report
from weld_robot.cli.args import OneLineParser, add_task_arguments, fail, positive_float, scenario_of
from weld_robot.trajectory.families import LAWS


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog="simulate_candidate", description=__doc__)
    ap.add_argument("--vmax", type=positive_float, default=0.035, help="m/s")
    ap.add_argument("--amax", type=positive_float, default=0.036, help="m/s^2")
    ap.add_argument("--jmax", type=positive_float, default=0.016, help="m/s^3")
    ap.add_argument("--law", default="double_s", help=f"one of {', '.join(LAWS)}")
    ap.add_argument("--duration", type=positive_float, default=None,
                    help="s, for the quintic (default: the double-S duration with these limits)")
    ap.add_argument("--reference", action="store_true", help="simulate the full reference diagram")
    add_task_arguments(ap)
    ap.add_argument("--out", type=Path, default=Path("results/candidate"))
    args = ap.parse_args(argv)
    if args.law not in LAWS:
        ap.error(f"argument --law: {args.law!r} does not exist; choose one of {', '.join(LAWS)}")
    try:
        ev = CandidateEvaluator(scenario_of(args))
        law = ev.law(args.law, args.vmax, args.amax, args.jmax, args.duration)
        r, _ = evaluate_and_report(ev, law, args.out, args.law, reference=args.reference,
                                   extra={"limits": {"v_max": args.vmax, "a_max": args.amax, "j_max": args.jmax}})
    except (ValueError, RuntimeError) as err:
        return fail("simulate_candidate", err)
    settle = r.get("settling_time_s")
    print(f"{args.law}: T = {r['Ob1_s']:.3f} s, energy {r['Ob2_J']:.2f} J, Ob3 {r['Ob3_mm']:.3g} mm, "
          f"cruise {r['cruise_vibration_rms_mm']:.3g} mm RMS, residual {r['residual_rms_mm']:.3g} mm, settles "
          + ("beyond the hold" if settle is None else f"in {settle:.3f} s")
          + f", feasible {r['feasible']}; wrote {args.out / 'candidate.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

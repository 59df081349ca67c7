"""Simulate one candidate timing of the weld arc (paper Sec 4.3-4.4, Fig 13-17).

Writes OUT/candidate.json (Ob1-Ob3 with the six vibration components, Eq 58's constraints and
the one nearest its limit, the weld-quality metrics: cruise vibration, residual vibration and
settling time; the torch path error: how far the torch is from the seam; peak motor torques; the
duration against the seam's time-optimal bound) and joints.png, torch_vibration.png and path_error.png
(the torch's path error along the seam).
--compensate static commands the seam minus the torch's predicted gravity sag, dynamic also a joint
feed-forward against its deflection under the motion's load; --uncertainty BAND
adds the worst cases with the model's frequencies off by up to +-BAND and insensitivity.png.  --law picks the family, the structure-aware ones included
(synced_double_s: jerk phases of whole periods of the local first mode).  --reference runs the
full diagram (CLIK, plant, full 132-DOF structure) instead of the fast path-projected one.
The limits default to Table 6's scheme B (0.035 m/s, 0.036 m/s^2, 0.016 m/s^3); jerk_limited and
robust_jerk_limited take --jmax alone (the fastest timing under Eq 58 and that jerk limit).
"""
from __future__ import annotations

from weld_robot.cli.args import (OneLineParser, add_compensation_arguments, add_law_argument, add_out_argument,
                                 add_task_arguments, check_before_work, check_law, fail, law_limits, positive_float,
                                 scenario_of)


COMPARED = ("double_s", "synced_double_s", "zv_double_s", "zvd_double_s", "robust_double_s")


def robust_summary(plan, the_law, args) -> dict:
    """The law's worst cases over the uncertainty band (candidate.json's robust_* keys) and
    insensitivity.png with the compared families at the same limits."""
    from weld_robot.evaluation.plan import law_on
    from weld_robot.reports.robustness import plot_insensitivity
    from weld_robot.studies.robustness import insensitivity
    laws = {args.law: the_law} | {f: law_on(plan, f, args.vmax, args.amax, args.jmax) for f in COMPARED if f != args.law}
    result = insensitivity(plan, laws, args.uncertainty)
    plot_insensitivity(result, args.out / "insensitivity.png", highlight=args.law)
    mine = result["laws"][args.law]
    return ({k: mine[k] for k in ("robust_cruise_worst_mm", "robust_residual_worst_mm", "robust_path_error_worst_mm")}
            | {"robust_band": args.uncertainty, "insensitivity": result})


def main(argv: list[str] | None = None, prog: str = "simulate_candidate") -> int:
    """Simulate one candidate and write its files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("--vmax", type=positive_float, default=0.035, help="v_max along the seam, m/s (Table 6's B)")
    ap.add_argument("--amax", type=positive_float, default=0.036, help="a_max along the seam, m/s^2 (Table 6's B)")
    ap.add_argument("--jmax", type=positive_float, default=0.016, help="j_max along the seam, m/s^3 (Table 6's B)")
    add_law_argument(ap)
    ap.add_argument("--duration", type=positive_float, default=None,
                    help="s, for the quintic (default: the double-S duration with these limits)")
    ap.add_argument("--reference", action="store_true", help="simulate the full reference diagram")
    add_compensation_arguments(ap)
    ap.add_argument("--uncertainty", type=positive_float, default=None, metavar="BAND",
                    help="also evaluate the law (and the other structure-aware families at the same limits) with "
                         "the model's frequencies off by up to +-BAND (0.1: 10 %%; 5 points): worst cases in "
                         "candidate.json, insensitivity.png")
    add_task_arguments(ap)
    add_out_argument(ap, "results/candidate")
    args = ap.parse_args(argv)
    check_law(ap, args.law)
    if args.uncertainty is not None and not args.uncertainty < 0.5:
        ap.error(f"argument --uncertainty: {args.uncertainty} must be < 0.5 (a fraction: 0.1 is 10 %)")
    check_before_work(ap, args)
    from weld_robot.evaluation.plan import law_on, make_plan
    from weld_robot.evaluation.plan import commanded_correction
    from weld_robot.reports.candidate import write_candidate
    from weld_robot.reports.path_error import plot_path_error
    from weld_robot.studies.candidate import evaluate_candidate
    try:
        plan = make_plan(scenario_of(args))
        the_law = law_on(plan, args.law, args.vmax, args.amax, args.jmax, args.duration)
        given = {"v_max": args.vmax, "a_max": args.amax, "j_max": args.jmax}
        extra = {"limits": {k: given[k] for k in law_limits(args.law)}}
        if args.uncertainty is not None:
            extra |= robust_summary(plan, the_law, args)
        r, rec = evaluate_candidate(plan, the_law, reference=args.reference, extra=extra)
        write_candidate(r, rec, args.out, args.law)
        mode = plan.compensation.mode
        plot_path_error({args.law: {mode: rec}}, (plan.tables.flex.s, plan.tables.flex.static_full),
                        args.out / "path_error.png", {mode: lambda x: commanded_correction(plan, x)})
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    compensate = plan.compensation.mode
    settle = r.get("settling_time_s")
    print(f"{args.law}: T = {r['Ob1_s']:.3f} s, energy {r['Ob2_J']:.2f} J, Ob3 (Eq 57, mm + rad) {r['Ob3_mm']:.3g}, "
          f"cruise {r['cruise_vibration_rms_mm']:.3g} mm RMS, residual {r['residual_rms_mm']:.3g} mm, settles "
          + ("beyond the hold" if settle is None else f"in {settle:.3f} s")
          + (f", feasible under Eq 58 (nearest limit: {r['binding_constraint']}); " if r["feasible"]
             else f", INFEASIBLE under Eq 58 (binding: {r['binding_constraint']}); ")
          + f"{r['duration_over_time_optimal_bound']:.2f} x the time-optimal bound {r['time_optimal_bound_s']:.3f} s")
    print(f"torch path error over the weld, compensation {compensate}: max {r['path_error_max_mm']:.4g} mm "
          f"(static {r['path_error_static_max_mm']:.3g}, quasi-static {r['path_error_quasi_static_max_mm']:.3g}, "
          f"oscillation {r['path_error_oscillation_max_mm']:.3g} mm), {r['path_error_max_mrad']:.3g} mrad; "
          f"wrote {args.out / 'candidate.json'}, joints.png, torch_vibration.png, path_error.png")
    if args.uncertainty is not None:
        print(f"over +-{args.uncertainty:.0%} frequency error, worst cruise {r['robust_cruise_worst_mm']:.3g} mm, "
              f"worst residual {r['robust_residual_worst_mm']:.3g} mm, worst path error "
              f"{r['robust_path_error_worst_mm']:.3g} mm; wrote insensitivity.png")
    return 0

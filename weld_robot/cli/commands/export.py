"""Export a chosen plan for a controller: the trajectory at a fixed rate, the planned torch pose
with the predicted elastic deviation, and a summary.

The plan is a scheme of an optimisation (--scheme A|B|C from --schemes schemes.json; for the
paper's tasks Table 6 when no file is given) or explicit limits (--vmax --amax --jmax; for the
laws timed under Eq 58, jerk_limited and robust_jerk_limited, --jmax alone).  Writes
OUT/trajectory.csv (t, then each joint's position, velocity and acceleration), OUT/torch.csv
(t, s, x, y, z, qw, qx, qy, qz, dx, dy, dz, ex, ey, ez) and OUT/plan.json (limits, objectives, scenario hash,
feasible_under_eq58 and the binding constraint; how a controller's quintic and cubic interpolation
of the samples meets the limits).  The columns and the message name the joints as the model file
does.  --format ros2 also writes trajectory.yaml and trajectory_bag/ (a trajectory_msgs/
JointTrajectory, YAML and rosbag2 MCAP).  A plan that breaks a limit of Eq 58, or whose
interpolation does, is refused, naming the constraint, unless --allow-infeasible.
"""
from __future__ import annotations

from pathlib import Path

from weld_robot import paper
from weld_robot.cli.args import (LIMITS, OneLineParser, add_compensation_arguments, add_law_argument, add_out_argument,
                                 add_scheme_arguments, add_task_arguments, check_before_work, check_law, fail, law_limits,
                                 positive_float, read_scheme, scenario_file, scenario_of)
from weld_robot.scenario import TASKS


def main(argv: list[str] | None = None, prog: str = "export_plan") -> int:
    """Evaluate the plan and write its three files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_task_arguments(ap)
    add_scheme_arguments(ap)
    add_law_argument(ap)
    ap.add_argument("--rate", type=positive_float, required=True, help="sample rate, Hz, 100 to 1000")
    ap.add_argument("--allow-infeasible", action="store_true",
                    help="write a plan that breaks a limit of Eq 58 (plan.json marks it)")
    ap.add_argument("--format", choices=("csv", "ros2"), default="csv",
                    help="csv: trajectory.csv, torch.csv, plan.json; ros2: those and trajectory.yaml, "
                         "trajectory_bag/ (trajectory_msgs/JointTrajectory)")
    add_compensation_arguments(ap)
    add_out_argument(ap, None)
    args = ap.parse_args(argv)
    check_law(ap, args.law)
    explicit = (args.vmax, args.amax, args.jmax)
    if args.scheme is not None and any(x is not None for x in explicit):
        ap.error("give either --scheme or --vmax/--amax/--jmax")
    needed = law_limits(args.law)
    if args.scheme is None and any(x is None for x, v in zip(explicit, LIMITS) if v in needed):
        ap.error("give --scheme A|B|C, or " + ("all of --vmax, --amax and --jmax" if len(needed) == 3 else
                 " and ".join(f"--{v.replace('_', '')}" for v in needed) + f" (law {args.law} takes no other)"))
    scenario = scenario_file(args)
    if args.scheme is not None:
        if args.schemes is not None:
            explicit = read_scheme(ap, args.schemes, args.scheme, needed, scenario)
        elif Path(scenario).resolve() in {p.resolve() for p in TASKS.values()}:
            p = paper.TABLE6[args.scheme]
            explicit = (p["v_max"], p["a_max"], p["j_max"])
        else:
            ap.error("argument --scheme: this scenario's schemes come from its optimisation: give --schemes FILE")
    if (Path(args.out) / "program.json").is_file():
        ap.error(f"argument --out: {args.out} holds a weld program's export (program.json); give another folder")
    check_before_work(ap, args)
    from weld_robot.reports.export import write_export
    from weld_robot.studies.export import export_plan
    try:
        scenario = scenario_of(args)
        export = export_plan(scenario, args.law, explicit, args.rate, allow_infeasible=args.allow_infeasible)
        write_export(export, args.out, ("csv", "ros2") if args.format == "ros2" else ("csv",))
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    plan = export["plan"]
    m = plan["objectives"]
    print(f"{args.law} over {plan['seam_length_m']:.4f} m: T = {plan['duration_s']:.3f} s, {plan['samples']} samples at "
          f"{args.rate:g} Hz, energy {m['Ob2_J']:.2f} J, Ob3 {m['Ob3_mm']:.3g} mm, feasible {m['feasible']}"
          + ("" if m["feasible"] else f" ({plan['binding_constraint']})")
          + f"; torch path error max {plan['torch_path_error']['without_compensation']['path_error_max_mm']:.3g} mm "
          f"without compensation" + ("" if scenario.compensation.mode == "none" else
                                     f", {plan['torch_path_error']['with_this_plan']['path_error_max_mm']:.3g} mm "
                                     f"with {scenario.compensation.mode} compensation")
          + f"; wrote {args.out / 'trajectory.csv'}, torch.csv, plan.json"
          + (", trajectory.yaml, trajectory_bag/" if args.format == "ros2" else ""))
    return 0

"""Run a scenario's weld program (its program: section): from home through every weld and back,
each weld's approach along the torch's axis onto the seam's start, the wait until the torch is
settled there within the weld's tolerance, the weld at its travel speed, the retract; the air
moves in joint space between them, Ruckig's time-optimal moves against the structure-aware ones at
the same joint limits (both holding Eq 58's torques).

Writes OUT/program.json (the timeline and its cycle time, the arc-on error at every weld's start,
the path error over every weld, the energy, every motion's Eq 58; the air moves' comparison, the export's check),
OUT/program.png (the timeline as a Gantt chart, the torch's distance from each seam's start over
the settle), and the whole cycle at --rate as ``weld-robot export`` writes a plan:
OUT/trajectory.csv (per joint, named after the model's joints, position, velocity, acceleration),
OUT/seam.csv (the weld served and the seam point the torch is held to; what ``weld-robot check
OUT`` measures the torch against), with --format ros2 also trajectory.yaml and trajectory_bag/.
The samples are checked as a controller interpolates them (quintic and cubic Hermite) against
Eq 58's limits.  A program that breaks Eq 58 (at its samples or between them) or never settles is
not exported (its program.json says why) unless --allow-infeasible.  --optimize runs NSGA-II over the air moves'
laws and limits (cycle time, energy, worst arc-on error; Eq 58 as constraints): OUT/optimize/.
--reference confirms every arc start on the reference diagram (CLIK, plant, the full structure;
minutes per weld): OUT/reference.json.
"""
from __future__ import annotations

from pathlib import Path

from weld_robot.cli.args import (OneLineParser, add_out_argument, add_run_arguments, add_task_arguments,
                                 check_before_work, fail, positive_float, scenario_of)


def _laws(ap, text: str | None) -> tuple[str, ...] | None:
    from weld_robot.evaluation.air_laws import AIR_FAMILIES
    if text is None:
        return None
    names = tuple(x.strip() for x in text.split(",") if x.strip())
    bad = [x for x in names if x not in AIR_FAMILIES]
    if bad or not names:
        ap.error(f"argument --laws: {bad[0] if bad else text!r} is not an air move's law; choose from "
                 f"{', '.join(AIR_FAMILIES)} (comma-separated)")
    return names


def main(argv: list[str] | None = None, prog: str = "program") -> int:
    """Study the program and write its files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_task_arguments(ap)
    add_out_argument(ap, "results/program")
    ap.add_argument("--rate", type=positive_float, default=100.0, help="the exported trajectory's rate, Hz, 100 to 1000")
    ap.add_argument("--format", choices=("csv", "ros2"), default="csv",
                    help="ros2 also writes trajectory.yaml and trajectory_bag/ (a trajectory_msgs/JointTrajectory)")
    ap.add_argument("--laws", default=None, metavar="A,B",
                    help="the air moves' laws compared (default ruckig and the structure-aware families but "
                         "robust_double_s, which takes seconds per law)")
    ap.add_argument("--allow-infeasible", action="store_true",
                    help="export a program that breaks Eq 58 or never settles (program.json marks it)")
    ap.add_argument("--optimize", action="store_true",
                    help="NSGA-II over the air moves' laws and limits (--pop, --gen, --seed, --workers)")
    add_run_arguments(ap, pop=40, gen=40)
    ap.add_argument("--reference", action="store_true",
                    help="confirm every arc start on the reference diagram (minutes per weld)")
    args = ap.parse_args(argv)
    laws = _laws(ap, args.laws)
    if not 100.0 <= args.rate <= 1000.0:
        ap.error(f"argument --rate: {args.rate:g} Hz is outside 100-1000 Hz")
    try:
        scenario = scenario_of(args)
    except ValueError as err:
        ap.error(str(err))
    if scenario.program is None:
        ap.error(f"{scenario.label}: has no program: section (weld_robot/scenario/program_checks.py shows one)")
    if (Path(args.out) / "plan.json").is_file():
        ap.error(f"argument --out: {args.out} holds a plan's export (plan.json); give another folder")
    check_before_work(ap, args)
    from weld_robot.cli.program_jobs import run_program
    try:
        return run_program(scenario, args, laws, prog)
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)

"""Track the weld path (paper Sec 4.1-4.2, Fig 12-15): dual-S timing, synchronous controller, plant.

Defaults: the paper's robot and Sec 5.1 task with scheme B's limits (Table 6).  Works for any
serial arm file with an end-effector frame name (--model, --frame, --q-start, --q-end, --radius,
--centre describe an arc on it), or any scenario's seam (--scenario FILE / --task NAME).  Writes
OUT/tracking.json, torch_pose.png and joints.png.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.cli.args import (OneLineParser, add_out_argument, add_task_arguments, check_before_work, fail,
                                 scenario_of)


def main(argv: list[str] | None = None, prog: str = "track_arc") -> int:
    """Track the arc or the scenario's seam and write its files; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    ap.add_argument("--model", type=Path, default=None, help="SDF/URDF of a serial arm (default: the paper's)")
    ap.add_argument("--frame", default=None, help="end-effector frame name (default: the paper's)")
    ap.add_argument("--q-start", type=float, nargs="+", default=None, help="rad (default: the paper's)")
    ap.add_argument("--q-end", type=float, nargs="+", default=None, help="rad (default: the paper's)")
    ap.add_argument("--radius", type=float, default=None, help="arc radius, m (default: the paper's)")
    ap.add_argument("--centre", type=float, nargs=3, default=None,
                    help="a point that fixes the arc's plane and side, m (default: the paper's)")
    ap.add_argument("--vmax", type=float, default=0.035, help="v_max along the path, m/s (Table 6's B)")
    ap.add_argument("--amax", type=float, default=0.036, help="a_max along the path, m/s^2 (Table 6's B)")
    ap.add_argument("--jmax", type=float, default=0.016, help="j_max along the path, m/s^3 (Table 6's B)")
    ap.add_argument("--gravity", type=float, default=None, help="|g|, m/s^2 (default: the paper's)")
    add_out_argument(ap, "results/track_arc")
    add_task_arguments(ap)
    args = ap.parse_args(argv)
    arc_flags = [a for a in ("model", "frame", "q_start", "q_end", "radius", "centre", "gravity")
                 if getattr(args, a) is not None]
    if (args.task or args.scenario or args.set) and arc_flags:
        ap.error(f"give either --task/--scenario or --{arc_flags[0].replace('_', '-')} (an arc on a model)")
    check_before_work(ap, args)
    from weld_robot.reports.tracking import write_tracking
    from weld_robot.scenario import PAPER_TASK, load_scenario
    from weld_robot.studies.tracking import track_arc, track_path
    from weld_robot.task import build_task
    limits = dict(v_max=args.vmax, a_max=args.amax, j_max=args.jmax)
    try:
        if args.task or args.scenario or args.set:
            task = build_task(scenario_of(args))
            result = track_path(model_file=task.dyn.model_file, frame=task.dyn.frame_name, path=task.path,
                                q_start=task.q_start, config=task.scenario.simulation,
                                gravity=task.dyn.gravity, **limits)
        else:
            paper = load_scenario(PAPER_TASK)
            arc = paper.seam.segments[0].arc
            result = track_arc(model_file=args.model or paper.file(paper.robot.model),
                               frame=args.frame or paper.robot.frame,
                               q_start=np.array(args.q_start if args.q_start is not None else paper.robot.q_start),
                               q_end=np.array(args.q_end if args.q_end is not None else arc.to_joints),
                               radius=args.radius if args.radius is not None else arc.radius,
                               centre=np.array(args.centre if args.centre is not None else arc.centre_hint),
                               config=paper.simulation,
                               gravity=args.gravity if args.gravity is not None else paper.robot.gravity,
                               **limits)
        s = write_tracking(result, args.out)
    except ValueError as err:
        return fail(prog, err)
    print(f"T = {s['duration_s']:.3f} s over L = {s['arc_length_m']:.4f} m; max torch error "
          f"{s['max_position_error_m']:.3g} m, {s['max_orientation_error_rad']:.3g} rad; "
          f"wrote {args.out / 'tracking.json'}")
    return 0

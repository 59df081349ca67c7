"""Track the weld arc (paper Sec 4.1-4.2, Fig 12-15): dual-S timing, synchronous controller, plant.

Defaults: the paper's robot and Sec 5.1 task with scheme B's limits (Table 6).  Works for any
serial arm file with an end-effector frame name.  Writes OUT/tracking.json, torch_pose.png and
joints.png.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.robot.params import load_params
from weld_robot.robot.sdf import DEFAULT_SDF, TORCH_FRAME
from weld_robot.studies.cli import OneLineParser, fail
from weld_robot.studies.tracking import track_arc
from weld_robot.systems.config import load_simulation_config


def main(argv: list[str] | None = None) -> int:
    p = load_params()
    ap = OneLineParser(prog="track_arc", description=__doc__)
    ap.add_argument("--model", type=Path, default=DEFAULT_SDF, help="SDF/URDF of a serial arm")
    ap.add_argument("--frame", default=TORCH_FRAME, help="end-effector frame name")
    ap.add_argument("--q-start", type=float, nargs="+", default=list(p.task.q_start), help="rad")
    ap.add_argument("--q-end", type=float, nargs="+", default=list(p.task.q_end), help="rad")
    ap.add_argument("--radius", type=float, default=p.task.radius, help="arc radius, m")
    ap.add_argument("--centre", type=float, nargs=3, default=p.task.centre,
                    help="a point that fixes the arc's plane and side, m")
    ap.add_argument("--vmax", type=float, default=0.035, help="m/s")
    ap.add_argument("--amax", type=float, default=0.036, help="m/s^2")
    ap.add_argument("--jmax", type=float, default=0.016, help="m/s^3")
    ap.add_argument("--gravity", type=float, default=p.gravity, help="|g|, m/s^2")
    ap.add_argument("--out", type=Path, default=Path("results/track_arc"))
    args = ap.parse_args(argv)
    try:
        s = track_arc(model_file=args.model, frame=args.frame, q_start=np.array(args.q_start),
                      q_end=np.array(args.q_end), radius=args.radius, centre=np.array(args.centre),
                      v_max=args.vmax, a_max=args.amax, j_max=args.jmax,
                      config=load_simulation_config(), gravity=args.gravity, out_dir=args.out)
    except ValueError as err:
        return fail("track_arc", err)
    print(f"T = {s['duration_s']:.3f} s over L = {s['arc_length_m']:.4f} m; max torch error "
          f"{s['max_position_error_m']:.3g} m, {s['max_orientation_error_rad']:.3g} rad; "
          f"wrote {args.out / 'tracking.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Where the torch is: its pose at the scenario's q_start (or at --q) and each joint's headroom
to its position limits, to write a seam from (its segments start at the torch at q_start).

Prints the torch frame's position (m, world frame), its orientation as Drake's roll-pitch-yaw
(deg; R = Rz(yaw) Ry(pitch) Rx(roll)) and as the rotation matrix (columns: the torch frame's x, y
and z axes in the world), and per joint q, its limits and the distance to each (rad and deg).
"""
from __future__ import annotations

import numpy as np

from weld_robot.cli.args import OneLineParser, add_task_arguments, fail, scenario_of


def main(argv: list[str] | None = None, prog: str = "pose") -> int:
    """Print the torch pose and the joints' headroom; the exit status."""
    ap = OneLineParser(prog=prog, description=__doc__)
    add_task_arguments(ap)
    ap.add_argument("--q", type=float, nargs="+", default=None, metavar="Q",
                    help="joint positions, rad, one per joint; default the scenario's robot.q_start")
    args = ap.parse_args(argv)
    from weld_robot.task import robot_dynamics
    try:
        s = scenario_of(args)
        arm = robot_dynamics(s).arm
        q = np.asarray(s.q_start if args.q is None else args.q, float)
        if q.shape != (arm.n,):
            what = "robot.q_start" if args.q is None else "--q"
            raise ValueError(f"{what} has {q.size} values; the arm in {s.robot.model} has {arm.n} joints")
    except (ValueError, RuntimeError) as err:
        return fail(prog, err)
    for line in pose_lines(arm, q, s.robot.frame, "robot.q_start" if args.q is None else "--q"):
        print(line)
    return 0


def pose_lines(arm, q: np.ndarray, frame: str, source: str) -> list[str]:
    """The report's lines: the torch pose of ``arm`` at ``q`` and the joints' headroom."""
    X = arm.pose(arm.context(q))
    p, R = X.translation(), X.rotation().matrix()
    rpy = np.degrees(arm.euler(arm.context(q)))
    fmt = lambda v, d=4: "[" + ", ".join(f"{x:.{d}f}" for x in v) + "]"
    lines = [f"torch frame {frame} at q = {fmt(q)} rad ({source}):",
             f"  position        {fmt(p)} m (world frame)",
             f"  roll-pitch-yaw  {fmt(rpy, 3)} deg (R = Rz(yaw) Ry(pitch) Rx(roll))",
             "  rotation matrix (columns: the torch's x, y, z axes in the world)"]
    lines += [f"    {fmt(row)}" for row in R]
    lines.append(f"  torch z axis   {fmt(R[:, 2])} (world frame)")
    lines.append("joint   q (rad)    lower (rad)  upper (rad)  headroom to lower       headroom to upper")
    for k, (qk, lo, hi) in enumerate(zip(q, arm.q_lower, arm.q_upper), start=1):
        below, above = qk - lo, hi - qk
        note = "  OUTSIDE its limits" if below < 0 or above < 0 else ""
        lines.append(f"{k:5d} {qk:+10.4f} {lo:+12.4f} {hi:+12.4f}  {room(below):>22s}  {room(above):>22s}{note}")
    return lines


def room(x: float) -> str:
    """A headroom in rad and deg ("unlimited" for an infinite limit)."""
    return "unlimited" if not np.isfinite(x) else f"{x:+.4f} rad ({np.degrees(x):+.1f} deg)"

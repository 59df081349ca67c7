"""The robot and its path: model.json and arm_poses.png (the arm at P_0 and P_f with the arc)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.studies.files import write_json
from weld_robot.studies.plotting import plot_arm_poses
from weld_robot.trajectory.task import task_arc


def arm_points(dyn: RobotDynamics, q: np.ndarray) -> dict[str, np.ndarray]:
    """World positions (m) of the welding robot's named pins at q (see models/README.md):
    shoulder S, rear-arm midpoint M, elbow E, pull-rod pin F, wrist joints W4-W6, torch tip, and
    the passive links' pins O_L, G, F_L (left) and P_R, N, M_R (right)."""
    L = dyn.params.links
    ctx = dyn.context(q)
    X = {n: dyn.plant.GetBodyByName(n).EvalPoseInWorld(ctx)
         for n in ("rear_arm", "rotating_arm", "forearm", "wrist", "flange")}
    pins = dyn.parallelogram.pin_positions(ctx)
    return {
        "S": X["rear_arm"].translation(),
        "M": X["rear_arm"].multiply([L.right_crank.length, 0.0, 0.0]),
        "E": X["rotating_arm"].translation(),
        "F": X["rotating_arm"].multiply([0.0, 0.0, L.rotating_arm_rear.length]),
        "W4": X["forearm"].translation(),
        "W5": X["wrist"].translation(),
        "W6": X["flange"].translation(),
        "tip": dyn.arm.pose(ctx).translation(),
        "O_L": pins["left_crank"][0], "G": pins["left_crank"][1], "F_L": pins["pull_rod"][1],
        "P_R": pins["right_crank"][0], "N": pins["right_crank"][1], "M_R": pins["auxiliary_rod"][1],
    }


def model_summary(dyn: RobotDynamics, out_dir: str | Path) -> dict:
    """Torch poses at P_0 and P_f, chord and arc length; writes model.json and arm_poses.png."""
    out_dir = Path(out_dir)
    t = dyn.params.task
    arc = task_arc(dyn)
    poses = {}
    for name, q in (("P_0", t.q_start), ("P_f", t.q_end)):
        ctx = dyn.context(q)
        poses[name] = {"q_deg": np.degrees(q), "torch_position_m": dyn.arm.pose(ctx).translation(),
                       "torch_euler_deg": np.degrees(dyn.arm.euler(ctx))}
    summary = {
        "poses": poses,
        "chord_m": arc.chord,
        "arc_length_m": arc.length,
        "arc_angle_deg": np.degrees(arc.angle),
        "arc_centre_m": arc.centre,
        "attitude_change_deg": np.degrees(arc.rotation_angle),
        "paper_implied_arc_length_m": paper.IMPLIED_ARC_LENGTH_M,
    }
    write_json(summary, out_dir / "model.json")
    s = np.linspace(0, arc.length, 60)
    plot_arm_poses([("P_0", arm_points(dyn, t.q_start)), ("P_f", arm_points(dyn, t.q_end))],
                   out_dir / "arm_poses.png", arc=arc.position(s),
                   title=f"weld arc: chord {arc.chord:.4f} m, length {arc.length:.4f} m (R = {t.radius} m)")
    return summary

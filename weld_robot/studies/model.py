"""The robot and its path: the torch poses at the seam's ends, its length and shape (model.json),
and the welding robot's pins at them (arm_poses.png)."""
from __future__ import annotations


import numpy as np

from weld_robot import paper
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.task import Task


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


def model_summary(task: Task) -> tuple[dict, dict | None]:
    """Torch poses at the start and end of the seam, and its length (model.json's content); and
    for the welding robot what arm_poses.png draws (its named pins at each end, the seam's
    points and a title), else None."""
    dyn, path = task.dyn, task.path
    ends = {"start": task.q_start}
    arc = task.scenario.seam.segments[-1].arc
    if arc is not None and arc.to_joints is not None:
        ends["end"] = np.asarray(arc.to_joints, float)
    poses = {}
    for name, q in ends.items():
        ctx = dyn.context(q)
        poses[name] = {"q_deg": np.degrees(q), "torch_position_m": dyn.arm.pose(ctx).translation(),
                       "torch_euler_deg": np.degrees(dyn.arm.euler(ctx))}
    summary = {"scenario": str(task.scenario.source), "poses": poses, "arc_length_m": path.length,
               "attitude_change_deg": np.degrees(path.rotation_angle),
               "paper_implied_arc_length_m": paper.IMPLIED_ARC_LENGTH_M}
    for key in ("chord", "angle", "centre"):
        if hasattr(path, key):
            value = getattr(path, key)
            summary[{"chord": "chord_m", "angle": "arc_angle_deg", "centre": "arc_centre_m"}[key]] = (
                np.degrees(value) if key == "angle" else value)
    if dyn.params is None:
        return summary, None
    title = f"weld path: length {path.length:.4f} m"
    if hasattr(path, "chord"):
        title = f"weld arc: chord {path.chord:.4f} m, length {path.length:.4f} m (R = {path.radius} m)"
    drawing = {"arms": [(name, arm_points(dyn, q)) for name, q in ends.items()],
               "path": path.position(np.linspace(0, path.length, 60)), "title": title}
    return summary, drawing

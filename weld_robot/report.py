"""Result files: atomic JSON writing and the model summary (arm at P_0 and P_f, the arc)."""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from weld_robot.dynamics import RobotDynamics
from weld_robot.path import ArcPath
from weld_robot.plotting import plot_arm_poses


def _plain(obj):
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def write_json(data: dict, path: str | Path) -> Path:
    """Write ``data`` as indented JSON atomically (temporary file, fsync, rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as f:
        json.dump(_plain(data), f, indent=2)
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)
    return path


def task_arc(dyn: RobotDynamics) -> ArcPath:
    """The Sec 5.1 weld arc for the robot's torch poses at P_0 and P_f."""
    t = dyn.params.task
    return ArcPath(dyn.arm.pose(t.q_start), dyn.arm.pose(t.q_end), t.radius, t.centre)


def model_summary(dyn: RobotDynamics, out_dir: str | Path) -> dict:
    """Torch poses at P_0 and P_f, chord and arc length; writes model.json and arm_poses.png."""
    out_dir = Path(out_dir)
    t = dyn.params.task
    arc = task_arc(dyn)
    poses = {}
    for name, q in (("P_0", t.q_start), ("P_f", t.q_end)):
        X = dyn.arm.pose(q)
        poses[name] = {"q_deg": np.degrees(q), "torch_position_m": X.translation(),
                       "torch_euler_deg": np.degrees(dyn.arm.euler(q))}
    summary = {
        "poses": poses,
        "chord_m": arc.chord,
        "arc_length_m": arc.length,
        "arc_angle_deg": np.degrees(arc.angle),
        "arc_centre_m": arc.centre,
        "attitude_change_deg": np.degrees(arc.rotation_angle),
        "paper_implied_arc_length_m": 0.2913,
    }
    write_json(summary, out_dir / "model.json")
    s = np.linspace(0, arc.length, 60)
    plot_arm_poses([("P_0", dyn.points(t.q_start)), ("P_f", dyn.points(t.q_end))],
                   out_dir / "arm_poses.png", arc=arc.position(s),
                   title=f"weld arc: chord {arc.chord:.4f} m, length {arc.length:.4f} m (R = {t.radius} m)")
    return summary

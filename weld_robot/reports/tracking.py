"""The tracking study's files: tracking.json, torch_pose.png and joints.png (Fig 12-15 style)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plot_joint_curves, plot_torch_motion


def write_tracking(result: tuple[dict, dict], out_dir: str | Path) -> dict:
    """Write a :func:`weld_robot.studies.tracking.track_path` result; returns its summary."""
    summary, series = result
    t, p, euler, q, v, qdd_cmd = (series[k] for k in ("t", "p", "euler", "q", "v", "qdd_cmd"))
    duration = summary["duration_s"]
    out_dir = Path(out_dir)
    write_json(summary, out_dir / "tracking.json")
    plot_torch_motion(t, p, euler, out_dir / "torch_pose.png",
                      title=f"torch position and attitude (T = {duration:.3f} s)")
    plot_joint_curves(t, {"angle (deg)": np.degrees(q), "speed (rad/s)": v, "acceleration (rad/s$^2$)": qdd_cmd},
                      out_dir / "joints.png", title="joint angle, speed and acceleration (Fig 13-15 style)")
    return summary

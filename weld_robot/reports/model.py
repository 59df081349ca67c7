"""The robot and its path: model.json and arm_poses.png (the arm at P_0 and P_f with the arc;
:func:`weld_robot.studies.model.model_summary`)."""
from __future__ import annotations

from pathlib import Path

from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plot_arm_poses


def write_model(summary: dict, drawing: dict | None, out_dir: str | Path) -> Path:
    """model.json, and arm_poses.png when there is a drawing."""
    out_dir = Path(out_dir)
    path = write_json(summary, out_dir / "model.json")
    if drawing is not None:
        plot_arm_poses(drawing["arms"], out_dir / "arm_poses.png", arc=drawing["path"], title=drawing["title"])
    return path

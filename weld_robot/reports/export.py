"""An exported plan's files: trajectory.csv (joint positions, rates and accelerations at a fixed
rate, the columns named after the model's joints), torch.csv (the planned torch pose and the
predicted elastic deviation of the torch) and plan.json
(:func:`weld_robot.studies.export.export_plan`); with the ROS 2 format also trajectory.yaml and
trajectory_bag/ (:mod:`weld_robot.reports.ros2`)."""
from __future__ import annotations

from pathlib import Path

from weld_robot.reports.files import write_csv, write_json

FORMATS = ("csv", "ros2")


def remove_earlier_outputs(out_dir: str | Path) -> None:
    """Remove what an earlier export under ``out_dir`` left beside its samples and a new export
    may not write again: the ROS 2 files, and a check of the earlier samples."""
    from weld_robot.reports.check import remove_stale_check
    from weld_robot.reports.ros2 import remove_stale
    remove_stale(out_dir)
    remove_stale_check(out_dir)


def write_export(export: dict, out_dir: str | Path, formats: tuple[str, ...] = ("csv",)) -> list[Path]:
    """trajectory.csv, torch.csv and plan.json under ``out_dir``; with "ros2" in ``formats`` also
    the JointTrajectory as YAML and as a rosbag2 (MCAP).  plan.json is written last and lists
    what was written."""
    bad = [f for f in formats if f not in FORMATS]
    if bad:
        raise ValueError(f"export format {bad[0]!r}: choose from {', '.join(FORMATS)}")
    out_dir = Path(out_dir)
    written = [write_csv(out_dir / f"{name}.csv", header, rows) for name, (header, rows) in
               (("trajectory", export["trajectory"]), ("torch", export["torch"]))]
    plan = dict(export["plan"])
    files = dict(plan.get("files", {}))
    remove_earlier_outputs(out_dir)
    if "ros2" in formats:
        from weld_robot.reports.ros2 import MSGTYPE, TOPIC, write_ros2
        _, rows = export["trajectory"]
        n = (rows.shape[1] - 1) // 3
        written += write_ros2(out_dir, plan["joint_names"], rows[:, 0], rows[:, 1:1 + n], rows[:, 1 + n:1 + 2 * n],
                              rows[:, 1 + 2 * n:])
        files["trajectory.yaml"] = f"the plan as one {MSGTYPE} message, YAML as ros2 topic echo prints it"
        files["trajectory_bag"] = f"a rosbag2 (MCAP storage) holding that message on {TOPIC}"
    plan["files"] = files
    return written + [write_json(plan, out_dir / "plan.json")]

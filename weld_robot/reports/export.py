"""An exported plan's files: trajectory.csv (joint positions, rates and accelerations at a fixed
rate), torch.csv (the planned torch pose and the predicted elastic deviation of the torch) and
plan.json (:func:`weld_robot.studies.export.export_plan`)."""
from __future__ import annotations

from pathlib import Path

from weld_robot.reports.files import write_csv, write_json


def write_export(export: dict, out_dir: str | Path) -> list[Path]:
    """trajectory.csv, torch.csv and plan.json under ``out_dir``."""
    out_dir = Path(out_dir)
    written = [write_csv(out_dir / f"{name}.csv", header, rows) for name, (header, rows) in
               (("trajectory", export["trajectory"]), ("torch", export["torch"]))]
    return written + [write_json(export["plan"], out_dir / "plan.json")]

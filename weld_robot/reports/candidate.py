"""One candidate (Fig 13-17): its metrics as candidate.json and its joint and torch figures."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.metrics import COMPONENTS
from weld_robot.evaluation.objectives import UNIT
from weld_robot.evaluation.record import CandidateRecord
from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plot_joint_curves, plt, save


def plot_candidate(rec: CandidateRecord, out_dir: Path, title: str) -> None:
    """joints.png (Fig 13-16 style) and torch_vibration.png (Fig 17 style)."""
    plot_joint_curves(rec.t, {"angle (deg)": np.degrees(rec.q), "speed (rad/s)": rec.v,
                              "acceleration (rad/s$^2$)": rec.a, "motor torque (N m)": rec.motor_torque},
                      out_dir / "joints.png", title=f"{title}: joints (Fig 13-16 style)")
    fig, axs = plt.subplots(2, 3, figsize=(12, 5.5), sharex=True)
    eps = rec.torch_vibration * UNIT
    for i, name in enumerate(COMPONENTS):
        ax = axs[i // 3, i % 3]
        ax.plot(rec.t, eps[:, i])
        ax.axvline(rec.duration, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel(name.replace("_", " (") + ")"); ax.grid(alpha=0.3)
    for ax in axs[1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(f"{title}: torch elastic displacement, motion-induced (Fig 17 style; dotted: stop)")
    fig.tight_layout()
    save(fig, out_dir / "torch_vibration.png")


def write_candidate(summary: dict, rec: CandidateRecord, out_dir: str | Path, title: str) -> Path:
    """candidate.json, joints.png and torch_vibration.png under ``out_dir``."""
    out_dir = Path(out_dir)
    path = write_json(summary, out_dir / "candidate.json")
    plot_candidate(rec, out_dir, title)
    return path

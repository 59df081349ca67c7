"""The quintic comparison's files (Sec 5.2, Fig 18): compare.json and fig18_compare.png."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save


def write_compare(out: dict, records: dict, out_dir: str | Path) -> Path:
    """compare.json and fig18_compare.png of :func:`weld_robot.studies.compare.compare`'s result."""
    out_dir = Path(out_dir)
    path = write_json(out, out_dir / "compare.json")
    plot_compare(out, records, out_dir / "fig18_compare.png")
    return path


def plot_compare(out: dict, records: dict, path: Path) -> None:
    """Fig 18 style: energy and Eq 57 of every law, the torch displacement of the dual-S B and the
    quintic, and the first-mode sweep."""
    rows, sweep, f1, claim = out["laws"], out["first_mode_sweep"], out["first_mode_hz"], paper.QUINTIC["Ob3_change"]
    fig, axs = plt.subplots(1, 4, figsize=(19, 5.2))
    names = list(rows)
    pos = np.arange(len(names))
    axs[0].barh(pos, [rows[n]["energy_J"] for n in names]); axs[0].set_xlabel("Ob2 energy (J)")
    axs[1].barh(pos, [rows[n]["Ob3_mm"] * 1e3 for n in names]); axs[1].set_xlabel("Eq 57 Ob3 (µm + mrad)")
    for a in axs[:2]:
        a.set_yticks(pos, [n.replace("_", " ") for n in names], fontsize=8)
        a.invert_yaxis()
    axs[1].set_yticklabels([])
    for n, rec in records.items():
        axs[2].plot(rec.t, np.linalg.norm(rec.torch_vibration[:, :3], axis=1) * 1e6, label=n.replace("_", " "))
    axs[2].set_xlabel("t (s)"); axs[2].set_ylabel("|torch elastic displacement| (µm)")
    axs[2].legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    fs = [r["first_mode_hz"] for r in sweep]
    axs[3].plot(fs, [r["Ob3_ratio"] for r in sweep], marker="o", label="Eq 57")
    axs[3].plot(fs, [r["residual_ratio"] for r in sweep], marker="s", label="residual after the stop")
    axs[3].axhline(1 + claim, color="k", ls=":", lw=0.8, label="the paper's -43 %")
    axs[3].axvline(f1, color="0.5", ls="--", lw=0.8)
    axs[3].set_xlabel("first natural frequency (Hz)"); axs[3].set_ylabel("dual-S B / quintic")
    axs[3].legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=2)
    for a in axs:
        a.grid(alpha=0.3)
    fig.suptitle("dual-S scheme B against the quintic and two more baselines (Fig 18 style)")
    fig.tight_layout()
    save(fig, path)



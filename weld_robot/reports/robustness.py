"""insensitivity.png: each law's ringing and path error against the frequency error of the model
(:mod:`weld_robot.evaluation.robustness`)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.robustness import ROBUST
from weld_robot.reports.plotting import plt, save

TITLES = {"cruise_vibration_rms_mm": "cruise vibration RMS (µm)", "residual_rms_mm": "residual vibration RMS (µm)",
          "path_error_max_mm": "torch path error, max over the weld (µm)"}


def write_insensitivity(ev, point: tuple[float, float, float], out_dir: Path, band: float = 0.1,
                        families=("double_s", "synced_double_s", "zv_double_s", "zvd_double_s", "robust_double_s")) -> dict:
    """The families at one point of limits, each tuned to the nominal model, on the structure
    with its frequencies off by up to +-band: insensitivity.json and insensitivity.png; returns
    the json's content with ``winner``: the family with the least worst-case residual among those
    within 8 % of the dual-S's time."""
    from weld_robot.evaluation.robustness import insensitivity
    from weld_robot.reports.files import write_json
    laws = {f: ev.law(f, *point) for f in families}
    result = insensitivity(ev, laws, band) | {"limits": list(point)}
    base = result["laws"]["double_s"]
    for row in result["laws"].values():
        row["time_vs_double_s"] = row["duration_s"] / base["duration_s"] - 1
        row["worst_cruise_vs_double_s_nominal"] = row["robust_cruise_worst_mm"] / base["cruise_vibration_rms_mm_nominal"]
        row["worst_residual_vs_double_s_nominal"] = row["robust_residual_worst_mm"] / base["residual_rms_mm_nominal"]
    quick = {f: r for f, r in result["laws"].items() if r["time_vs_double_s"] <= 0.08}
    result["winner"] = min(quick, key=lambda f: quick[f]["robust_residual_worst_mm"])
    out_dir = Path(out_dir)
    write_json(result, out_dir / "insensitivity.json")
    plot_insensitivity(result, out_dir / "insensitivity.png")
    return result


def plot_insensitivity(result: dict, path: Path, highlight: str | None = None) -> Path:
    """One panel per metric, every law's curve against the frequency error (%), log scale."""
    e = np.array(result["frequency_errors"]) * 100
    fig, axs = plt.subplots(1, len(ROBUST), figsize=(15, 4.3))
    for ax, key in zip(axs, ROBUST):
        for k, (name, row) in enumerate(result["laws"].items()):
            ax.semilogy(e, np.maximum(np.array(row["series"][key]) * 1e3, 1e-6), marker="o", color=f"C{k}",
                        lw=2.5 if name == highlight else 1.2,
                        label=f"{name.replace('_', ' ')} (T {row['duration_s']:.3f} s)")
        ax.set_xlabel("frequency error of the model (%)"); ax.set_title(TITLES[key], fontsize=10)
        ax.grid(alpha=0.3, which="both")
    handles, labels = axs[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=min(len(labels), 5))
    fig.suptitle("insensitivity: each law tuned to the nominal model, evaluated with every frequency scaled")
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return save(fig, path)

"""insensitivity.png: each law's ringing and path error against the frequency error of the model
(:mod:`weld_robot.studies.robustness`)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.reports.files import write_json
from weld_robot.studies.robustness import ROBUST
from weld_robot.reports.plotting import plt, save

#: each panel's title, scale from mm, and whether its axis is logarithmic (the ringing spans decades;
#: the path error, the sag, changes by tens of per cent)
PANELS = {"cruise_vibration_rms_mm": ("cruise vibration RMS (µm)", 1e3, True),
          "residual_rms_mm": ("residual vibration RMS (µm)", 1e3, True),
          "path_error_max_mm": ("torch path error, max over the weld (mm)", 1.0, False)}


def write_insensitivity(result: dict, out_dir: Path) -> Path:
    """insensitivity.json and insensitivity.png of
    :func:`weld_robot.studies.robustness.insensitivity_at`'s result."""
    out_dir = Path(out_dir)
    path = write_json(result, out_dir / "insensitivity.json")
    plot_insensitivity(result, out_dir / "insensitivity.png")
    return path


def plot_insensitivity(result: dict, path: Path, highlight: str | None = None) -> Path:
    """One panel per metric, every law's curve against the frequency error (%), log scale."""
    e = np.array(result["frequency_errors"]) * 100
    fig, axs = plt.subplots(1, len(ROBUST), figsize=(15, 4.3))
    for ax, key in zip(axs, ROBUST):
        title, scale, log = PANELS[key]
        for k, (name, row) in enumerate(result["laws"].items()):
            y = np.array(row["series"][key]) * scale
            (ax.semilogy if log else ax.plot)(e, np.maximum(y, 1e-6) if log else y, marker="o", color=f"C{k}",
                                              lw=2.5 if name == highlight else 1.2,
                                              label=f"{name.replace('_', ' ')} (T {row['duration_s']:.3f} s)")
        ax.set_xlabel("frequency error of the model (%)"); ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3, which="both")
    handles, labels = axs[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=min(len(labels), 5))
    fig.suptitle("insensitivity: each law tuned to the nominal model, evaluated with every frequency scaled")
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    return save(fig, path)

"""compare_laws' files: laws.json and laws.png (time against cruise and residual vibration, every
family's feasible front, each regime)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.studies.compare_laws import METRICS
from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save

COLOURS = {"double_s": "C0", "synced_double_s": "C3", "zv_double_s": "C2", "zvd_double_s": "C1", "quintic": "C4",
           "synced2_double_s": "C5", "robust_double_s": "C6", "jerk_limited": "C7", "robust_jerk_limited": "C8"}


def plot_laws(result: dict, path: Path) -> None:
    """Time against cruise vibration and against residual vibration, every family, each regime."""
    regimes = list(result["regimes"])
    fig, axs = plt.subplots(len(regimes), 2, figsize=(11, 4 * len(regimes)), squeeze=False)
    for i, regime in enumerate(regimes):
        reg = result["regimes"][regime]
        for j, vib in enumerate(METRICS):
            ax = axs[i, j]
            for fam, v in reg["objectives"][vib]["families"].items():
                F = np.array(v["front"]["F"]).reshape(-1, 3)
                order = np.argsort(F[:, 0])
                ax.plot(F[order, 0], F[order, 2] * 1e3, marker=".", ls="", color=COLOURS.get(fam), label=fam)
            robust = reg["objectives"][vib].get("robust")
            for fam, v in (robust or {}).get("families", {}).items():
                F = np.array(v["front"]["F"]).reshape(-1, 3)
                order = np.argsort(F[:, 0])
                ax.plot(F[order, 0], F[order, 2] * 1e3, ls="--", lw=1, color=COLOURS.get(fam),
                        label=f"{fam}, worst over +-{robust['band']:.0%}")
            ax.axvline(reg["scheme_B"]["duration_s"], color="0.5", ls="--", lw=0.8, label="scheme B's duration")
            if "time_optimal_bound" in result:
                bound = result["time_optimal_bound"]["duration_s"]
                ax.axvline(bound, color="k", ls=":", lw=1.0, label=f"time-optimal bound {bound:.3f} s")
            ax.set_yscale("log")
            ax.set_xlabel("Ob1 time (s)"); ax.set_ylabel(f"{vib} vibration RMS (µm)")
            ax.set_title(f"{regime} regime: time against {vib} vibration (feasible fronts)", fontsize=9)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, path)


def write_laws(result: dict, out_dir: str | Path) -> dict:
    """laws.json and laws.png of a :func:`weld_robot.studies.compare_laws.compare_laws`
    result; returns it."""
    out_dir = Path(out_dir)
    write_json(result, out_dir / "laws.json")
    plot_laws(result, out_dir / "laws.png")
    return result

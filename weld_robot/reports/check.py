"""check.json and check.png: an exported plan checked on a model or against a measured torch path
(:mod:`weld_robot.studies.check`, :mod:`weld_robot.studies.measured`)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save


def plot_check(result: dict, path: Path) -> Path:
    """The torch path error along the seam: |position error| (mm) against the arc length, the
    weld window shaded (a model's check), or the measured cross-track error and along-track lag."""
    fig, ax = plt.subplots(figsize=(9.5, 4.5))
    ser = result["series"]
    s = np.asarray(ser["s"]) * 1e3
    if "e" in ser:
        t, e = np.asarray(ser["t"]), np.asarray(ser["e"])
        w0, w1 = result["weld_window_s"]
        err = np.linalg.norm(e[:, :3], axis=1) * 1e3
        ax.plot(s, err, color="C0", label=f"{result['mode']} check on {Path(result['scenario']).name}")
        inside = (t >= w0) & (t <= w1)
        ax.plot(s[inside], err[inside], color="C3", lw=2, label="over the weld")
        p = result.get("predicted_by_export", {}).get("path_error_max_mm")
        if p is not None:
            ax.axhline(p, color="k", ls="--", lw=1, label=f"export's predicted max {p:.3g} mm")
        ax.set_ylabel("|torch position error| (mm)")
    else:
        ax.plot(s, np.linalg.norm(np.asarray(ser["cross_track"]), axis=1) * 1e3, label="cross-track (smoothed)")
        ax.plot(s, np.asarray(ser["lag"]) * 1e3, label="along-track lag")
        ax.set_ylabel("mm")
    ax.set_xlabel("arc length along the seam (mm)")
    ax.set_title("torch path error along the seam")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return save(fig, path)


def remove_stale_check(out_dir: str | Path) -> None:
    """Remove check.json and check.png left under ``out_dir`` by a check of an earlier export there
    (they would otherwise describe samples that are no longer there)."""
    for name in ("check.json", "check.png"):
        (Path(out_dir) / name).unlink(missing_ok=True)


def write_check(result: dict, out_dir: str | Path) -> list[Path]:
    """check.json (the result without its series) and check.png under ``out_dir``."""
    out_dir = Path(out_dir)
    body = {k: v for k, v in result.items() if k != "series"}
    return [write_json(body, out_dir / "check.json"), plot_check(result, out_dir / "check.png")]


def plot_program_check(result: dict, path: Path) -> Path:
    """A program's check: per weld the torch's distance from the seam point it is held to (mm, log
    scale) against the time from the arc on, the tolerance dashed, the weld shaded."""
    welds = result["welds"]
    fig, axes = plt.subplots(1, len(welds), figsize=(4.2 * len(welds), 3.8), squeeze=False)
    for ax, w, ser in zip(axes[0], welds, result["series"]):
        t, e = np.asarray(ser["t"]), np.asarray(ser["e"])
        w0, w1 = ser["weld_window_s"]
        ax.semilogy(t - w0, np.maximum(np.linalg.norm(e[:, :3], axis=1) * 1e3, 1e-6), lw=0.9)
        ax.axvspan(0.0, w1 - w0, color="tab:green", alpha=0.12, label="weld")
        ax.axhline(w["arc_on_tolerance_mm"], color="0.3", ls="--", lw=0.8, label="arc-on tolerance")
        ax.set_title(f"weld {w['weld']}: arc-on error {w['arc_on_error_mm'] * 1e3:.3g} µm", fontsize=9)
        ax.set_xlabel("t from the arc on (s)")
        ax.set_ylabel("|torch - seam point| (mm)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle(f"{result['mode']} check on {Path(result['scenario']).name}", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def write_program_check(result: dict, out_dir: str | Path) -> list[Path]:
    """check.json (without the series) and check.png of a program's check under ``out_dir``."""
    out_dir = Path(out_dir)
    body = {k: v for k, v in result.items() if k != "series"}
    return [write_json(body, out_dir / "check.json"), plot_program_check(result, out_dir / "check.png")]

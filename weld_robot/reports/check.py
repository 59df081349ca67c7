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


def write_check(result: dict, out_dir: str | Path) -> list[Path]:
    """check.json (the result without its series) and check.png under ``out_dir``."""
    out_dir = Path(out_dir)
    body = {k: v for k, v in result.items() if k != "series"}
    return [write_json(body, out_dir / "check.json"), plot_check(result, out_dir / "check.png")]

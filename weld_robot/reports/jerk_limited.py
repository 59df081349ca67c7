"""The jerk-limited comparison's files: jerk_limited.json and jerk_limited.png (duration against
j_max for the jerk-limited law, the fastest feasible dual-S and the bounds; each law's ringing at
the compared jerk limits, nominal and worst over the frequency band)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plt, save

LABELS = {"double_s": "fastest feasible dual-S (grid)", "jerk_limited": "jerk-limited time-optimal",
          "robust_jerk_limited": "robust jerk-limited"}
COLOURS = {"double_s": "C0", "jerk_limited": "C3", "robust_jerk_limited": "C2"}


def plot_jerk(result: dict, path: Path) -> None:
    """Left: duration (s) against j_max (m/s^3, log); right: cruise and residual RMS (um, log),
    nominal (filled) and worst over the band (open), per law and compared j_max."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.5))
    sw = result["sweep"]
    j = np.array([r["j_max"] for r in sw])
    ax.plot(j, [r["jerk_limited_s"] for r in sw], "o-", color=COLOURS["jerk_limited"], label=LABELS["jerk_limited"])
    ds = [(r["j_max"], r["double_s_s"]) for r in sw if r["double_s_s"] is not None]
    ax.plot(*zip(*ds), "s--", color=COLOURS["double_s"], label=LABELS["double_s"] + " (its jerk up to j_max)")
    at = [(r["j_max"], r.get("double_s_at_j_max_s")) for r in sw if r.get("double_s_at_j_max_s") is not None]
    if any(r.get("double_s_at_j_max_s") not in (None, r["double_s_s"]) for r in sw):
        ax.plot(*zip(*at), "s", mfc="none", color=COLOURS["double_s"], label="the same, running at j_max itself")
    ax.plot(j, [r["lower_bound_s"] for r in sw], ":", color="0.4",
            label="lower bound with the jerk limit (the dual-S at the bound's peak speed)")
    for p in result["points"]:
        r = p["laws"]["robust_jerk_limited"]
        ax.plot(p["j_max"], r["duration_s"], "^", color=COLOURS["robust_jerk_limited"],
                label=LABELS["robust_jerk_limited"] if p is result["points"][0] else None)
    bound = result["time_optimal_bound"]["duration_s"]
    ax.axhline(bound, color="k", lw=1, label=f"time-optimal bound, no jerk limit ({bound:.3f} s)")
    ax.set_xscale("log")
    ax.set_xlabel("j_max (m/s³)"); ax.set_ylabel("duration (s)")
    ax.set_title("rest-to-rest duration under Eq 58 against the path jerk limit", fontsize=9)
    ax.grid(alpha=0.3, which="both"); ax.legend(fontsize=7)
    width = 0.12
    for k, p in enumerate(result["points"]):
        for i, (name, row) in enumerate(p["laws"].items()):
            for m, (key, worst) in enumerate((("cruise_vibration_rms_mm", "worst_cruise_mm"),
                                               ("residual_rms_mm", "worst_residual_mm"))):
                x = k + (i - 1) * 2.2 * width + m * width
                bx.plot(x, row[key] * 1e3, "o" if m == 0 else "s", color=COLOURS[name],
                        label=f"{LABELS[name]}, {'cruise' if m == 0 else 'residual'}" if k == 0 else None)
                bx.plot(x, row[worst] * 1e3, "o" if m == 0 else "s", mfc="none", color=COLOURS[name])
                bx.plot([x, x], [row[key] * 1e3, row[worst] * 1e3], color=COLOURS[name], lw=0.8)
    bx.set_xticks(range(len(result["points"])), [f"j_max {p['j_max']:g}" for p in result["points"]])
    bx.set_yscale("log"); bx.set_ylabel("RMS (µm): nominal (filled), worst over the band (open)")
    band = result["points"][0]["band"] if result["points"] else 0.0
    bx.set_title(f"cruise (circles) and residual (squares) ringing, worst over ±{band:.0%} frequency error", fontsize=9)
    bx.grid(alpha=0.3, which="both"); bx.legend(fontsize=6)
    fig.tight_layout()
    save(fig, path)


def write_jerk(result: dict, out_dir: str | Path) -> dict:
    """jerk_limited.json and jerk_limited.png of a
    :func:`weld_robot.studies.jerk_limited.compare_jerk` result; returns it."""
    out_dir = Path(out_dir)
    write_json(result, out_dir / "jerk_limited.json")
    plot_jerk(result, out_dir / "jerk_limited.png")
    return result

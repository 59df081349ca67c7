"""A studied weld program's files: program.json (:func:`weld_robot.studies.program_summary.
program_summary`), program.png (the timeline as a Gantt chart, and the torch's distance from each
seam's start over the settle, the chosen air moves against Ruckig's), and the cycle exported as
``weld-robot export`` writes a plan: trajectory.csv (the joints at a fixed rate, named as the
model names them), seam.csv (the seam point the torch is held to), the ROS 2 files on request."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.program_eval import ProgramResult
from weld_robot.reports.export import FORMATS, remove_earlier_outputs
from weld_robot.reports.files import write_csv, write_json
from weld_robot.reports.plotting import plt, save

COLOURS = {"air": "tab:blue", "approach": "tab:cyan", "settle": "tab:red", "dwell": "tab:orange",
           "weld": "tab:green", "retract": "tab:purple"}


def _gantt(ax, result: ProgramResult, row: float) -> set[str]:
    """One timeline as a row of bars, its cycle time after it; the kinds it shows."""
    shown = set()
    for e in result.timeline:
        if e["duration_s"] > 0:
            ax.barh(row, e["duration_s"], left=e["start_s"], height=0.6, color=COLOURS[e["kind"]], edgecolor="white",
                    lw=0.5)
            shown.add(e["kind"])
    ax.text(result.cycle_s, row, f" {result.cycle_s:.2f} s", va="center", fontsize=8)
    return shown


def plot_program(chosen: ProgramResult, baseline: ProgramResult, path: str | Path) -> Path:
    """program.png: the two timelines and, per weld, the torch's distance from the seam's start
    after the approach's stop (log scale; the tolerance dashed)."""
    n = len(chosen.arc_starts)
    fig = plt.figure(figsize=(12, 3.2 + 2.6 * ((n + 2) // 3)))
    grid = fig.add_gridspec(1 + (n + 2) // 3, 3, height_ratios=[1.1] + [1.0] * ((n + 2) // 3))
    ax = fig.add_subplot(grid[0, :])
    shown = _gantt(ax, chosen, 1.0) | _gantt(ax, baseline, 0.0)
    ax.set_yticks([0, 1], ["Ruckig's air moves,\nthen a wait", "the chosen\nair moves"])
    ax.set_xlabel("t (s)")
    ax.set_xlim(0, max(chosen.cycle_s, baseline.cycle_s) * 1.08)
    for kind, colour in COLOURS.items():
        if kind in shown:
            ax.barh(np.nan, 0, color=colour, label=kind)
    ax.legend(ncol=6, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, 1.28))
    for k, (a, b) in enumerate(zip(chosen.arc_starts, baseline.arc_starts)):
        axk = fig.add_subplot(grid[1 + k // 3, k % 3])
        for arc, label, colour in ((b, "Ruckig", "tab:red"), (a, "chosen", "tab:blue")):
            if len(arc.tau):
                axk.semilogy(arc.tau, np.maximum(arc.distance_mm, 1e-6), color=colour, lw=0.9,
                             label=f"{label}: wait {arc.wait_s:.2f} s")
        axk.axhline(a.tolerance_mm, color="0.3", ls="--", lw=0.8, label=f"arc-on tolerance {a.tolerance_mm:g} mm")
        axk.set_title(f"weld {k + 1}: torch from the seam's start", fontsize=9)
        axk.set_xlabel("s after the approach's stop"); axk.set_ylabel("mm")
        axk.legend(fontsize=7); axk.grid(alpha=0.3, which="both")
    fig.tight_layout()
    return save(fig, path)


def write_program(summary: dict, chosen: ProgramResult, baseline: ProgramResult, export: dict | None,
                  out_dir: str | Path, formats: tuple[str, ...] = ("csv",)) -> list[Path]:
    """program.png and, with ``export`` (:func:`weld_robot.studies.program_export.program_export`),
    trajectory.csv and seam.csv, with "ros2" in ``formats`` also trajectory.yaml and
    trajectory_bag/ (:mod:`weld_robot.reports.ros2`); program.json last, listing them."""
    bad = [f for f in formats if f not in FORMATS]
    if bad:
        raise ValueError(f"export format {bad[0]!r}: choose from {', '.join(FORMATS)}")
    out_dir = Path(out_dir)
    written = [plot_program(chosen, baseline, out_dir / "program.png")]
    if export is not None:
        remove_earlier_outputs(out_dir)
        written += [write_csv(out_dir / f"{name}.csv", *export[name]) for name in ("trajectory", "seam")]
        if "ros2" in formats:
            from weld_robot.reports.ros2 import MSGTYPE, TOPIC, write_ros2
            x = export["samples"]
            written += write_ros2(out_dir, x["names"], x["t"], x["q"], x["qd"], x["qdd"])
            files = dict(summary["export"]["files"])
            files["trajectory.yaml"] = f"the cycle as one {MSGTYPE} message, YAML as ros2 topic echo prints it"
            files["trajectory_bag"] = f"a rosbag2 (MCAP storage) holding that message on {TOPIC}"
            summary = summary | {"export": summary["export"] | {"files": files}}
    return written + [write_json(summary, out_dir / "program.json")]


def program_lines(summary: dict | None, folder: str) -> list[str]:
    """summary.md's section on a weld program (its program.json's content, its files under
    ``folder``): the timeline, the arc starts and the air moves against Ruckig's and a wait."""
    if summary is None:
        return []
    c = summary["air_moves"]
    to, base = c["to_weld_starts"], summary["ruckig_and_wait"]
    lines = ["## A weld program on the paper's robot (beyond the paper)", "",
             f"`weld-robot program --scenario models/paper_program.yaml`: {summary['welds']} welds at their travel "
             f"speed from home and back (each: the air move, the approach along the torch's axis, the wait until the "
             f"torch is settled on the seam's start, the weld, the retract).  Cycle **{summary['cycle_s']:.2f} s** (the "
             f"sum of its parts), energy {summary['energy_J']:.0f} J, "
             + ("feasible under Eq 58" if summary["feasible_under_eq58"] else "INFEASIBLE under Eq 58")
             + f"; with Ruckig's time-optimal air moves and a wait until settled, at the same joint limits, "
             f"{base['cycle_s']:.2f} s.  The air moves to the weld starts with their waits: **{to['chosen_s']:.2f} s "
             f"against {to['ruckig_and_wait_s']:.2f} s ({to['cut']:.0%} less)**.", "",
             "| t (s) | duration (s) | part | law |", "|---|---|---|---|"]
    laws = {m["label"]: m["law"] for m in summary["moves"]}
    for e in summary["timeline"]:
        if e["duration_s"] > 0 or e["kind"] == "settle":
            lines.append(f"| {e['start_s']:.3f} | {e['duration_s']:.3f} | {e['label']} | {laws.get(e['label'], '')} |")
    lines += ["", "| weld | wait (s) | arc-on error (mm) | tolerance (mm) | path error over the weld (mm) | "
              "Ruckig's wait (s) |", "|---|---|---|---|---|---|"]
    for a, b in zip(summary["arc_starts"], base["arc_starts"]):
        lines.append(f"| {a['weld']} | {a['wait_s']:.3f} | {a['arc_on_error_mm']:.4f} | {a['tolerance_mm']:g} | "
                     f"{a['path_error_over_weld_mm']:.4f} | {b['wait_s']:.3f} |")
    lines += ["", f"![program]({folder}/program.png)", ""]
    return lines

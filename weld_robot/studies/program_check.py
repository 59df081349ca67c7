"""An exported weld program checked on a model: every weld's part of the cycle (from its air
move's start, at rest, through the approach, the settle, the dwell and the weld to the weld's end)
replayed as a controller interpolates the samples, on any scenario's robot
(:func:`weld_robot.studies.check.check_samples`, "reference" or "quick"), the torch against the
seam point seam.csv holds it to: the arc-on error (the torch's distance from the seam's start
when the arc starts) and the path error over the weld, beside what program.json predicted.

The scenario checked on must carry the same program (its welds' seams are compared with
seam.csv's points); its robot may differ (the robot as it really is, a calibrated model).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Callable

import numpy as np

from weld_robot.evaluation.program_plan import weld_task
from weld_robot.scenario import Scenario
from weld_robot.studies.check import PlanSamples, check_samples, read_columns
from weld_robot.task import build_task

KIND = "weld_robot.program"


def is_program_export(folder: str | Path) -> bool:
    """Whether ``folder`` holds a weld program's export (program.json and trajectory.csv)."""
    folder = Path(folder)
    return (folder / "program.json").is_file() and not (folder / "plan.json").is_file()


def read_program(folder: str | Path) -> tuple[dict, list[PlanSamples]]:
    """program.json's content and, per weld, its samples (times from its air move's start; the
    weld window from the arc on to the weld's end; s and the seam points from seam.csv).

    Raises:
        ValueError: no export of a program there (or one written with --allow-infeasible's files
            missing), or files that do not fit program.json.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"{folder}: no such folder (give the folder weld-robot program wrote)")
    try:
        meta = json.loads((folder / "program.json").read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise ValueError(f"{folder / 'program.json'}: not readable as JSON ({err})") from None
    export = meta.get("export")
    kind = (export or {}).get("format", {}).get("kind")
    if kind != KIND:
        raise ValueError(f"{folder / 'program.json'}: export.format.kind = {kind!r}; this reads {KIND} (a program "
                         "exported by weld-robot program of this version)")
    if not (folder / "trajectory.csv").is_file():
        raise ValueError(f"{folder}: no trajectory.csv (the program was not exported: program.json's "
                         f"export.exported_despite says why)")
    names = tuple(export["joint_names"])
    tr, seam = read_columns(folder / "trajectory.csv"), read_columns(folder / "seam.csv")
    want = ["t", *[f"{j}_{part}" for part in ("position", "velocity", "acceleration") for j in names]]
    missing = [c for c in want if c not in tr]
    if missing:
        raise ValueError(f"{folder / 'trajectory.csv'}: no column {missing[0]!r} (program.json's joints: "
                         f"{', '.join(names)})")
    if len(seam["t"]) != len(tr["t"]) or not np.allclose(seam["t"], tr["t"]):
        raise ValueError(f"{folder}: trajectory.csv and seam.csv have different sample times")
    t = tr["t"]
    cols = {part: np.column_stack([tr[f"{j}_{part}"] for j in names]) for part in ("position", "velocity", "acceleration")}
    points = np.column_stack([seam[k] for k in "xyz"])
    arcs = {a["weld"]: a for a in meta.get("arc_starts", [])}
    out = []
    for w in export["welds"]:
        start, arc_on, end = w["air_move_start_s"], w["arc_on_s"], w["weld_end_s"]
        first = int(np.searchsorted(t, start - 1e-9))
        last = min(int(np.searchsorted(t, end - 1e-9)), len(t) - 1)    # the sample at or after the weld's end
        idx = np.arange(first, last + 1)
        t0 = t[first]
        arc = arcs.get(w["weld"], {})
        predicted = {"path_error_max_mm": arc["path_error_over_weld_mm"], "arc_on_error_mm": arc["arc_on_error_mm"],
                     "arc_on_window_s": arc["window_s"]} if arc else None
        out.append(PlanSamples(t[idx] - t0, cols["position"][idx], cols["velocity"][idx], cols["acceleration"][idx],
                               seam["s"][idx], names, float(t[last] - t0), (arc_on - t0, end - t0), KIND,
                               f"{folder} weld {w['weld']}", predicted, points[idx], float(t0)))
    return meta, out


def _arc_on_mm(result: dict, arc_on: float, window: float) -> tuple[float, float]:
    """The torch's distance from the seam point it is held to (mm) when the arc strikes, and its
    largest over ``window`` s from then (program.json's arc-on window), from the check's series."""
    ser = result["series"]
    t, err = np.asarray(ser["t"]), np.linalg.norm(np.asarray(ser["e"])[:, :3], axis=1)
    inside = (t > arc_on) & (t < arc_on + window)
    at = np.interp([arc_on, arc_on + window], t, err)
    return float(at[0] * 1e3), float(max(at.max(), err[inside].max() if inside.any() else 0.0) * 1e3)


def check_program(scenario: Scenario, folder: str | Path, mode: str = "reference",
                  log: Callable[[str], None] | None = None) -> dict:
    """Every weld of the exported program under ``folder`` checked on the scenario's robot (module
    docstring): per weld the check's result (:func:`weld_robot.studies.check.check_samples`) with
    its arc-on error and the export's prediction, the worst arc-on error, whether every arc starts
    within its tolerance and every part holds Eq 58; ``series`` per weld for the figure.

    Raises:
        ValueError: a bad export or mode, a scenario without the program or with other seams.
        RuntimeError: a replay that diverged.
    """
    meta, welds = read_program(folder)
    if scenario.program is None:
        raise ValueError(f"{scenario.label}: has no program: section (check a program on a scenario that carries it)")
    exported = meta["export"]["welds"]
    if len(scenario.program.welds) != len(exported):
        raise ValueError(f"{scenario.label}: its program has {len(scenario.program.welds)} welds; the export has "
                         f"{len(exported)}")
    base = build_task(scenario)
    results = []
    for k, (samples, w) in enumerate(zip(welds, exported)):
        if log is not None:
            log(f"weld {k + 1}: {samples.t[-1]:.3f} s from its air move's start to its end ({mode})")
        r = check_samples(scenario, samples, mode, task=weld_task(base, k))
        window = samples.predicted["arc_on_window_s"] if samples.predicted is not None else 0.0
        r["arc_on_error_mm"], r["largest_over_arc_on_window_mm"] = _arc_on_mm(r, samples.weld_window[0], window)
        r["arc_on_window_s"] = window
        r["segment_start_s"] = samples.start_s
        r["air_move_start_s"] = w["air_move_start_s"]
        r["arc_on_tolerance_mm"] = w["arc_on_tolerance_mm"]
        r["arc_on_within_tolerance"] = bool(max(r["arc_on_error_mm"], r["largest_over_arc_on_window_mm"])
                                            <= w["arc_on_tolerance_mm"])
        if samples.predicted is not None:
            p = samples.predicted["arc_on_error_mm"]
            r["arc_on_error_predicted_mm"] = p
            r["arc_on_over_predicted"] = r["arc_on_error_mm"] / p if p > 0 else None
        r["weld"] = k + 1
        results.append(r)
    return {"format": {"kind": "weld_robot.check", "version": 1}, "plan": str(folder), "plan_kind": KIND,
            "scenario": str(scenario.source), "scenario_sha256": scenario.digest(), "mode": mode,
            "welds": [{k: v for k, v in r.items() if k != "series"} for r in results],
            "worst_arc_on_error_at_strike_mm": max(r["arc_on_error_mm"] for r in results),
            "worst_largest_over_arc_on_window_mm": max(r["largest_over_arc_on_window_mm"] for r in results),
            "every_arc_within_tolerance": all(r["arc_on_within_tolerance"] for r in results),
            "feasible_under_eq58": all(r["feasible_under_eq58"] for r in results),
            "definitions": {"arc_on_error_mm": "the torch's distance from the seam's start (the torch: forward "
                                               "kinematics of the joints plus the structure's elastic displacement) "
                                               "when the arc strikes (the settle wait's end)",
                            "largest_over_arc_on_window_mm": "its largest distance from the seam point it is held "
                                                             "to over arc_on_window_s from then: with no dwell at "
                                                             "the start this holds the weld's own start, which "
                                                             "program.json's arc-on error (the settle's residue: "
                                                             "static error and the moves' ringing) leaves out",
                            "arc_on_within_tolerance": "both within the weld's arc-on tolerance",
                            "worst_arc_on_error_at_strike_mm": "the largest arc_on_error_mm of the welds (program.json's "
                                                               "worst_arc_on_error_mm is over its arc-on window: "
                                                               "compare worst_largest_over_arc_on_window_mm)",
                            "segment_start_s": "where in the cycle (s) the weld's part starts, its first "
                                               "sample at or after its air move's start (air_move_start_s): "
                                               "its times (weld_window_s, the series) count from there",
                            **results[0]["definitions"]},
            "series": [r["series"] | {"weld_window_s": list(s.weld_window)} for r, s in zip(results, welds)]}

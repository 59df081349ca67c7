"""What program.json holds about a studied program: the timeline and its cycle time, every
motion's energy and Eq 58, every arc start's wait and error, the air moves' comparison with
Ruckig's, and the export's samples checked against the joint limits."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.evaluation.program_eval import ArcStart, ProgramResult
from weld_robot.studies.program import ProgramStudy, comparison

DEFINITIONS = {
    "cycle_s": "the sum of the timeline's parts: every air move, approach, settle wait, dwell, weld and retract",
    "energy_J": "Eq 56 over every motion (the drives do no mechanical work at rest)",
    "settle wait": "from the approach's stop until the torch's distance from the seam's start stays within "
                   "arc_on_tolerance_mm (the compensated start: the seam minus the predicted sag is commanded), "
                   "the ringing left by the air move and the approach in closed form on the fast diagram's model",
    "arc_on_error_mm": "the largest distance of the torch from the seam's start over the window after the arc "
                       "strikes (one period of the first mode there, or the dwell at the start when longer)",
    "path_error_over_weld_mm": "the largest distance of the torch from the seam over the weld's whole motion (the "
                               "arc is on through its ramps), the ringing left at arc on added to the weld's own "
                               "error; own_path_error_over_weld_mm: the same without that ringing",
    "weld_path_error": "each weld's own record's path error metrics, over the constant-speed phase of its ramp law "
                       "(the ramps left out; what simulate reports for a seam)",
    "air_law": "the scenario's program.air.law: best (per air move, of the laws compared, the one that reaches a "
               "settled torch first; moves[].law names it), ruckig, or one family for every air move",
    "ringing_at_retract_stop_mm": "the largest ringing the retract leaves over a period of the first mode after its "
                                  "stop: the next air move is simulated from rest, so this is what it leaves out",
}


def _arc(a: ArcStart) -> dict:
    return {"weld": a.weld + 1, "wait_s": a.wait_s, "arc_on_error_mm": a.arc_on_mm, "tolerance_mm": a.tolerance_mm,
            "within_tolerance": a.within, "window_s": a.window_s, "path_error_over_weld_mm": a.path_error_mm,
            "own_path_error_over_weld_mm": a.own_mm}


def result_summary(result: ProgramResult) -> dict:
    """One program's figures (the chosen one's, or the baseline's)."""
    return {"cycle_s": result.cycle_s, "energy_J": result.energy_J, "feasible_under_eq58": result.feasible,
            "worst_arc_on_error_mm": result.worst_arc_on_mm, "every_arc_within_tolerance": result.within_tolerance,
            "timeline": [e | {"weld": None if e["weld"] is None else e["weld"] + 1} for e in result.timeline],
            "moves": [dc.asdict(m) for m in result.moves],
            "arc_starts": [_arc(a) for a in result.arc_starts]}


def program_summary(study: ProgramStudy, export: dict | None = None) -> dict:
    """program.json's content (``export``: the exported samples' rate, count, limits check)."""
    s = study.program.scenario
    out = {"scenario": s.source, "scenario_sha256": s.digest(), "welds": len(study.program.welds),
           "air_law": study.program.spec.air.law, "seconds": study.seconds}
    out |= result_summary(study.chosen)
    out["weld_path_error"] = [f.weld.path_error for f in study.fixed]
    out["static_error_at_start_mm"] = [float(np.linalg.norm(f.static_error) * 1e3) for f in study.fixed]
    out["ringing_at_retract_stop_mm"] = [float(np.linalg.norm(f.retract_ringing.at(np.linspace(0, f.window, 200))[0],
                                                              axis=1).max() * 1e3) for f in study.fixed]
    out["air_moves"] = comparison(study)
    out["ruckig_and_wait"] = result_summary(study.baseline)
    if export is not None:
        out["export"] = export
    out["definitions"] = DEFINITIONS
    return out

"""Is the torch on the seam: the torch path error of dual-S points without and with the static
and the dynamic deflection compensation, and what a stiffness error in the plan leaves."""
from __future__ import annotations

from functools import partial

from weld_robot.evaluation.plan import Plan, commanded_correction, compensated, law_on, with_feedforward
from weld_robot.evaluation.record import CandidateRecord
from weld_robot.evaluation.simulate import evaluate

KEYS = ("path_error_max_mm", "path_error_rms_mm", "path_error_end_mm", "path_error_max_mrad",
        "path_error_static_max_mm", "path_error_quasi_static_max_mm", "path_error_oscillation_max_mm")
WRONG_MODEL = (0.8, 1.2)      # plan stiffness scales tried: a 20 % stiffness error either way
FIGURE = ("none", "static", "dynamic")   # the modes whose records are kept for the figure


def torch_on_seam(plan: Plan, points: dict[str, tuple[float, float, float]], family: str = "double_s",
                  scales=WRONG_MODEL) -> tuple[dict, dict[str, dict[str, CandidateRecord]], dict]:
    """For each named point (v_max, a_max, j_max) of the law ``family``: the path error metrics and Eq 58's
    verdict uncompensated ("none"), with the static and the dynamic compensation ("static",
    "dynamic") and with each planned on a structure ``scale`` times as stiff ("static, plan
    stiffness x0.8") and evaluated on the nominal one; the compensations' reports; the records of
    "none", "static" and "dynamic" (for the figure); and each of those modes' commanded
    correction (a callable of a record, (m, 6))."""
    statics = {k: compensated(plan, "static", k) for k in (1.0, *scales)}     # each fixed point once
    variants = {"none": plan, "static": statics[1.0], "dynamic": with_feedforward(statics[1.0])}
    variants |= {f"static, plan stiffness x{k:g}": statics[k] for k in scales}
    variants |= {f"dynamic, plan stiffness x{k:g}": with_feedforward(statics[k]) for k in scales}
    result = {"points": {name: list(x) for name, x in points.items()}, "law": family,
              "compensation": {name: p.compensation.as_dict() for name, p in variants.items()}, "errors": {}}
    records: dict[str, dict[str, CandidateRecord]] = {name: {} for name in points}
    for mode, p in variants.items():
        laws = [law_on(p, family, *x) for x in points.values()]
        for name, (m, rec) in zip(points, evaluate(p, laws)):
            result["errors"].setdefault(name, {})[mode] = (
                {k: m.path_error[k] for k in KEYS} | {"feasible": m.feasible, "binding_constraint": m.binding(),
                                                      "duration_s": m.Ob1_s})
            if mode in FIGURE:
                records[name][mode] = rec
    for rows in result["errors"].values():
        base = rows["none"]["path_error_max_mm"]
        for row in rows.values():
            row["max_over_uncompensated"] = row["path_error_max_mm"] / base
    return result, records, {mode: partial(commanded_correction, variants[mode]) for mode in FIGURE}

"""How a law degrades when the model is wrong: the insensitivity of its ringing and path error to
a frequency error (:mod:`weld_robot.evaluation.robust`): the law is built on the nominal model
(what it is tuned to) and evaluated on the structure with its frequencies off by each error of
the band; the worst case over the band is the robust metric.
"""
from __future__ import annotations

import numpy as np

from weld_robot.evaluation.plan import Plan, law_on
from weld_robot.evaluation.robust import frequency_errors, scaled_plans
from weld_robot.evaluation.simulate import evaluate
from weld_robot.trajectory.profile import PiecewiseProfile

#: the metrics reported against the frequency error, and their robust (worst-case) names
ROBUST = {"cruise_vibration_rms_mm": "robust_cruise_worst_mm", "residual_rms_mm": "robust_residual_worst_mm",
          "path_error_max_mm": "robust_path_error_worst_mm"}


def insensitivity(plan: Plan, laws: dict[str, PiecewiseProfile], band: float = 0.1,
                  points: int = 5) -> dict:
    """Each law's metrics on the structure with its frequencies scaled over +-band (one batch of
    all the laws per scaled structure): per law, the errors, each ``ROBUST`` metric per error, its
    worst case (under ``ROBUST``'s name) and the nominal value."""
    errors = frequency_errors(band, points)
    per = {name: {k: [] for k in ROBUST} for name in laws}
    for scaled in scaled_plans(plan, errors):
        for name, (m, _) in zip(laws, evaluate(scaled, list(laws.values()))):
            for k in ROBUST:
                per[name][k].append(m.value(k))
    out = {"frequency_errors": errors.tolist(), "band": band,
           "definition": "the law tuned to the nominal model, evaluated with every natural frequency scaled by "
                         "(1 + e) (every stiffness by (1 + e)^2); worst = the largest over the errors", "laws": {}}
    mid = int(np.argmin(np.abs(errors)))
    for name, series in per.items():
        row = {"duration_s": laws[name].duration, "series": series}
        for k, robust in ROBUST.items():
            row[robust] = float(np.max(series[k]))
            row[k + "_nominal"] = float(series[k][mid])
        out["laws"][name] = row
    return out


FAMILIES = ("double_s", "synced_double_s", "zv_double_s", "zvd_double_s", "robust_double_s")
QUICK = 0.08     # the winner is chosen among the laws within this fraction of the dual-S's time


def insensitivity_at(plan: Plan, point: tuple[float, float, float], band: float = 0.1,
                     families=FAMILIES) -> dict:
    """The families at one point of limits (v_max, a_max, j_max), each tuned to the nominal model,
    on the structure with its frequencies off by up to +-band (:func:`insensitivity`), each
    against the dual-S's time and nominal ringing, with ``winner``: the family with the least
    worst-case residual among those within ``QUICK`` of the dual-S's time."""
    laws = {f: law_on(plan, f, *point) for f in families}
    result = insensitivity(plan, laws, band) | {"limits": list(point)}
    base = result["laws"]["double_s"]
    for row in result["laws"].values():
        row["time_vs_double_s"] = row["duration_s"] / base["duration_s"] - 1
        row["worst_cruise_vs_double_s_nominal"] = row["robust_cruise_worst_mm"] / base["cruise_vibration_rms_mm_nominal"]
        row["worst_residual_vs_double_s_nominal"] = row["robust_residual_worst_mm"] / base["residual_rms_mm_nominal"]
    quick = {f: r for f, r in result["laws"].items() if r["time_vs_double_s"] <= QUICK}
    result["winner"] = min(quick, key=lambda f: quick[f]["robust_residual_worst_mm"])
    return result

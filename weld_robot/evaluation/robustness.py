"""How a law degrades when the model is wrong: the insensitivity of its ringing and path error to
a frequency error (issue 20), in the style of input-shaping practice (Singer & Seering).

The law is built on the nominal model (what it is tuned to) and evaluated on the structure with
every stiffness scaled by (1 + e)^2, so that every natural frequency is scaled by (1 + e), for
frequency errors e spread evenly over [-band, +band] (the Ritz basis and the rigid tables reused:
:meth:`CandidateEvaluator.with_stiffness_scaled`).  The worst case over the band is the robust
metric; the optimiser's robust objective reads the same worst case.
"""
from __future__ import annotations

import numpy as np

from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.trajectory.profile import PiecewiseProfile

#: the metrics reported against the frequency error, and their robust (worst-case) names
ROBUST = {"cruise_vibration_rms_mm": "robust_cruise_worst_mm", "residual_rms_mm": "robust_residual_worst_mm",
          "path_error_max_mm": "robust_path_error_worst_mm"}


def frequency_errors(band: float, points: int = 5) -> np.ndarray:
    """The frequency errors (points,) evenly over [-band, +band] (0 among them for an odd count);
    ValueError for a band outside (0, 0.5) or fewer than 3 points."""
    if not (np.isfinite(band) and 0 < band < 0.5) or points < 3:
        raise ValueError(f"uncertainty band = {band}, points = {points}: 0 < band < 0.5 and points >= 3 expected")
    return np.linspace(-band, band, points)


def scaled_evaluators(ev: CandidateEvaluator, errors: np.ndarray) -> list[CandidateEvaluator]:
    """``ev``'s structure with every frequency times (1 + e), one evaluator per error e."""
    return [ev if e == 0 else ev.with_stiffness_scaled((1.0 + float(e)) ** 2) for e in errors]


def insensitivity(ev: CandidateEvaluator, laws: dict[str, PiecewiseProfile], band: float = 0.1,
                  points: int = 5) -> dict:
    """Each law's metrics on the structure with its frequencies scaled over +-band (one batch of
    all the laws per scaled structure): per law, the errors, each ``ROBUST`` metric per error, its
    worst case (under ``ROBUST``'s name) and the nominal value."""
    errors = frequency_errors(band, points)
    per = {name: {k: [] for k in ROBUST} for name in laws}
    for e_ev in scaled_evaluators(ev, errors):
        for name, (m, _) in zip(laws, e_ev.evaluate_batch(list(laws.values()))):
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

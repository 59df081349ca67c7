"""How fine the fast diagram must be for a problem: the step-halving guard and the
reduced-versus-full check, on the objectives the problem scores, at the bounds' corners.

The guard accepts a step when halving it changes every objective by at most ``tol`` (default
0.5 % of each candidate's value; for a metric that a law can drive to zero, the cruise and the
residual vibration, 0.5 % of its largest value over the corners, the scale of the front.  For an
error of first order in the step, the error of the accepted step is about twice that, so within
1 %); likewise it accepts stepping ``stepped`` Ritz coordinates (the rest
condensed statically) when stepping all of them changes every objective by at most ``tol``.

The steps tried start at ``start`` (80 ms), halved first until the step samples the structure's
first mode at least twice a period wherever it is along the path (its Nyquist rate: h <= 1 / (2
f_1), f_1 its highest value along the path): the loggers sample at the step, and a coarser
sampling would alias the mode in what is read from the samples (Eq 57, the peaks, the settling
time), whatever the objectives at the corners said.  (Paper's task: f_1 is 5.2-6.1 Hz along the
arc, so at most 81.8 ms.)  The cruise and residual RMS do not read the samples: the structure
integrates them exactly over its pieces (:mod:`weld_robot.along_path.stepping`), and Eq 57 too
where the samples would not give it (``ringing``), so what the guard measures on them is the
structure's change along the path within a piece, beyond the first order the pieces carry.  The
energy and Eq 58 do not read the samples either (the drives are sampled densely:
``fidelity.stepping.drive_step``); the peaks and the settling time do.
"""
from __future__ import annotations

import dataclasses as dc
import itertools

import numpy as np

from weld_robot.evaluation.metrics import objective_names
from weld_robot.evaluation.plan import Plan, law_at, restep
from weld_robot.evaluation.simulate import evaluate
from weld_robot.scenario import SteppingSettings


def corner_laws(plan: Plan, lower, upper, law: str = "double_s") -> list:
    """The law family's candidates at the 2^n corners of the bounds."""
    return [law_at(plan, law, x) for x in itertools.product(*zip(lower, upper))]


# metrics that a structure-aware law can drive to (nearly) zero: their change is measured against
# their largest value over the laws (the scale of the front), not each candidate's own value
VANISHING = ("cruise_vibration_rms_mm", "residual_rms_mm")


def worst_change(plan_a: Plan, plan_b: Plan, laws: list, keys, hold: float | None = None) -> float:
    """The largest relative change of any of ``keys`` (metric names) between two plans over
    ``laws`` (for a ``VANISHING`` key: relative to its largest value over the laws)."""
    a = [m for m, _ in evaluate(plan_a, laws, hold=hold)]
    b = [m for m, _ in evaluate(plan_b, laws, hold=hold)]
    worst = 0.0
    for k in keys:
        x, y = np.array([m.value(k) for m in a]), np.array([m.value(k) for m in b])
        scale = np.abs(y).max() if k in VANISHING else np.abs(y)
        worst = max(worst, float(np.max(np.abs(x - y) / scale)))
    return worst


STEP = 1.28    # s: the fast diagram's Drake step, made of pieces (samples) when these are shorter (a longer
               # step only makes fewer Python calls)
MAX_PIECES = 64  # pieces to a step at most (the arrays of a step grow with them)


def piece_settings(base: SteppingSettings, piece: float, step: float = STEP) -> SteppingSettings:
    """``base`` with pieces (and samples) of ``piece`` s, as many to a Drake step as make it about
    ``step`` s, at most MAX_PIECES (the Drake step only sets the Python calls per simulated
    second; the physics and the sampling are the pieces')."""
    samples = min(MAX_PIECES, max(1, int(round(step / piece))))
    return dc.replace(base, flex_step=piece * samples, samples=samples, log_every=1)


def choose_settings(plan: Plan, laws: list, keys=tuple(objective_names("eq57")),
                    tol: float = 0.005, start: float = 0.08, smallest: float = 0.625e-3,
                    stepped=(8,), hold: float | None = None) -> tuple[SteppingSettings, dict]:
    """The longest piece (start, start/2, ...) that the guard accepts for ``laws`` on ``keys``
    (halving it changes no objective by more than ``tol``), and the fewest ``stepped`` Ritz
    coordinates that the reduced-versus-default check accepts with it (else the default: those up
    to :data:`weld_robot.along_path.stepping.STEPPED_CUTOFF_HZ`).  Pieces above
    :func:`nyquist_step` are not tried.  The halving is measured with the exact integrals over
    the pieces (``ringing``, unless ``plan``'s stepping turns them off); for Eq 57 alone they are
    then turned off if Eq 57 from the samples is within ``tol`` of them at the chosen pieces (the
    paper's regime; not the fast one, where 80 ms samples miss it).  ``hold``: the hold after the
    stop the problem simulates (default the scenario's).  Returns the settings and what was
    measured."""
    base = dc.replace(plan.stepping, stepped=None)
    piece = start
    while piece > nyquist_step(plan):
        piece /= 2
    measured = {}
    while True:
        coarse = restep(plan, piece_settings(base, piece))
        fine = restep(plan, piece_settings(base, piece / 2))
        change = worst_change(coarse, fine, laws, keys, hold)
        measured[f"halving {piece * 1e3:g} ms"] = change
        if change <= tol or piece / 2 < smallest:
            break
        piece /= 2
    chosen = piece_settings(base, piece)
    for m in stepped:
        if m >= coarse.tables.flex.r:
            break
        change = worst_change(restep(plan, dc.replace(chosen, stepped=m)), coarse, laws, keys, hold)
        measured[f"{m} stepped coordinates against {coarse.tables.flex.r}"] = change
        if change <= tol:
            chosen = dc.replace(chosen, stepped=m)
            break
    if "Ob3_mm" in keys and not any(k in VANISHING for k in keys) and chosen.ringing:
        # Eq 57 from the samples where they give it within tol of its exact integrals at the
        # chosen pieces: the integrals cost time
        sampled = dc.replace(chosen, ringing=False)
        change = worst_change(restep(plan, sampled), restep(plan, chosen), laws, ("Ob3_mm",), hold)
        measured["Eq 57 from the samples against its exact integrals"] = change
        if change <= tol:
            chosen = sampled
    return chosen, measured


def nyquist_step(plan: Plan) -> float:
    """The longest sampling interval (s) that resolves the structure's first mode everywhere along
    the path: half its shortest period, 1 / (2 max f_1)."""
    return 0.5 / float(np.max(plan.tables.flex.frequencies_hz[:, 0]))

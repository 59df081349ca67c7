"""The default choice of a structure's fitted parameters, driven by the misfit.

When no parameters are named, :func:`weld_robot.flex.fit.fit_structure` chooses them by forward
selection (:func:`select_parameters` gives the choice alone) among the candidates (every drive,
servo and reducer together; every link's beams; every joint's bearing translation and tilt within
the bounds: :func:`weld_robot.flex.parameters.candidate_parameters`).  At each step, with r the
fitted modes' log errors ln(f / f_measured) and S their log sensitivities d ln f / d ln p (half
the strain-energy share of the parameter's component in the mode) at the current values, the
parameter added is the one that, with the ones already chosen, leaves the least misfit
|r + S dx| in the linearised, bounded least squares (``scipy.optimize.lsq_linear``, dx within the
log bounds): a forward selection of the kind of orthogonal matching pursuit that also respects the
bounds.  A column whose part off the chosen columns is shorter than ``MIN_PIVOT`` adds no
independent information and is skipped.  The chosen ones are then refitted (nonlinear, from their
current values) and the modes re-paired.  It goes on until every fitted frequency is met within
``FORWARD_TOLERANCE`` (0.2 %), the next parameter would cut the log misfit by less than
``MIN_GAIN``, or there are as many as the fitted modes less one.  A backward pass then drops, one
at a time, the chosen parameter whose refit without it still meets every fitted frequency within
``FIT_TOLERANCE`` (0.5 %: the frequency tolerance tests/identification holds a tap test's
identification to) or leaves the log misfit within ``MIN_GAIN``: a greedy choice that later ones
made redundant (one drive's stand-in before the drives that together explain the data), one that
a mis-pairing at the starting structure suggested, or one that only fits the identification's
noise.  At least one parameter is fitted.  The final fit starts from this selection's values first.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
from scipy.optimize import lsq_linear
from threadpoolctl import threadpool_limits

from weld_robot.flex.linear_form import FitProblem
from weld_robot.flex.pairing import MeasuredModes
from weld_robot.flex.parameters import StructureParameter, candidate_parameters
from weld_robot.flex.structure import Structure
from weld_robot.robot.dynamics import RobotDynamics

MIN_PIVOT = 0.005                    # default choice: least log sensitivity a parameter adds
FORWARD_TOLERANCE = 0.002            # default choice: parameters are added until the fit is this close...
FIT_TOLERANCE = 0.005                # ... and dropped again while it stays this close
MIN_GAIN = 0.05                      # ... and a parameter must cut the log misfit by this much to stay


def forward_selection(problem: FitProblem, limit: int) -> tuple[list[int], np.ndarray]:
    """The stepwise selection (module docstring), forward then backward (:func:`_prune`): the
    chosen parameters' indices and the values of the last refit."""
    P = len(problem.parameters)
    p = problem.nominal.copy()
    chosen: list[int] = []
    while len(chosen) < limit:
        r, J = problem.evaluate(p)
        if chosen and np.max(np.abs(r)) <= FORWARD_TOLERANCE:
            break
        y = np.log1p(r)                                           # log errors of the fitted modes
        S = J / (1 + r)[:, None]                                  # d ln f / d ln p
        x = np.log(p)
        Q = np.linalg.qr(S[:, chosen])[0] if chosen else np.zeros((S.shape[0], 0))
        taken = set().union(*(problem.parameters[j].components for j in chosen)) if chosen else set()
        best, misfit = None, np.inf
        for j in range(P):
            if j in chosen or problem.parameters[j].components & taken:
                continue
            if np.linalg.norm(S[:, j] - Q @ (Q.T @ S[:, j])) < MIN_PIVOT:
                continue
            cols = chosen + [j]
            step = lsq_linear(S[:, cols], -y, bounds=(problem.lo[cols] - x[cols], problem.hi[cols] - x[cols]))
            left = float(np.linalg.norm(y + S[:, cols] @ step.x))
            if left < misfit:
                best, misfit = j, left
        if best is None or (chosen and misfit > (1 - MIN_GAIN) * np.linalg.norm(y)):
            break
        chosen.append(best)
        p, _, _ = problem.solve(chosen, p, [x[chosen]])
    if not chosen:
        raise ValueError("no parameter moves the measured frequencies (every log sensitivity is below "
                         f"{MIN_PIVOT}); name the parameters to fit")
    return _prune(problem, chosen, p)


def _prune(problem: FitProblem, chosen: list[int], p: np.ndarray) -> tuple[list[int], np.ndarray]:
    """Backward pass (module docstring): drop a chosen parameter while the refit without it meets
    every fitted frequency within FIT_TOLERANCE or leaves the log misfit within MIN_GAIN of the
    refit with it; the one whose loss costs least goes first."""
    r = problem.evaluate(p, [])[0]
    while len(chosen) > 1:
        misfit = float(np.linalg.norm(np.log1p(r)))
        trials = []
        for j in chosen:
            rest = [k for k in chosen if k != j]
            base = p.copy()
            base[j] = problem.nominal[j]
            try:
                q, _, _ = problem.solve(rest, base, [np.log(p[rest])])
            except ValueError:
                continue
            rq = problem.evaluate(q, [])[0]
            trials.append((float(np.linalg.norm(np.log1p(rq))), j, q, rq))
        if not trials:
            break
        left, j, q, rq = min(trials, key=lambda t: t[0])
        if not (np.max(np.abs(rq)) <= FIT_TOLERANCE or left <= (1 + MIN_GAIN) * misfit):
            break
        chosen, p, r = [k for k in chosen if k != j], q, rq
    return chosen, p


def select_parameters(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes],
                      candidates: Sequence[StructureParameter] | None = None,
                      count: int | None = None) -> list[StructureParameter]:
    """The default parameters (module docstring): the stepwise selection among ``candidates``
    (default :func:`candidate_parameters`), ``count`` at most (default: the fitted modes less
    one, at least one)."""
    with threadpool_limits(limits=1, user_api="blas"):
        candidates = candidate_parameters(structure) if candidates is None else list(candidates)
        n_fit = int(sum(m.fitted.sum() for m in measured))
        chosen, _ = forward_selection(FitProblem(dyn, structure, measured, candidates),
                                      max(1, n_fit - 1) if count is None else count)
        return [candidates[j] for j in chosen]

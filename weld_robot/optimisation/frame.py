"""The hypervolume frame of a problem: a fixed normalisation of its objectives derived once from
the problem (the bounds' corners), never from a generation, so that hypervolumes compare between
runs of the same problem; and SMS-EMOA's survival measured in it."""
from __future__ import annotations

import dataclasses as dc
import itertools
from typing import Callable

import numpy as np
from pymoo.algorithms.moo.sms import LeastHypervolumeContributionSurvival
from pymoo.indicators.hv import HV

from weld_robot.optimisation.config import ProblemConfig

HV_REFERENCE = 1.1        # reference point, in objectives scaled to [0, 1] by the frame


@dc.dataclass(frozen=True)
class ObjectiveFrame:
    """A fixed normalisation of the objectives: (F - ideal) / (nadir - ideal), reference 1.1."""
    ideal: tuple
    nadir: tuple

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(ideal, upper) that the objectives are scaled to [0, 1] between: the nadir, or ideal + 1
        for an objective of no range."""
        lo, hi = np.array(self.ideal, float), np.array(self.nadir, float)
        return lo, np.where(hi > lo, hi, lo + 1.0)

    def hypervolume(self, F: np.ndarray) -> float:
        """Hypervolume of the points F (m, k) in this frame (0 for none)."""
        F = np.atleast_2d(np.asarray(F, float))
        if F.size == 0:
            return 0.0
        lo, hi = self.bounds()
        return float(HV(ref_point=np.full(F.shape[1], HV_REFERENCE))((F - lo) / (hi - lo)))


def corners(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The 2^n corners (2^n, n) of the box [lower, upper]."""
    return np.array(list(itertools.product(*zip(lower, upper))), float)


def objective_frame(runner: Callable[[np.ndarray], list[dict]], problem: ProblemConfig) -> ObjectiveFrame:
    """The frame from the problem alone: each objective's range over the corners of the bounds
    (for the dual-S families the durations of the fastest and slowest corner; likewise energy
    and vibration), scored once."""
    lo, hi = problem.bounds()
    res = [r for r in runner(corners(lo, hi)) if r["status"] == "ok"]
    if not res:
        raise RuntimeError("no corner of the bounds could be simulated: no frame for the hypervolume")
    F = np.array([r["F"] for r in res])
    return ObjectiveFrame(tuple(F.min(axis=0)), tuple(F.max(axis=0)))


def feasible_front(F: np.ndarray, G: np.ndarray) -> np.ndarray:
    """The feasible points of (F, G) (rows)."""
    return F[np.all(G <= 0, axis=1)]



class FrameHypervolumeSurvival(LeastHypervolumeContributionSurvival):
    """SMS-EMOA's survival (non-dominated sorting, then from the last front that does not fit, the
    point of least hypervolume contribution dropped one at a time) with the contributions taken
    in a fixed :class:`ObjectiveFrame` and its reference point ``HV_REFERENCE``: the indicator the
    run reports, rather than pymoo's default (the population's own range, reference 11)."""

    def __init__(self, frame: "ObjectiveFrame") -> None:
        super().__init__(eps=HV_REFERENCE - 1.0)
        self.frame = frame

    def _do(self, problem, pop, *args, n_survive=None, ideal=None, nadir=None, **kwargs):
        lo, hi = self.frame.bounds()
        return super()._do(problem, pop, *args, n_survive=n_survive, ideal=lo, nadir=hi, **kwargs)

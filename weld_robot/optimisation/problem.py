"""The NSGA-II problem (paper Sec 4.5, 5.1), in the style of pymoo's core/problem.py: it only
evaluates.  Algorithm, termination, seed and runner are chosen outside it (:mod:`.run`).

Each row x of the population is one timing of the weld path (its law family decides what x is:
``(v_max, a_max, j_max)`` of a dual-S family, or the duration of a quintic); F = (Ob1 s, Ob2 J,
vibration mm) with the vibration objective chosen by the spec (``VIBRATION``: Eq 57 by default,
the paper's; or the weld-quality metrics, the cruise vibration or the residual after the stop),
G = Eq 58's four normalised constraints (<= 0).  The population is simulated in batches (one Drake diagram steps a
batch in lockstep); a candidate that fails is scored F = FAILED_F, G = +1 with its reason as
``status``, without failing its batch.
"""
from __future__ import annotations

import dataclasses as dc
import functools
from typing import Callable

import numpy as np
from pymoo.core.problem import Problem

from weld_robot.evaluation.evaluator import CandidateEvaluator, EvaluatorSettings
from weld_robot.evaluation.fidelity import OPTIMISATION
from weld_robot.evaluation.objectives import CONSTRAINTS
from weld_robot.scenario import PAPER_TASK, load_scenario
from weld_robot.trajectory.profiles import PiecewiseProfile

FAILED_F = 1e6           # objective value given to a failed candidate
VIBRATION = {"eq57": "Ob3_mm", "cruise": "cruise_vibration_rms_mm", "residual": "residual_rms_mm"}
NEEDS_HOLD = {"eq57": False, "cruise": False, "residual": True}   # whether it reads the hold after the stop
LAW_FAMILIES = ("double_s", "synced_double_s", "synced2_double_s", "zv_double_s", "zvd_double_s", "quintic")
DURATION_FAMILIES = ("quintic",)                                   # x = (duration,)


@dc.dataclass(frozen=True)
class ProblemSpec:
    """Everything a worker needs to build its evaluator and score rows x (picklable)."""
    scenario: str = str(PAPER_TASK)
    settings: EvaluatorSettings = dc.field(default_factory=lambda: OPTIMISATION)
    law: str = "double_s"
    vibration: str = "eq57"
    lower: tuple | None = None      # bounds of x; None: the scenario's (for a duration family the
    upper: tuple | None = None      # dual-S's durations at the scenario's fastest and slowest corner)

    def __post_init__(self) -> None:
        if self.law not in LAW_FAMILIES:
            raise ValueError(f"law {self.law!r} does not exist; choose one of {', '.join(LAW_FAMILIES)}")
        if self.vibration not in VIBRATION:
            raise ValueError(f"vibration objective {self.vibration!r} does not exist; "
                             f"choose one of {', '.join(VIBRATION)}")

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The bounds (lower, upper) of x."""
        b = load_scenario(self.scenario).bounds
        n = 1 if self.law in DURATION_FAMILIES else 3
        lo = np.array(b.lower if self.lower is None else self.lower, float)
        hi = np.array(b.upper if self.upper is None else self.upper, float)
        if n == 1 and lo.shape == hi.shape == (3,) and np.all(lo > 0) and np.all(lo < hi):
            # a duration family over the dual-S's bounds: its durations at the fastest and the
            # slowest corner
            T = _durations_of_corners(self.scenario, tuple(lo), tuple(hi))
            lo, hi = np.array([T[0]]), np.array([T[1]])
        what = "a duration (s)" if n == 1 else "three values (v_max m/s, a_max m/s^2, j_max m/s^3)"
        if lo.shape != (n,) or hi.shape != (n,) or np.any(lo <= 0) or np.any(lo >= hi):
            raise ValueError(f"bounds lower {lo.tolist()} and upper {hi.tolist()} of law {self.law}: "
                             f"each must be {what}, positive, lower < upper")
        return lo, hi

    def identity(self) -> dict:
        """What makes two specs the same problem, as plain values: the scenario's digest (its file
        and every file it names), the bounds, the law, the vibration objective and the settings."""
        lo, hi = self.bounds()
        return {"scenario_sha256": load_scenario(self.scenario).digest(), "lower": lo.tolist(),
                "upper": hi.tolist(), "law": self.law, "vibration": self.vibration,
                "settings": dc.asdict(self.settings)}


@functools.lru_cache(maxsize=None)
def _durations_of_corners(scenario: str, lower: tuple, upper: tuple) -> tuple[float, float]:
    """The dual-S's durations (s) at the upper (fastest) and the lower (slowest) corner of the
    bounds on the scenario's seam."""
    from weld_robot.task import build_task
    from weld_robot.trajectory.profiles import DoubleS
    L = build_task(scenario).path.length
    return DoubleS(0, L, *upper).duration, DoubleS(0, L, *lower).duration


def family_law(ev: CandidateEvaluator, law: str, x) -> PiecewiseProfile:
    """The law of family ``law`` at x: (v_max, a_max, j_max), or (duration,) for a duration family."""
    x = [float(v) for v in np.atleast_1d(x)]
    return ev.law(law, duration=x[0]) if law in DURATION_FAMILIES else ev.law(law, *x)


_EVALUATORS: dict = {}   # per process: spec -> CandidateEvaluator


def worker_evaluator(spec: ProblemSpec) -> CandidateEvaluator:
    """The evaluator of this process for ``spec``, built once (no Drake object crosses a process
    boundary: each worker builds its own path tables).  When nothing scored reads the hold after
    the stop, it is not simulated."""
    key = (spec.scenario, spec.settings, spec.vibration)
    if key not in _EVALUATORS:
        ev = CandidateEvaluator(spec.scenario, settings=spec.settings)
        if not NEEDS_HOLD[spec.vibration]:
            ev.config = dc.replace(ev.config, hold=0.0)
        _EVALUATORS[key] = ev
    return _EVALUATORS[key]


def evaluate_rows(spec: ProblemSpec, X: np.ndarray) -> list[dict]:
    """Score the rows of X (m, n_var) in one batch: per row ``F`` (3,), ``G`` (4,), ``status``."""
    ev = worker_evaluator(spec)
    out: list[dict | None] = [None] * len(X)
    laws, rows = [], []
    for k, x in enumerate(np.atleast_2d(X)):
        try:
            laws.append(family_law(ev, spec.law, x))
            rows.append(k)
        except ValueError as err:
            out[k] = _failed(err)
    if laws:
        try:
            records = ev.simulate(laws)
        except Exception:                   # a failure of the batch's simulation: one at a time
            records = [None] * len(laws)
        for k, law, rec in zip(rows, laws, records):
            try:
                rec = ev.simulate([law])[0] if rec is None else rec
                rec.check_finite()
                out[k] = _scored(spec, ev.score(rec))
            except (ValueError, RuntimeError, np.linalg.LinAlgError) as err:
                out[k] = _failed(err)
    return out


def _scored(spec: ProblemSpec, m: dict) -> dict:
    return {"F": np.array([m["Ob1_s"], m["Ob2_J"], m[VIBRATION[spec.vibration]]]),
            "G": np.array([m["constraints"][c] for c in CONSTRAINTS]), "status": "ok"}


def _failed(err: Exception) -> dict:
    return {"F": np.full(3, FAILED_F), "G": np.ones(len(CONSTRAINTS)), "status": f"failed: {err}"}


class WeldTrajectoryProblem(Problem):
    """Rows x within the spec's bounds, scored by ``evaluate`` (rows (m, n_var) -> one dict per
    row with ``F``, ``G``, ``status``); see the module docstring."""

    def __init__(self, spec: ProblemSpec, evaluate: Callable[[np.ndarray], list[dict]] | None = None,
                 **kwargs) -> None:
        self.spec = spec
        self.evaluate_rows = (lambda X: evaluate_rows(spec, X)) if evaluate is None else evaluate
        xl, xu = spec.bounds()
        super().__init__(n_var=len(xl), n_obj=3, n_ieq_constr=len(CONSTRAINTS), xl=xl, xu=xu, **kwargs)

    def _evaluate(self, X, out, *args, **kwargs) -> None:
        results = self.evaluate_rows(np.asarray(X, float))
        out["F"] = np.array([r["F"] for r in results])
        out["G"] = np.array([r["G"] for r in results])
        out["status"] = np.array([r["status"] for r in results], dtype=object)

    def __getstate__(self):
        state = self.__dict__.copy()
        state["evaluate_rows"] = None          # a runner's closure is not part of the checkpoint
        return state

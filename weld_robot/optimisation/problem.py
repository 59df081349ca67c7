"""The NSGA-II problem (paper Sec 4.5, 5.1), in the style of pymoo's core/problem.py: it only
evaluates.  Algorithm, termination, seed and runner are chosen outside it (:mod:`.run`).

Each row x of the population is one timing of the weld path (its law family decides what x is:
``(v_max, a_max, j_max)`` of a dual-S family, or the duration of a quintic); F = (Ob1 s, Ob2 J,
vibration) with the vibration objective chosen by the problem
(:data:`weld_robot.evaluation.metrics.VIBRATION`: Eq 57 by default, the paper's; or the
weld-quality metrics, the cruise vibration or the residual after the stop), G = Eq 58's four
normalised constraints (<= 0).  The population is simulated in batches (one Drake diagram steps
a batch in lockstep); a candidate that fails is scored F = FAILED_F, G = +1 with its reason as
``status``, without failing its batch.
"""
from __future__ import annotations

from typing import Callable

import numpy as np
from pymoo.core.problem import Problem

from weld_robot.evaluation.metrics import CONSTRAINTS, Metrics
from weld_robot.evaluation.plan import Plan, law_at
from weld_robot.evaluation.robust import frequency_errors, scaled_plans
from weld_robot.evaluation.simulate import score, simulate
from weld_robot.optimisation.config import ProblemConfig

FAILED_F = 1e6           # objective value given to a failed candidate
#: the torch path error kept with every evaluation (evaluations.csv), beside the objectives
PATH_ERROR_COLUMNS = ("path_error_max_mm", "path_error_max_mrad")

_PLANS: dict = {}        # per process: _plan_key -> Plan
_KEPT = 4                # plans a process keeps (a shared pool's worker serves many runs)
_SCALED: dict = {}       # per process: the same and the band -> the scaled structures' plans


def _plan_key(problem: ProblemConfig) -> tuple:
    """What a worker's plan of ``problem`` depends on: the scenario (its digest and settings) and
    the scoring stepping."""
    s = problem.scenario
    return (problem.scenario_sha256, s.compensation, s.fidelity.tables, problem.scoring_stepping)


def worker_plan(problem: ProblemConfig) -> Plan:
    """The plan of this process for ``problem``, built once per scenario, settings and
    compensation (no Drake object crosses a process boundary: each worker builds its own path
    tables), on the problem's scoring stepping (:attr:`ProblemConfig.scoring_stepping`)."""
    key = _plan_key(problem)
    plan = _PLANS.pop(key, None)
    if plan is None:
        if len(_PLANS) >= _KEPT:                # a worker kept between runs: drop the least recently used
            _PLANS.pop(next(iter(_PLANS)))
        plan = problem.plan(scoring=True)
    _PLANS[key] = plan                          # most recently used last
    return plan


def evaluate_rows(problem: ProblemConfig, X: np.ndarray) -> list[dict]:
    """Score the rows of X (m, n_var) in one batch: per row ``F`` (3,), ``G`` (4,), ``status``."""
    plan = worker_plan(problem)
    hold = problem.hold
    out: list[dict | None] = [None] * len(X)
    laws, rows = [], []
    for k, x in enumerate(np.atleast_2d(X)):
        try:
            laws.append(law_at(plan, problem.law, x))
            rows.append(k)
        except ValueError as err:
            out[k] = _failed(err)
    if laws:
        try:
            records = simulate(plan, laws, hold=hold)
        except Exception:                   # a failure of the batch's simulation: one at a time
            records = [None] * len(laws)
        for k, law, rec in zip(rows, laws, records):
            try:
                rec = simulate(plan, [law], hold=hold)[0] if rec is None else rec
                rec.check_finite()
                out[k] = _scored(problem, score(rec, plan))
            except (ValueError, RuntimeError, np.linalg.LinAlgError) as err:
                out[k] = _failed(err)
        if problem.uncertainty:
            _worst_over_band(problem, plan, laws, rows, out)
    return out


def _worst_over_band(problem: ProblemConfig, plan: Plan, laws: list, rows: list[int],
                     out: list[dict]) -> None:
    """The robust objective: replace each scored row's vibration objective by its worst case over
    the structure with its frequencies off by up to +-``problem.uncertainty`` (the same batch on
    each scaled structure; weld_robot.evaluation.robust)."""
    key = _plan_key(problem) + (problem.uncertainty,)
    if key not in _SCALED:
        errors = frequency_errors(problem.uncertainty)
        _SCALED[key] = scaled_plans(plan, errors[errors != 0])     # the nominal is scored already
    metric = problem.objectives[2]
    for scaled in _SCALED[key]:
        for k, rec in zip(rows, simulate(scaled, laws, hold=problem.hold)):
            if out[k]["status"] != "ok":
                continue
            try:
                rec.check_finite()
                out[k]["F"][2] = max(out[k]["F"][2], score(rec, scaled).value(metric))
            except (ValueError, RuntimeError) as err:
                out[k] = _failed(err)


def _scored(problem: ProblemConfig, m: Metrics) -> dict:
    return {"F": np.array([m.value(name) for name in problem.objectives]),
            "G": m.constraint_vector(), "status": "ok",
            "path_error": np.array([m.path_error[k] for k in PATH_ERROR_COLUMNS])}


def _failed(err: Exception) -> dict:
    return {"F": np.full(3, FAILED_F), "G": np.ones(len(CONSTRAINTS)), "status": f"failed: {err}",
            "path_error": np.full(len(PATH_ERROR_COLUMNS), np.nan)}


class RowsProblem(Problem):
    """A pymoo problem whose rows x (m, n_var) within ``config.bounds()`` are scored by
    ``evaluate_rows`` (rows -> one dict per row with ``F`` (3,), ``G`` (n_constraints,) and
    ``status``); pymoo's evaluator, algorithm and runner are chosen outside it."""

    def __init__(self, config, evaluate_rows: Callable[[np.ndarray], list[dict]], n_constraints: int,
                 **kwargs) -> None:
        self.config = config
        self.evaluate_rows = evaluate_rows
        xl, xu = config.bounds()
        super().__init__(n_var=len(xl), n_obj=3, n_ieq_constr=n_constraints, xl=xl, xu=xu, **kwargs)

    def _evaluate(self, X, out, *args, **kwargs) -> None:
        results = self.evaluate_rows(np.asarray(X, float))
        out["F"] = np.array([r["F"] for r in results])
        out["G"] = np.array([r["G"] for r in results])
        out["status"] = np.array([r["status"] for r in results], dtype=object)
        self.more(out, results)

    def more(self, out: dict, results: list[dict]) -> None:
        """Further per-row outputs beside F, G and status (none here)."""

    def __getstate__(self):
        state = self.__dict__.copy()
        state["evaluate_rows"] = None          # a runner's closure is not part of the checkpoint
        return state


class WeldTrajectoryProblem(RowsProblem):
    """Rows x within the problem's bounds, scored by ``evaluate`` (rows (m, n_var) -> one dict
    per row with ``F``, ``G``, ``status``, ``path_error``); see the module docstring."""

    def __init__(self, problem: ProblemConfig, evaluate: Callable[[np.ndarray], list[dict]] | None = None,
                 **kwargs) -> None:
        super().__init__(problem, (lambda X: evaluate_rows(problem, X)) if evaluate is None else evaluate,
                         len(CONSTRAINTS), **kwargs)

    def more(self, out: dict, results: list[dict]) -> None:
        out["path_error"] = np.array([r.get("path_error", np.full(len(PATH_ERROR_COLUMNS), np.nan)) for r in results])

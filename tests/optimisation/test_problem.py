"""The problem's workers: what they score rows with."""
import dataclasses as dc

import numpy as np
import pytest

from weld_robot.evaluation.plan import law_at
from weld_robot.evaluation.simulate import evaluate, simulate
from weld_robot.optimisation import problem as problem_module
from weld_robot.studies.compare_laws import FAST
from weld_robot.optimisation.config import bounds_overrides, prepare_problem

from conftest import QUICK

EXACT = dc.replace(QUICK, ringing=True)          # compare_laws' fast-regime setting (the guard's choice)


@pytest.mark.parametrize("vibration", ["cruise", "residual"])
def test_workers_leave_out_eq57s_integrals_only_where_no_objective_reads_them(vibration):
    """A cruise or residual problem's workers skip Eq 57's exact integrals: their rows' objectives
    and constraints are those of the problem's own paper_plan (which integrates Eq 57 too) to
    1e-12, their records carry no Eq 57 moments; an Eq 57 problem's workers keep them."""
    eq57 = prepare_problem(overrides=bounds_overrides(*FAST), stepping=EXACT)
    assert eq57.scoring_stepping == EXACT
    problem = prepare_problem(vibration=vibration, overrides=bounds_overrides(*FAST), stepping=EXACT)
    assert problem.scoring_stepping == dc.replace(EXACT, eq57_integrals=False)
    X = np.random.default_rng(11).uniform(*problem.bounds(), size=(5, 3))
    rows = problem_module.evaluate_rows(problem, X)
    full = problem.plan()
    for row, (m, rec) in zip(rows, evaluate(full, [law_at(full, "double_s", x) for x in X], hold=problem.hold)):
        assert rec.motion_moments is not None
        np.testing.assert_allclose(row["F"], [m.value(k) for k in problem.objectives], rtol=1e-12)
        np.testing.assert_allclose(row["G"], m.constraint_vector(), rtol=1e-12, atol=1e-15)
    scoring = problem_module.worker_plan(problem)
    rec = simulate(scoring, [law_at(scoring, "double_s", X[0])], hold=problem.hold)[0]
    assert rec.ringing is not None and rec.motion_moments is None


def test_workers_score_an_eq57_problem_on_its_own_settings():
    """The paper's problem (Eq 57 from the samples, no integrals) and a fast Eq 57 problem (Eq 57
    integrated) are scored on their settings as they are."""
    assert prepare_problem(stepping=QUICK).scoring_stepping == QUICK
    fast = prepare_problem(overrides=bounds_overrides(*FAST), stepping=EXACT)
    assert fast.scoring_stepping.eq57_integrals and fast.scoring_stepping == fast.stepping


def test_another_stepping_is_another_problem_named_by_its_section():
    """Two problems that differ only in the stepping differ in their identity, and what differs
    names the fidelity section."""
    from weld_robot.optimisation.config import same_problem
    problem = prepare_problem(stepping=EXACT)
    now = problem.identity()
    assert now["fidelity"]["stepping"]["eq57_integrals"] is True
    off = problem.with_stepping(dc.replace(EXACT, eq57_integrals=False)).identity()
    assert off["fidelity"]["stepping"]["eq57_integrals"] is False
    assert same_problem(now, now) == [] and any(d.startswith("fidelity") for d in same_problem(now, off))

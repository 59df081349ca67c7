"""The problem's workers: what they score rows with."""
import dataclasses as dc

import numpy as np
import pytest

from weld_robot.optimisation import problem as problem_module
from weld_robot.optimisation.compare_laws import FAST
from weld_robot.optimisation.config import prepare_problem

from conftest import QUICK

EXACT = dc.replace(QUICK, ringing=True)          # compare_laws' fast-regime setting (the guard's choice)


@pytest.mark.parametrize("vibration", ["cruise", "residual"])
def test_workers_leave_out_eq57s_integrals_only_where_no_objective_reads_them(vibration):
    """A cruise or residual problem's workers skip Eq 57's exact integrals: their rows' objectives
    and constraints are those of the problem's own paper_plan (which integrates Eq 57 too) to
    1e-12, their records carry no Eq 57 moments; an Eq 57 problem's workers keep them."""
    eq57 = prepare_problem(lower=FAST[0], upper=FAST[1], settings=EXACT)
    assert eq57.scoring_settings == EXACT
    problem = prepare_problem(vibration=vibration, lower=FAST[0], upper=FAST[1], settings=EXACT)
    assert problem.scoring_settings == dc.replace(EXACT, eq57_integrals=False)
    X = np.random.default_rng(11).uniform(*problem.bounds(), size=(5, 3))
    rows = problem_module.evaluate_rows(problem, X)
    full = problem.plan()
    for row, (m, rec) in zip(rows, full.evaluate_batch([full.law_at("double_s", x) for x in X])):
        assert rec.motion_moments is not None
        np.testing.assert_allclose(row["F"], [m.value(k) for k in problem.objectives], rtol=1e-12)
        np.testing.assert_allclose(row["G"], m.constraint_vector(), rtol=1e-12, atol=1e-15)
    scoring = problem_module.worker_plan(problem)
    rec = scoring.simulate([scoring.law_at("double_s", X[0])])[0]
    assert rec.ringing is not None and rec.motion_moments is None


def test_workers_score_an_eq57_problem_on_its_own_settings():
    """The paper's problem (Eq 57 from the samples, no integrals) and a fast Eq 57 problem (Eq 57
    integrated) are scored on their settings as they are."""
    assert prepare_problem(settings=QUICK).scoring_settings == QUICK
    fast = prepare_problem(lower=FAST[0], upper=FAST[1], settings=EXACT)
    assert fast.scoring_settings.eq57_integrals and fast.scoring_settings == fast.settings


def test_a_problem_recorded_before_eq57_integrals_existed_is_the_same_problem():
    """A checkpoint's record of the problem written before the setting existed (no such key) is
    the same problem as one with the integrals on; one with them off differs, by name."""
    from weld_robot.optimisation.config import same_problem
    problem = prepare_problem(settings=EXACT)
    now = problem.identity()
    assert "eq57_integrals" not in now["settings"]        # what a record from before holds
    off = problem.with_settings(dc.replace(EXACT, eq57_integrals=False)).identity()
    assert off["settings"]["eq57_integrals"] is False
    assert any("settings" in d for d in same_problem(now, off))

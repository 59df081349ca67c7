"""The robust objective: each row's vibration objective the worst over the scaled structures,
each evaluated alone."""
import numpy as np
import pytest

from weld_robot.evaluation.plan import law_at
from weld_robot.evaluation.robust import frequency_errors, scaled_plans
from weld_robot.evaluation.simulate import evaluate


def test_the_robust_objective_is_the_worst_scaled_structure(paper_plan):
    """evaluate_rows with an uncertainty band: each row's vibration objective is the largest of
    the nominal and the four scaled structures' values, each evaluated alone here."""
    from conftest import QUICK
    from weld_robot.optimisation import problem as problem_module
    from weld_robot.optimisation.config import bounds_overrides, prepare_problem
    p = prepare_problem(vibration="residual", overrides=bounds_overrides((0.05, 0.1, 1.0), (0.4, 4.0, 40.0)),
                        stepping=QUICK, uncertainty=0.1)
    X = np.array([[0.18, 0.8, 8.0], [0.1, 2.0, 20.0]])
    rows = problem_module.evaluate_rows(p, X)
    ev = problem_module.worker_plan(p)
    for x, row in zip(X, rows):
        law = law_at(ev, "double_s", x)
        each = [evaluate(e_ev, [law])[0][0].residual_rms_mm for e_ev in scaled_plans(ev, frequency_errors(0.1))]
        assert row["status"] == "ok" and row["F"][2] == pytest.approx(max(each), rel=1e-12)


def test_the_robust_objective_needs_a_weld_quality_metric():
    from weld_robot.optimisation.config import prepare_problem
    with pytest.raises(ValueError, match="give --vibration cruise|residual|path_error"):
        prepare_problem(vibration="eq57", uncertainty=0.1)

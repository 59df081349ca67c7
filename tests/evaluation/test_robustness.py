"""The insensitivity of a law to a frequency error and the robust objective: the scaled
structures' frequencies against an eigensolution of the scaled matrices, and the robust objective
against each scaled structure evaluated alone."""
import numpy as np
import pytest
from scipy.linalg import eigh

from weld_robot.evaluation.robustness import frequency_errors, insensitivity, scaled_plans
from weld_robot.evaluation.plan import law_at, law_on
from weld_robot.evaluation.simulate import evaluate

FAST = (0.18, 0.8, 8.0)


def test_a_scaled_structure_has_every_frequency_scaled(paper_plan):
    """Every stiffness times (1 + e)^2: the reduced structure's frequencies at mid-path, solved here
    from its own M and K, are the nominal ones times (1 + e)."""
    errors = frequency_errors(0.1, 5)
    np.testing.assert_allclose(errors, [-0.1, -0.05, 0.0, 0.05, 0.1])
    nominal = paper_plan.tables.flex.reduced
    k = len(nominal.s) // 2
    f0 = np.sqrt(eigh(nominal.K[k], nominal.M[k], eigvals_only=True)[:4])
    for e, ev in zip(errors, scaled_plans(paper_plan, errors)):
        red = ev.tables.flex.reduced
        f = np.sqrt(eigh(red.K[k], red.M[k], eigvals_only=True)[:4])
        np.testing.assert_allclose(f, (1 + e) * f0, rtol=1e-9)


def test_insensitivity_reports_each_laws_worst_case(paper_plan):
    ev = paper_plan
    laws = {"double_s": law_on(ev, "double_s", *FAST), "zvd_double_s": law_on(ev, "zvd_double_s", *FAST)}
    r = insensitivity(ev, laws, 0.1, 3)
    for name, row in r["laws"].items():
        alone = [evaluate(e_ev, [laws[name]])[0][0].residual_rms_mm for e_ev in scaled_plans(ev, frequency_errors(0.1, 3))]
        np.testing.assert_allclose(row["series"]["residual_rms_mm"], alone, rtol=1e-9)
        assert row["robust_residual_worst_mm"] == max(alone)
    # the ZVD shaper, with a double zero at the nominal frequency, stays quieter over the band
    assert r["laws"]["zvd_double_s"]["robust_residual_worst_mm"] < 0.2 * r["laws"]["double_s"]["robust_residual_worst_mm"]


@pytest.mark.parametrize("band, points", [(0.0, 5), (0.6, 5), (0.1, 2), (float("nan"), 5)])
def test_a_bad_band_is_refused(band, points):
    with pytest.raises(ValueError, match="0 < band < 0.5 and points >= 3"):
        frequency_errors(band, points)


def test_the_robust_objective_is_the_worst_scaled_structure(paper_plan):
    """evaluate_rows with an uncertainty band: each row's vibration objective is the largest of
    the nominal and the four scaled structures' values, each evaluated alone here."""
    from conftest import QUICK
    from weld_robot.optimisation import problem as problem_module
    from weld_robot.optimisation.config import prepare_problem
    lower, upper = (0.05, 0.1, 1.0), (0.4, 4.0, 40.0)
    p = prepare_problem(vibration="residual", lower=lower, upper=upper, settings=QUICK, uncertainty=0.1)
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

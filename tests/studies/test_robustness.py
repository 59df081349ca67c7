"""The insensitivity of a law to a frequency error: each law's worst case against each scaled
structure evaluated alone."""
import numpy as np

from weld_robot.evaluation.plan import law_on
from weld_robot.evaluation.robust import frequency_errors, scaled_plans
from weld_robot.evaluation.simulate import evaluate
from weld_robot.studies.robustness import insensitivity

FAST = (0.18, 0.8, 8.0)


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

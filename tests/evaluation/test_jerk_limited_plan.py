"""The jerk-limited laws on the paper's seam as the diagrams score them: Eq 58 held where the fast
diagram (and, slow, the reference diagram) evaluates it, no slower than the fastest feasible dual-S
found on a grid, and near the TOPP-RA bound at a high jerk limit."""
import numpy as np
import pytest

from weld_robot.evaluation.plan import law_on, make_plan, time_optimal_bound
from weld_robot.evaluation.simulate import evaluate
from weld_robot.trajectory.path_limits import QUANTITIES, law_ratios
from weld_robot.trajectory.double_s import DoubleS

JERKS = (8.0, 20.0, 50.0)


@pytest.fixture(scope="module")
def plan():
    return make_plan()


def _fastest_dual_s(plan, j: float) -> DoubleS:
    """The fastest dual-S on a grid around the fast regime's point that meets Eq 58 against the
    tables and in the fast diagram (an independent search: no jerk-limited code involved)."""
    limits = plan.path_limits
    grid = sorted(((DoubleS(0.0, plan.length, v, a, j).duration, v, a)
                   for v in np.arange(0.175, 0.1901, 0.0025) for a in np.arange(0.5, 3.51, 0.5)))
    for _, v, a in grid:
        law = DoubleS(0.0, plan.length, v, a, j)
        if max(law_ratios(law, limits, 64)[q] for q in QUANTITIES) <= 1 and evaluate(plan, [law])[0][0].feasible:
            return law
    raise AssertionError("no feasible dual-S on the grid")


def test_on_the_seam_the_law_meets_eq58_in_the_fast_diagram_and_beats_the_dual_s(plan):
    laws = [law_on(plan, "jerk_limited", j_max=j) for j in JERKS]
    for law, (m, _) in zip(laws, evaluate(plan, laws)):
        assert m.feasible and max(m.constraints.values()) <= 0
        assert m.Ob1_s == pytest.approx(law.duration)
    durations = [law.duration for law in laws]
    assert np.all(np.diff(durations) < 0)
    for j, law in zip(JERKS, laws):
        assert law.duration <= _fastest_dual_s(plan, j).duration


def test_at_a_high_jerk_limit_the_law_is_within_one_percent_of_the_time_optimal_bound(plan):
    bound = time_optimal_bound(plan).duration_s
    law = law_on(plan, "jerk_limited", j_max=1e4)
    assert abs(law.duration / bound - 1) < 0.01
    (m, _), = evaluate(plan, [law])
    assert m.feasible


@pytest.mark.slow
def test_the_robust_variant_meets_eq58_in_the_fast_diagram(plan):
    law = law_on(plan, "robust_jerk_limited", j_max=8.0)
    (m, _), = evaluate(plan, [law])
    assert m.feasible and law.constant_speed
    assert law.duration <= 1.05 * law_on(plan, "jerk_limited", j_max=8.0).duration


@pytest.mark.slow
@pytest.mark.parametrize("name", ["jerk_limited", "robust_jerk_limited"])
def test_at_8_m_s3_the_reference_diagram_finds_eq58_held(plan, name):
    law = law_on(plan, name, j_max=8.0)
    (m, _), = evaluate(plan, [law], reference=True)
    assert m.feasible and max(m.constraints.values()) <= 0

"""The comparison of the jerk-limited laws with the dual-S on the paper's seam: the grid search, the
lower bound with the jerk limit (against Ruckig's time-optimal motion), and, slow, the comparison
itself with the robust variant's ringing over a frequency error."""
import numpy as np
import pytest
import ruckig

from weld_robot.evaluation.plan import law_on, make_plan, time_optimal_bound
from weld_robot.evaluation.simulate import evaluate
from weld_robot.studies.jerk_limited import at_jerk, fastest_double_s, lower_bound, sweep
from weld_robot.trajectory.double_s import DoubleS


@pytest.fixture(scope="module")
def plan():
    return make_plan()


def test_the_fastest_dual_s_on_a_grid_is_feasible_and_its_faster_neighbours_are_not(plan):
    box, step = ((0.17, 0.5), (0.2, 2.0)), (0.005, 0.25)
    best = fastest_double_s(plan, 8.0, box, step)
    law = DoubleS(0.0, plan.length, best["v_max"], best["a_max"], 8.0)
    assert evaluate(plan, [law])[0][0].feasible and law.duration == pytest.approx(best["duration_s"])
    faster = [DoubleS(0.0, plan.length, v, a, 8.0) for v in np.arange(0.17, 0.2001, 0.005)
              for a in np.arange(0.5, 2.001, 0.25)]
    faster = [d for d in faster if d.duration < best["duration_s"] - 1e-12]
    assert faster and not any(m.feasible for m, _ in evaluate(plan, faster))


def test_the_sweeps_dual_s_meets_the_limit_at_a_lower_jerk_too(plan):
    """A dual-S at a lower jerk meets a higher jerk limit: the sweep's fastest dual-S never slows
    as j_max grows, even where the one running at j_max itself does (at 1e4 m/s^3 its ramps
    reach the torque limit), and the jerk-limited law is never slower than it."""
    rows = sweep(plan, (300.0, 1e4))
    assert [r["j_max"] for r in rows] == [300.0, 1e4]
    assert rows[1]["double_s_s"] <= rows[0]["double_s_s"]
    for r in rows:
        assert r["double_s_s"] <= r["double_s_at_j_max_s"] and r["double_s_jerk"] <= r["j_max"]
        assert r["lower_bound_s"] <= r["jerk_limited_s"] <= r["double_s_s"]
    assert rows[1]["double_s_at_j_max_s"] > rows[0]["double_s_at_j_max_s"]     # what the limit's reading needs


def test_the_lower_bound_is_ruckigs_motion_at_the_bounds_peak_speed_and_below_the_law(plan):
    peak = float(np.max(time_optimal_bound(plan).sdot))
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [plan.length], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [peak], [1e6], [8.0]
    out = ruckig.Trajectory(1)
    ruckig.Ruckig(1).calculate(inp, out)
    assert lower_bound(plan, 8.0) == pytest.approx(out.duration, rel=1e-6)
    assert lower_bound(plan, 8.0) < law_on(plan, "jerk_limited", j_max=8.0).duration
    assert lower_bound(plan, 1e4) == pytest.approx(time_optimal_bound(plan).duration_s)   # no jerk limit left
    assert float(np.max(plan.path_limits.warm)) == pytest.approx(peak)


@pytest.mark.slow
def test_at_8_m_s3_the_robust_variant_rings_a_tenth_of_the_dual_s_over_the_band_within_5_percent(plan):
    r = at_jerk(plan, 8.0, band=0.1)
    d, jl, rj = (r["laws"][n] for n in ("double_s", "jerk_limited", "robust_jerk_limited"))
    assert all(row["feasible"] for row in (d, jl, rj))
    assert jl["duration_s"] <= d["duration_s"] and r["lower_bound_s"] <= jl["duration_s"]
    assert rj["time_over_jerk_limited"] <= 0.05
    assert rj["worst_cruise_over_double_s_nominal"] <= 0.1
    assert rj["worst_residual_over_double_s_nominal"] <= 0.1

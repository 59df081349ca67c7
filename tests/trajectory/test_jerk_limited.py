"""The jerk-limited time-optimal law against independent references: Ruckig's time-optimal motion
on a straight line (where the answer is the dual-S), TOPP-RA's bound without a jerk limit, the
fastest dual-S found on a grid, and the limits evaluated directly at fine samples with numpy's own
interpolation."""
import numpy as np
import pytest
import ruckig

from synthetic_path import curved, direct_ratios, line
from weld_robot.along_path.time_optimal import time_optimal_bound
from weld_robot.trajectory.families import FAMILIES, JERK, make_law
from weld_robot.trajectory.jerk_limited import JerkLimitedOptimum, graded_grid, optimum, solve_jerk_limited
from weld_robot.trajectory.path_limits import PathLimits, law_ratios
from weld_robot.trajectory.double_s import DoubleS


def ruckig_duration(length: float, v: float, a: float, j: float) -> float:
    """Ruckig's time-optimal rest-to-rest duration under |v|, |a|, |j| limits (s)."""
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [length], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    out = ruckig.Trajectory(1)
    assert ruckig.Ruckig(1).calculate(inp, out) == ruckig.Result.Working
    return out.duration


@pytest.mark.parametrize("v, a, j", [(0.15, 1e6, 2.0), (0.15, 0.5, 2.0), (0.05, 1e6, 0.5), (0.3, 1e6, 50.0)])
def test_a_straight_line_under_a_speed_and_a_jerk_limit_is_ruckigs_motion(v, a, j):
    law = JerkLimitedOptimum(line(v_max=v, a_max=a), j)
    best = ruckig_duration(0.2, v, a, j)
    # feasible, so never faster than the time-optimal motion; within 0.2 % of it (the margin
    # on every limit is 0.1 %, the rest the s grid's)
    assert best * (1 - 1e-6) <= law.duration <= best * 1.002
    r = direct_ratios(law, line(v_max=v, a_max=a))
    assert r["speed"] <= 1 and r["acceleration"] <= 1 and r["jerk"] <= j * (1 + 1e-9)


def test_the_law_goes_from_rest_to_rest_and_meets_every_limit_at_fine_samples():
    path = curved()
    law = JerkLimitedOptimum(path, 10.0)
    s, sd, sdd, _ = law.evaluate(np.array([0.0, law.duration]))
    assert s[0] == 0.0 and s[1] == pytest.approx(path.length, abs=1e-12)
    assert np.all(np.abs(sd) < 1e-12) and np.all(np.abs(sdd) < 1e-12)
    inner = law.coeffs[0]
    assert inner[1] == 0.0 and abs(inner[2]) < 1e-9                     # at rest, no acceleration, at 0
    r = direct_ratios(law, path)
    assert max(r["speed"], r["acceleration"], r["torque"]) <= 1.0
    assert r["torque"] > 0.99                                          # and it rides the binding one
    assert r["jerk"] <= 10.0 * (1 + 1e-9) and r["jerk_from_differences"] <= 10.0 * (1 + 1e-6)
    assert r["min_speed"] >= -1e-12
    assert law.ratios["torque"] <= 1.0 and law.degree == 3


def test_as_the_jerk_limit_grows_the_law_tends_to_the_time_optimal_bound():
    path = curved(k=801)
    bound = time_optimal_bound(path.s, path.q1, path.q2, path.tau_a, path.tau_b, path.tau_d, path.tau_g,
                               path.velocity, path.acceleration, path.torque).duration_s
    durations = [JerkLimitedOptimum(path, j).duration for j in (1.0, 10.0, 100.0, 1e4)]
    assert np.all(np.diff(durations) < 0)                              # a looser jerk limit, a faster law
    assert abs(durations[-1] / bound - 1) < 0.01                       # TOPP-RA's bound, no jerk limit
    assert durations[0] > 1.5 * bound                                  # where the jerk limit is what binds


def test_never_slower_than_the_fastest_feasible_dual_s_on_a_grid():
    path, j = curved(), 10.0
    law = JerkLimitedOptimum(path, j)
    best = np.inf
    for v in np.linspace(0.05, 0.13, 17):
        for a in np.linspace(0.1, 2.0, 20):
            d = DoubleS(0.0, path.length, v, a, j)
            if d.duration < best and max(law_ratios(d, path, per_piece=64)[q] for q in ("speed", "acceleration", "torque")) <= 1:
                best = d.duration
    assert np.isfinite(best)
    assert law.duration <= best


def test_the_convex_problem_without_a_jerk_limit_is_the_time_optimal_bound():
    path = curved(k=3201)
    fine = time_optimal_bound(path.s, path.q1, path.q2, path.tau_a, path.tau_b, path.tau_d, path.tau_g,
                              path.velocity, path.acceleration, path.torque).duration_s
    convex = solve_jerk_limited(curved(), np.inf, margin=0.0).duration
    assert convex == pytest.approx(fine, rel=2e-3)                     # TOPP-RA's first-order grid converges to it


def test_the_family_takes_j_max_alone_and_the_path_limits():
    fam = FAMILIES["jerk_limited"]
    assert fam.variables == JERK and fam.needs_path and fam.optimisable and not fam.structure_aware
    path = line()
    law = fam.at([2.0], path.length, path=path)
    assert law is optimum(path, 2.0)                                   # solved once, kept
    assert make_law("jerk_limited", path.length, 0.01, 0.01, 2.0, path=path) is law   # v_max, a_max unused
    with pytest.raises(ValueError, match="give path"):
        make_law("jerk_limited", path.length, j_max=2.0)
    with pytest.raises(ValueError, match="needs j_max"):
        make_law("jerk_limited", path.length, path=path)
    with pytest.raises(ValueError, match="cover 0.2 m, the law 0.3 m"):
        make_law("jerk_limited", 0.3, j_max=2.0, path=path)


@pytest.mark.parametrize("kwargs, message", [
    ({"j_max": 0.0}, "j_max = 0.0 must be a finite number > 0"),
    ({"j_max": -1.0}, "j_max = -1.0 must be"),
    ({"j_max": np.nan}, "j_max = nan must be"),
    ({"j_max": "8"}, "j_max = '8' must be"),
    ({"j_max": 8.0, "margin": 0.2}, "margin = 0.2 must be a number in"),
    ({"j_max": 8.0, "segments": 3}, "segments = 3 must be an integer >= 8"),
    ({"j_max": 8.0, "tol": 0.0}, "tol = 0.0 must be"),
])
def test_bad_arguments_are_refused_naming_the_value(kwargs, message):
    with pytest.raises(ValueError, match=message):
        JerkLimitedOptimum(line(), **kwargs)


def test_bad_path_limits_are_refused_naming_the_field():
    ok = line()
    with pytest.raises(ValueError, match="torque: expected positive limits"):
        PathLimits(ok.s, ok.q1, ok.q2, ok.tau_a, ok.tau_b, ok.tau_d, ok.tau_g, ok.velocity, ok.acceleration,
                   np.array([1.0, -1.0]))
    with pytest.raises(ValueError, match="tau_d: expected an array"):
        PathLimits(ok.s, ok.q1, ok.q2, ok.tau_a, ok.tau_b, ok.tau_d[:-1], ok.tau_g, ok.velocity, ok.acceleration,
                   ok.torque)
    with pytest.raises(ValueError, match="s: expected a strictly increasing grid"):
        PathLimits(ok.s[::-1], ok.q1, ok.q2, ok.tau_a, ok.tau_b, ok.tau_d, ok.tau_g, ok.velocity, ok.acceleration,
                   ok.torque)
    with pytest.raises(ValueError, match="q2: expected an array .* got NaN or infinity"):
        PathLimits(ok.s, ok.q1, ok.q2 * np.nan, ok.tau_a, ok.tau_b, ok.tau_d, ok.tau_g, ok.velocity,
                   ok.acceleration, ok.torque)
    with pytest.raises(ValueError, match="limits: expected a PathLimits"):
        JerkLimitedOptimum({"s": ok.s}, 1.0)


def test_the_graded_grid_refines_both_ends_geometrically():
    g = graded_grid(0.2, 10, smallest=1e-4)
    assert g[0] == 0.0 and g[-1] == 0.2 and np.all(np.diff(g) > 0)
    assert 1e-4 * 0.2 < g[1] <= 1e-4 * 0.2 * 1.6                        # the first node
    assert np.allclose(g[2:8] / g[1:7], 1.6)                            # each node 1.6 times the last
    assert np.allclose(0.2 - g[-2:-8:-1], g[1:7])                       # and the same at the end
    assert np.allclose(np.diff(g)[len(g) // 2], 0.02)                   # uniform between

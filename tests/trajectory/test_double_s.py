"""The dual-S (weld_robot.trajectory.double_s): Table 6, every phase case, the limits, time-optimality
against Ruckig, the refusals."""
import numpy as np
import pytest

from weld_robot.trajectory.double_s import DoubleS

ruckig = pytest.importorskip("ruckig")

PAPER_L = 0.2913   # m, the arc length Table 6 implies (docs/paper.md item 1)


def ruckig_duration(h, v, a, j, v0=0.0, v1=0.0):
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [v0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [h], [v1], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
    traj = ruckig.Trajectory(1)
    ruckig.Ruckig(1).calculate(inp, traj)
    return traj.duration


@pytest.mark.parametrize("scheme, limits, paper_T", [
    ("A", (0.044, 0.037, 0.045), 8.629), ("B", (0.035, 0.036, 0.016), 11.281),
    ("C", (0.029, 0.016, 0.014), 13.065)])
def test_table6_durations(scheme, limits, paper_T):
    p = DoubleS(0.0, PAPER_L, *limits)
    assert p.duration == pytest.approx(paper_T, rel=0.006)


def check_profile(p: DoubleS, v_max, a_max, j_max):
    T = p.duration
    t = np.linspace(0, T, 20001)
    q, v, a, j = p.evaluate(t)
    tol = 1e-9
    assert np.all(np.abs(v) <= v_max * (1 + tol) + tol)
    assert np.all(np.abs(a) <= a_max * (1 + tol) + tol)
    assert np.all(np.abs(j) <= j_max * (1 + tol))
    # continuity of q, v, a at every phase boundary
    b = p.breaks[1:-1]
    for lo, hi in zip(p.evaluate(b - 1e-10)[:3], p.evaluate(b + 1e-10)[:3]):
        np.testing.assert_allclose(lo, hi, atol=1e-8)
    # integrating the velocity reproduces the position (trapezoid rule on a fine grid)
    q_int = p.q0 + np.r_[0, np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))]
    np.testing.assert_allclose(q_int, q, atol=1e-7 * max(1.0, abs(p.q1 - p.q0)))
    # the end state is exact, and held after the end
    qe, ve, ae, je = p.evaluate([T, T + 1.0])
    np.testing.assert_array_equal(qe, [p.q1, p.q1]); np.testing.assert_array_equal(ve, [p.v1, p.v1])
    np.testing.assert_array_equal(ae, 0.0); np.testing.assert_array_equal(je, 0.0)
    # the polynomial segments themselves land on the end state (not only the hold)
    np.testing.assert_allclose(p.evaluate(T - 1e-12)[:2], [p.q1, p.v1], atol=1e-9)


@pytest.mark.parametrize("case", [
    dict(q0=0, q1=10, v_max=2, a_max=1, j_max=1),          # every limit reached
    dict(q0=0, q1=1, v_max=5, a_max=10, j_max=3),          # neither v_max nor a_max reached
    dict(q0=0, q1=3, v_max=5, a_max=1, j_max=10),          # a_max reached, v_max not
    dict(q0=0, q1=10, v_max=1, a_max=5, j_max=2),          # v_max reached, a_max not
    dict(q0=5, q1=-3, v_max=2, a_max=1, j_max=1),          # q1 < q0
    dict(q0=0, q1=10, v_max=2, a_max=1, j_max=1, v0=1, v1=0.5),
    dict(q0=0, q1=1.2, v_max=2, a_max=1, j_max=1, v0=1, v1=0.5),  # no cruise, v0 != 0
    dict(q0=0, q1=1.02, v_max=2, a_max=1, j_max=1, v0=1, v1=0.0),  # decelerate only
    dict(q0=2, q1=-8, v_max=2, a_max=1, j_max=1, v0=-1, v1=-0.5),
    dict(q0=0, q1=0.2913, v_max=0.035, a_max=0.036, j_max=0.016),  # scheme B
])
def test_profile_cases(case):
    p = DoubleS(**case)
    check_profile(p, case["v_max"], case["a_max"], case["j_max"])


def test_phase_attributes():
    p = DoubleS(0, 10, v_max=2, a_max=1, j_max=1)
    assert (p.Tj1, p.Ta, p.Tj2, p.Td) == pytest.approx((1, 3, 1, 3))
    assert p.Tv == pytest.approx(10 / 2 - 3)
    assert (p.v_lim, p.a_lim_a, p.a_lim_d) == pytest.approx((2, 1, -1))
    assert p.duration == pytest.approx(p.Ta + p.Tv + p.Td)
    short = DoubleS(0, 1, v_max=5, a_max=10, j_max=3)  # rest to rest: Tj = (h / 2j)^(1/3)
    Tj = (1 / 6) ** (1 / 3)
    assert (short.Tj1, short.Ta, short.Tv) == pytest.approx((Tj, 2 * Tj, 0))
    assert short.v_lim == pytest.approx(3 * Tj**2) and short.v_lim < 5
    rev = DoubleS(5, -3, v_max=2, a_max=1, j_max=1)
    assert rev.v_lim == pytest.approx(-2) and rev.a_lim_a == pytest.approx(-1)


def test_rest_to_rest_is_time_optimal(rng):
    for _ in range(300):
        h, v, a, j = rng.uniform(0.01, 2), rng.uniform(0.05, 1), rng.uniform(0.05, 2), rng.uniform(0.05, 5)
        p = DoubleS(0, h, v, a, j)
        assert p.duration == pytest.approx(ruckig_duration(h, v, a, j), rel=1e-7)


def test_boundary_velocities_within_stated_excess(rng):
    """The docstring's numbers (median 0, 90th percentile 3.1 %, worst 52 %), and never shorter
    than the optimum, which would mean a limit is broken."""
    excess = []
    for _ in range(3000):
        h, v, a, j = rng.uniform(0.01, 2), rng.uniform(0.1, 1), rng.uniform(0.1, 2), rng.uniform(0.1, 5)
        v0, v1 = rng.uniform(0, 1) * v, rng.uniform(0, 1) * v
        try:
            p = DoubleS(0, h, v, a, j, v0, v1)
        except ValueError:
            continue
        excess.append(p.duration / ruckig_duration(h, v, a, j, v0, v1) - 1)
    excess = np.array(excess)
    assert excess.min() > -1e-7
    assert np.median(excess) < 1e-6
    assert np.percentile(excess, 90) == pytest.approx(0.031, abs=0.0005)
    assert excess.max() == pytest.approx(0.52, abs=0.005)


@pytest.mark.parametrize("kwargs, message", [
    (dict(v_max=0.0), "v_max = 0.0 must be a finite number > 0"),
    (dict(a_max=-1.0), "a_max = -1.0 must be a finite number > 0"),
    (dict(j_max=float("inf")), "j_max = inf must be a finite number > 0"),
    (dict(v_max="fast"), "v_max = 'fast' must be a finite number > 0"),
    (dict(v0=3.0), "v0 = 3.0 exceeds v_max = 2"),
    (dict(v1=-2.5), "v1 = -2.5 exceeds v_max = 2"),
    (dict(q1=0.01, v0=2.0), "displacement 0.01 is too short to pass from v0 = 2.0 to v1 = 0"),
    (dict(q1=float("nan")), "q1 = nan must be a finite number"),
])
def test_refusals(kwargs, message):
    args = dict(q0=0.0, q1=1.0, v_max=2, a_max=1, j_max=1) | kwargs
    with pytest.raises(ValueError, match=message):
        DoubleS(**args)

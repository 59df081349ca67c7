"""The robust jerk-limited law against an independent single-mode oscillator across +-10 % of its
frequency (Duhamel's integral done exactly on the law's polynomial pieces, tests/sdof.py), and its
limits evaluated directly."""
import numpy as np
import pytest

from sdof import free_ringing
from synthetic_path import curved, direct_ratios
from weld_robot.trajectory.families import FAMILIES, JERK, ModesAlongPath, make_law
from weld_robot.trajectory.jerk_limited import JerkLimitedOptimum
from weld_robot.trajectory.path_modes import PathModes, single_mode
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.robust_jerk_limited import RobustJerkLimited, ringing

F, ZETA, J = 5.6, 0.02, 10.0                  # the paper's first mode at mid-path, m/s^3
STEADY = dict(wobble=0.02, sway=0.0)          # a path whose limits allow one speed through the weld
BAND = np.linspace(0.9, 1.1, 11)              # true / model frequency


@pytest.fixture(scope="module")
def laws():
    path = curved(**STEADY)
    modes = single_mode(path.s, np.full(len(path.s), F), ZETA)
    plain = JerkLimitedOptimum(path, J)
    return path, modes, plain, RobustJerkLimited(path, J, modes, plain=plain)


def _amplitudes(law, f: float) -> tuple[float, float]:
    """The oscillator's free ringing (m per unit forcing) at the weld window's start (its speed
    constant from there to 2T/3: the ringing decays through it) and after the stop."""
    return free_ringing(law, f, ZETA, law.cruise()[0]), free_ringing(law, f, ZETA)


def test_the_robust_law_meets_the_jerk_limit_and_eq58_at_fine_samples(laws):
    path, _, _, law = laws
    r = direct_ratios(law, path)
    assert max(r["speed"], r["acceleration"], r["torque"]) <= 1.0
    assert r["jerk"] <= J * (1 + 1e-9) and r["jerk_from_differences"] <= J * (1 + 1e-6)
    s, sd, sdd, _ = law.evaluate(np.array([0.0, law.duration]))
    assert s[0] == 0.0 and s[1] == pytest.approx(path.length, abs=1e-12)
    assert np.all(np.abs(sd) < 1e-9) and np.all(np.abs(sdd) < 1e-9) and r["min_speed"] >= -1e-12


def test_it_takes_the_slack_and_holds_one_speed_through_the_weld(laws):
    _, _, plain, law = laws
    assert law.duration == pytest.approx((1 + law.slack) * plain.duration, rel=1e-12)
    assert law.constant_speed
    T = law.duration
    t = np.linspace(T / 3, 2 * T / 3, 501)
    _, sd, sdd, jerk = law.evaluate(t)
    assert np.abs(sdd).max() <= 1e-9 and np.abs(jerk).max() <= 1e-9 and np.ptp(sd) <= 1e-9
    t0, t1 = law.cruise()
    assert t0 <= T / 3 and t1 >= 2 * T / 3


def test_its_stated_ringing_bounds_an_independent_oscillator_across_the_band(laws):
    _, _, plain, law = laws
    robust = np.array([_amplitudes(law, F * k) for k in BAND])
    # the programme holds the band at 9 errors, the model keeps the damping, the oscillator its
    # ratio: within 5 % across 11
    assert robust.max() <= law.ringing * 1.05
    # across +-10 % the law rings after the stop a tenth of what the plain optimum does at its
    # worst (the plain law: what the same jerk limit leaves untuned), and through the weld less
    untuned = max(free_ringing(plain, F * k, ZETA) for k in BAND)
    assert robust[:, 1].max() <= 0.15 * untuned
    assert robust[:, 0].max() <= 0.05 * untuned


def test_the_model_of_a_single_mode_rings_as_the_oscillator_does():
    law = DoubleS(0.0, 0.2, 0.18, 0.8, 8.0)
    N = 1500
    h = law.duration / N
    a = law.evaluate(np.arange(N + 1) * h)[2]
    modes = single_mode(np.array([0.0, 0.2]), np.array([F, F]), ZETA)
    # the grid's linear acceleration against the law's own pieces: within 1 %
    assert ringing(a, h, modes)[-1, 0] == pytest.approx(free_ringing(law, F, ZETA), rel=0.01)


def test_without_one_speed_through_the_weld_it_still_meets_every_limit():
    path = curved()                                                    # its limits change along it
    modes = single_mode(path.s, np.linspace(6.1, 5.2, len(path.s)), ZETA)
    law = RobustJerkLimited(path, J, modes)
    assert not law.constant_speed
    r = direct_ratios(law, path)
    assert max(r["speed"], r["acceleration"], r["torque"]) <= 1.0 and r["jerk"] <= J * (1 + 1e-9)


def test_the_family_takes_j_max_the_path_and_the_modes():
    fam = FAMILIES["robust_jerk_limited"]
    assert fam.variables == JERK and fam.needs_path and fam.structure_aware and fam.optimisable
    path = curved(**STEADY)
    modes = ModesAlongPath(path.s, np.full(len(path.s), F), np.full(len(path.s), 17.0), ZETA)
    law = make_law("robust_jerk_limited", path.length, j_max=J, modes=modes, path=path)
    assert isinstance(law, RobustJerkLimited)
    with pytest.raises(ValueError, match="tuned to the structure's modes: give modes"):
        make_law("robust_jerk_limited", path.length, j_max=J, path=path)


@pytest.mark.parametrize("kwargs, message", [
    ({"slack": 0.0}, "slack = 0.0 must be a number in"),
    ({"slack": 0.6}, "slack = 0.6 must be a number in"),
    ({"band": 0.5}, "band = 0.5 must be a number in"),
    ({"margin": -0.1}, "margin = -0.1 must be a number in"),
    ({"step": -0.001}, "step = -0.001 must be a number > 0"),
])
def test_bad_arguments_are_refused_naming_the_value(kwargs, message):
    path = curved(**STEADY)
    with pytest.raises(ValueError, match=message):
        RobustJerkLimited(path, J, single_mode(path.s, np.full(len(path.s), F), ZETA), **kwargs)


def test_bad_modes_are_refused():
    path = curved(**STEADY)
    with pytest.raises(ValueError, match="modes: expected a PathModes"):
        RobustJerkLimited(path, J, (path.s, np.full(len(path.s), F), ZETA))
    with pytest.raises(ValueError, match="oscillatory, decaying modes"):
        PathModes(np.array([0.0, 0.2]), np.array([[1.0 + 0j], [-1.0 + 0j]]), np.zeros((2, 1, 3)), np.ones((2, 1)))
    with pytest.raises(ValueError, match="lam .k, p., forcing .k, p, 3., torch .k, p."):
        PathModes(np.array([0.0, 0.2]), np.array([[-1 + 30j]]), np.zeros((1, 1, 3)), np.ones((1, 1)))

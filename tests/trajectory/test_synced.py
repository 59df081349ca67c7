"""The structure-aware laws: the mode-synchronised dual-S, the families."""
import numpy as np
import pytest

from sdof import residual_amplitude, simulate
from synthetic_path import line
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.families import FAMILIES, LAWS, ModesAlongPath, make_law
from weld_robot.trajectory.synced import SyncedDoubleS


def cruise_amplitude(law, f: float) -> float:
    """Amplitude of the undamped mode's oscillation at the start of the constant-speed phase
    (deviation from the quasi-static x; ODE solver, as :func:`sdof.residual_amplitude`)."""
    t0 = law.cruise()[0]
    t, x, xd, x_qs = simulate(law, f, hold=0.0, dt=1e-4)
    k = np.searchsorted(t, t0)
    return float(np.hypot(x[k] - x_qs[k], xd[k] / (2 * np.pi * f)))


def dense(law, n=20001):
    t = np.linspace(0, law.duration, n)
    return law.evaluate(t)


@pytest.mark.parametrize("limits", [(0.2, 1.0, 10.0), pytest.param((0.035, 0.036, 0.016), marks=pytest.mark.slow),
                                    (0.4, 4.0, 40.0)])
def test_a_synchronised_ramp_leaves_the_mode_at_rest(limits):
    """Undamped mode at 6.37 Hz: after the synchronised dual-S its residual is <= 1e-3 of the
    dual-S's, and the ringing through the cruise likewise (each jerk phase whole periods)."""
    f = 6.37
    base = DoubleS(0.0, 0.2, *limits)
    synced = SyncedDoubleS(0.0, 0.2, *limits, frequency=lambda s: f)
    assert residual_amplitude(synced, f) <= 1e-3 * residual_amplitude(base, f)
    if base.cruise() is not None and synced.cruise() is not None:
        assert cruise_amplitude(synced, f) <= 1e-3 * cruise_amplitude(base, f)


@pytest.mark.parametrize("seed", range(6))
def test_the_synchronised_law_keeps_every_limit_and_lands_at_rest(seed):
    """Random limits and a first frequency varying along the path: |v|, |a|, |j| within the
    limits, the end at q1 at rest, never faster than the dual-S, and each jerk phase a whole
    number of periods of f at the path position of its middle."""
    rng = np.random.default_rng(seed)
    L = 0.2
    v, a, j = rng.uniform([0.02, 0.02, 0.01], [0.4, 4.0, 40.0])
    f = lambda s: 6.1 - 4.7 * s                  # 6.1 -> 5.16 Hz along 0.2 m, like the arc's f1
    law = SyncedDoubleS(0.0, L, v, a, j, frequency=f)
    q, qd, qdd, qddd = dense(law)
    assert np.abs(qd).max() <= v * (1 + 1e-9)
    assert np.abs(qdd).max() <= a * (1 + 1e-9)
    assert np.abs(6 * law.coeffs[:, 3]).max() <= j * (1 + 1e-9)
    assert law.evaluate(law.duration)[0] == pytest.approx(L, abs=1e-12)
    assert abs(qd[-1]) <= 1e-9 * v and abs(qdd[-1]) <= 1e-9 * a
    assert law.duration >= law.base.duration - 1e-12
    assert np.all(law.periods >= 1) and np.all(np.abs(law.sync_error) <= 1e-9)
    # the jerk phases and their middles' path positions, read from the law's segments
    jerky = np.flatnonzero(np.abs(law.coeffs[:, 3]) > 0)
    np.testing.assert_allclose(np.diff(law.breaks)[jerky], law.phases, rtol=1e-12)
    mids = law.breaks[jerky] + law.phases / 2
    s_mid = law.evaluate(mids)[0]
    np.testing.assert_allclose(law.phases * np.array([f(s) for s in s_mid]), law.periods, atol=1e-9)


def test_the_synchronised_law_refuses_bad_input_by_name():
    with pytest.raises(ValueError, match="j_max"):
        SyncedDoubleS(0.0, 0.2, 0.1, 1.0, -1.0, frequency=lambda s: 6.0)
    with pytest.raises(ValueError, match="q1 = 0.0"):
        SyncedDoubleS(0.2, 0.0, 0.1, 1.0, 1.0, frequency=lambda s: 6.0)
    with pytest.raises(ValueError, match="frequency at s"):
        SyncedDoubleS(0.0, 0.2, 0.1, 1.0, 1.0, frequency=lambda s: -6.0)


MODES = ModesAlongPath(np.linspace(0, 0.2, 5), np.linspace(6.1, 5.2, 5), np.linspace(17.0, 16.0, 5), 0.03)


@pytest.mark.parametrize("name", LAWS)
def test_every_family_goes_from_rest_to_rest_over_the_path(name):
    path = line(0.2) if FAMILIES[name].needs_path else None      # the laws timed under Eq 58
    law = make_law(name, 0.2, 0.2, 1.0, 10.0, modes=MODES, path=path)
    assert law.evaluate(law.duration)[0] == pytest.approx(0.2, abs=1e-12)
    assert law.evaluate(0.0)[0] == 0.0 and abs(law.evaluate(law.duration)[1]) < 1e-9


def test_families_refuse_unknown_names_and_missing_modes():
    with pytest.raises(ValueError, match="'s_curve' does not exist; choose one of double_s"):
        make_law("s_curve", 0.2, 0.2, 1.0, 10.0)
    with pytest.raises(ValueError, match="synced_double_s.*give modes"):
        make_law("synced_double_s", 0.2, 0.2, 1.0, 10.0)

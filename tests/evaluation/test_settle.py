"""The settle wait and arc-on error of a ringing of one damped mode, against a brute-force scan."""
import numpy as np
import pytest

from weld_robot.along_path.free_decay import FreeResponse
from weld_robot.evaluation.settle import settle

SIGMA, OMEGA = 0.7, 2 * np.pi * 5.8          # 1/s, rad/s: a first mode near 6 Hz, 2 % damping


def ringing(amplitude: float, axis=(1.0, 0.0, 0.0)) -> FreeResponse:
    """e(t) = amplitude exp(-sigma t) cos(omega t) along ``axis`` (m)."""
    lam = np.array([-SIGMA + 1j * OMEGA, -SIGMA - 1j * OMEGA])
    c = 0.5 * amplitude * np.asarray(axis, float)[:, None] * np.ones(2)
    return FreeResponse(lam, c[None].astype(complex))


def brute(static, amplitude, offset, tol_mm):
    t = np.arange(0, 20, 1e-5)
    e = static[None, :] + amplitude * np.exp(-SIGMA * (t + offset))[:, None] * np.cos(OMEGA * (t + offset))[:, None] * [1, 0, 0]
    d = np.linalg.norm(e, axis=1) * 1e3
    over = np.flatnonzero(d > tol_mm)
    return t[over[-1]] if over.size else 0.0, d


def test_wait_is_the_last_instant_beyond_the_tolerance():
    static = np.array([0.0, 2e-6, 0.0])
    for amplitude, offset in ((1e-3, 0.0), (4e-4, 0.3), (2e-3, 0.76)):
        s = settle(static, [(ringing(amplitude), offset)], 0.1, window=1 / 5.8)
        expected, _ = brute(static, amplitude, offset, 0.1)
        assert s.wait[0] == pytest.approx(expected, abs=2e-3)
        assert s.arc_on_mm[0] == pytest.approx(0.1, rel=1e-6)       # it strikes as the torch enters the band


def test_no_wait_when_within_and_the_window_sees_the_envelope():
    s = settle(np.zeros(3), [(ringing(5e-5), 0.0)], 0.1, window=1 / 5.8)
    assert s.wait[0] == 0.0
    assert s.arc_on_mm[0] == pytest.approx(0.05, rel=1e-3)           # the peak at t = 0


def test_a_static_error_beyond_the_tolerance_never_settles():
    s = settle(np.array([2e-4, 0.0, 0.0]), [(ringing(1e-4), 0.0)], 0.1, window=0.2)
    assert np.isinf(s.wait[0]) and np.isinf(s.arc_on_mm[0])


def test_two_responses_add_and_a_single_one_is_shared():
    many = FreeResponse(ringing(1e-3).lam, np.concatenate([ringing(1e-3).modes, ringing(3e-4).modes]))
    s = settle(np.zeros(3), [(many, 0.2), (ringing(1e-5, (0, 1, 0)), 0.0)], 0.1, window=0.2)
    assert s.wait.shape == (2,) and s.wait[0] > s.wait[1] > 0

"""The laws made from another law: a moving average (weld_robot.trajectory.shapers)."""
import numpy as np
import pytest

from sdof import residual_amplitude
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.shapers import Averaged


def dense(law, n=20001):
    t = np.linspace(0, law.duration, n)
    return law.evaluate(t)


def test_a_moving_average_over_one_period_leaves_that_mode_at_rest():
    """Averaged over W = 1/f the law's spectrum vanishes at f: the residual <= 1e-3 of the
    base's; it lasts W longer, ends at q1 at rest and never exceeds the base's peaks."""
    f = 9.37
    base = DoubleS(0.0, 0.2, 0.2, 1.0, 10.0)
    avg = Averaged(base, 1.0 / f)
    assert avg.duration == pytest.approx(base.duration + 1.0 / f)
    assert residual_amplitude(avg, f) <= 1e-3 * residual_amplitude(base, f)
    q, qd, qdd, qddd = dense(avg)
    _, bqd, bqdd, bqddd = dense(base)
    assert q[-1] == pytest.approx(0.2, abs=1e-12) and abs(qd[-1]) < 1e-9
    assert np.abs(qd).max() <= np.abs(bqd).max() * (1 + 1e-9)
    assert np.abs(qdd).max() <= np.abs(bqdd).max() * (1 + 1e-9)
    # the average is the integral of the base over the window (trapezoid on a fine grid)
    t = 0.71
    tau = np.linspace(t - 1.0 / f, t, 20001)
    assert avg.evaluate(t)[0] == pytest.approx(np.trapezoid(base.evaluate(tau)[0], tau) * f, rel=1e-9)

"""Joint samples as controllers interpolate them: the quintic Hermite reproduces a quintic, the
cubic (Drake's CubicHermite) a cubic, exactly; the dense peaks find a known interpolant's; samples
whose rates step show up in the central differences and in the quintic's acceleration."""
import numpy as np
import pytest

from weld_robot.trajectory.interpolation import (breaking, dense_times, evaluate, interpolation_peaks,
                                                 limits_report, sample_consistency)


def poly(c, t, k=0):
    return np.polynomial.polynomial.polyval(t, np.polynomial.polynomial.polyder(c, k) if k else c)


COEFFS = [np.array([0.1, -0.3, 0.5, 0.2, -0.4, 0.15]), np.array([-1.0, 0.2, 0.0, 0.3, 0.1, -0.05])]


def samples(coeffs, t):
    return tuple(np.column_stack([poly(c, t, k) for c in coeffs]) for k in range(3))


def test_the_quintic_reproduces_a_quintic_and_the_cubic_a_cubic():
    t = np.sort(np.r_[0.0, np.random.default_rng(1).uniform(0.0, 2.0, 9), 2.0])
    at = dense_times(t, 7)
    q, qd, qdd = samples(COEFFS, t)
    for k, got in enumerate(evaluate("quintic", t, q, qd, qdd, at)):
        np.testing.assert_allclose(got, np.column_stack([poly(c, at, k) for c in COEFFS]), atol=1e-9)
    cubics = [c[:4] for c in COEFFS]
    q, qd, qdd = samples(cubics, t)
    for k, got in enumerate(evaluate("cubic", t, q, qd, qdd, at)):
        np.testing.assert_allclose(got, np.column_stack([poly(c, at, k) for c in cubics]), atol=1e-9)


def test_the_peaks_are_the_interpolants():
    """Samples of sin at 50 Hz: the interpolants' peak |qd| and |qdd| are the sine's (w, w^2)
    within the interpolation's own error, and found where the sine has them."""
    w, h = 2.0, 0.02
    t = np.arange(0.0, 3.0 + 1e-9, h)
    q, qd, qdd = (np.sin(w * t)[:, None], w * np.cos(w * t)[:, None], -w * w * np.sin(w * t)[:, None])
    for p in interpolation_peaks(t, q, qd, qdd):
        assert p.velocity[0] == pytest.approx(w, rel=1e-4)
        assert p.acceleration[0] == pytest.approx(w * w, rel=2e-3 if p.kind == "cubic" else 1e-5)


def test_a_rate_step_breaks_the_consistency_and_the_quintic():
    """qd stepped by 0.01 rad/s at one sample of a slow ramp while q and qdd are left: the central
    differences disagree by the step, and the quintic through the samples swings its acceleration
    by the order of the step over the sample spacing (what a controller would command)."""
    h = 0.002
    t = np.arange(0.0, 0.2 + 1e-9, h)
    q, qd, qdd = (0.5 * t * t)[:, None], t[:, None].copy(), np.ones((len(t), 1))
    qd[50:] += 0.01
    c = sample_consistency(t, q, qd, qdd)
    assert c["velocity"][0] == pytest.approx(0.01, rel=1e-6)
    assert c["acceleration"][0] == pytest.approx(0.01 / (2 * h), rel=1e-6)
    report = limits_report(t, q, qd, qdd, [1.0], [2.0])
    assert not report["within_limits"] and report["quintic"]["acceleration_max_rad_s2"][0] > 0.01 / h
    assert "interpolation's joint 1 acceleration reaches" in breaking(report)
    smooth = limits_report(t, q, t[:, None], qdd, [1.0], [2.0])
    assert smooth["within_limits"] and breaking(smooth) == ""

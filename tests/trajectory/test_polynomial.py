"""The closed-form laws (weld_robot.trajectory.polynomial): the quintic and the trapezoid."""
import numpy as np
import pytest

from weld_robot.trajectory.polynomial import Quintic, Trapezoid


def test_quintic_boundary_conditions():
    p = Quintic(1.0, 3.0, 4.0)
    q, v, a, _ = p.evaluate(np.array([0.0, 4.0]))
    np.testing.assert_allclose(q, [1, 3]); np.testing.assert_allclose(v, 0, atol=1e-15)
    np.testing.assert_allclose(a, 0, atol=1e-15)
    qi, vi, ai, _ = p.evaluate(np.array([1e-9, 4 - 1e-9]))
    np.testing.assert_allclose(vi, 0, atol=1e-12); np.testing.assert_allclose(ai, 0, atol=1e-7)
    assert p.evaluate(2.0)[1] == pytest.approx(1.875 * 2 / 4)   # peak 15 h / 8 T
    assert p.peak()[1] == pytest.approx(10 / np.sqrt(3) * 2 / 16, rel=1e-4)  # 5.77 h / T^2


def test_trapezoid():
    p = Trapezoid(0, 10, v_max=2, a_max=1)
    assert p.duration == pytest.approx(10 / 2 + 2)
    tri = Trapezoid(0, 1, v_max=2, a_max=1)
    assert tri.duration == pytest.approx(2.0) and tri.peak()[0] == pytest.approx(1.0, rel=1e-3)
    assert p.evaluate(p.duration)[0] == 10

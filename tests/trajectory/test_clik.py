import numpy as np

from weld_robot.trajectory.clik import clik_rates, damped_pinv


def test_damped_pinv_is_the_inverse_away_from_singularities(rng):
    J = rng.normal(size=(6, 6))
    np.testing.assert_allclose(damped_pinv(J, 1e-6, 0.05) @ J, np.eye(6), atol=1e-9)


def test_damped_pinv_stays_bounded_at_a_singularity():
    J = np.diag([1.0, 1.0, 1.0, 1.0, 1.0, 1e-9])
    Jp = damped_pinv(J, 0.02, 0.05)
    assert np.abs(Jp).max() < 1.0 / 0.05**2 * 1e-6 + 1.0   # no 1e9 blow-up
    np.testing.assert_allclose(np.diag(Jp)[:5], 1 / (1 + 0.05**2 * (1 - 1e-14)), rtol=1e-6)


def test_clik_rates_with_zero_error_follow_the_twist(rng):
    J = rng.normal(size=(6, 6))
    V, A = rng.normal(size=6), rng.normal(size=6)
    bias = rng.normal(size=6)
    qd, qdd = clik_rates(J, lambda v: bias, np.zeros(6), V, A, 10.0, 10.0, np.linalg.inv(J))
    np.testing.assert_allclose(J @ qd, V, atol=1e-10)
    np.testing.assert_allclose(J @ qdd + bias, A, atol=1e-10)

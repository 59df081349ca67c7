import numpy as np
import pytest

from weld_robot.flex.newmark import integrate


def test_single_dof_damped_free_response():
    m, k, zeta = 2.0, 800.0, 0.05
    wn = np.sqrt(k / m); c = 2 * zeta * wn * m; wd = wn * np.sqrt(1 - zeta**2)
    dt = 1e-4
    t = np.arange(0, 2.0, dt)
    u, v, _ = integrate(np.array([[m]]), np.array([[c]]), np.array([[k]]), np.zeros((len(t), 1)), dt,
                        u0=[0.01], v0=[0.0])
    exact = 0.01 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    np.testing.assert_allclose(u[:, 0], exact, atol=2e-6)   # period elongation (w h)^2/12 ~ 3e-5


def test_single_dof_forced_step():
    m, k, c, P = 1.0, 400.0, 4.0, 10.0
    wn = 20.0; zeta = c / (2 * m * wn); wd = wn * np.sqrt(1 - zeta**2)
    dt = 2e-4
    t = np.arange(0, 1.5, dt)
    u, _, _ = integrate(np.array([[m]]), np.array([[c]]), np.array([[k]]), np.full((len(t), 1), P), dt)
    exact = P / k * (1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t)))
    np.testing.assert_allclose(u[:, 0], exact, atol=1e-4 * P / k)


def test_undamped_conserves_energy(rng):
    A = rng.normal(size=(5, 5))
    M = A @ A.T + 5 * np.eye(5)
    B = rng.normal(size=(5, 5))
    K = 100 * (B @ B.T + np.eye(5))
    u, v, _ = integrate(M, np.zeros((5, 5)), K, np.zeros((4000, 5)), 0.01, u0=rng.normal(size=5))
    E = 0.5 * np.einsum("ti,ij,tj->t", v, M, v) + 0.5 * np.einsum("ti,ij,tj->t", u, K, u)
    np.testing.assert_allclose(E, E[0], rtol=1e-10)


def test_bad_step():
    with pytest.raises(ValueError, match="dt = 0"):
        integrate(np.eye(1), np.eye(1), np.eye(1), np.zeros((3, 1)), 0)

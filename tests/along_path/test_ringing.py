"""The exact integrals over a piece (weld_robot.along_path.ringing) against an ODE solver."""
import numpy as np
import pytest

from weld_robot.along_path.ringing import profile_moments


@pytest.mark.parametrize("tau", [1e-3, 0.08, 0.5])
def test_profile_moments_against_an_ode_solver(tau):
    """int o_a and int o_a^2 per component over a piece, o = R x + p(t) for a damped two-mode
    system x' = A x + sum_p b_p t^p (4 and 11 Hz, 2 and 5 % damping) from a generic state, R a
    6 x 4 map and p a cubic: against the ODE solver's quadrature of the same integrands, to 1e-9
    of the largest."""
    from scipy.integrate import solve_ivp
    rng = np.random.default_rng(3)
    w = 2 * np.pi * np.array([4.0, 11.0])
    Kd, Cd = np.diag(w ** 2), np.diag(2 * np.array([0.02, 0.05]) * w)
    Q = np.linalg.qr(rng.normal(size=(2, 2)))[0]                      # coupled modes
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Q @ Kd @ Q.T, -Q @ Cd @ Q.T]])
    lam, W = np.linalg.eig(A)
    Winv = np.linalg.inv(W)
    Rp = rng.normal(size=(6, 4))
    b = rng.normal(size=(3, 4))                                       # forcing b_0 + b_1 t + b_2 t^2
    poly = rng.normal(size=(4, 6)) * [[1.0], [1 / tau], [1 / tau ** 2], [1 / tau ** 3]]
    x0 = rng.normal(size=4)
    got = profile_moments(lam[None], (Rp @ W)[None], (Winv @ x0)[None], (b @ Winv.T)[None], np.array([tau]),
                          poly[None])[0]

    def rhs(t, y):
        x = y[:4]
        o = Rp @ x + sum(poly[k] * t ** k for k in range(4))
        return np.concatenate([A @ x + sum(b[p] * t ** p for p in range(3)), o, o * o])
    sol = solve_ivp(rhs, (0, tau), np.concatenate([x0, np.zeros(12)]), rtol=1e-12, atol=1e-14, method="DOP853")
    ref = sol.y[4:, -1].reshape(2, 6)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9 * np.abs(ref).max())

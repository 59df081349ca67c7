"""The phi-functions (weld_robot.along_path.phi) against their integral definition."""
import math

import numpy as np
import pytest

from weld_robot.along_path.phi import phi_functions


@pytest.mark.parametrize("order", [6, 13])
def test_phi_functions_against_their_integral_definition(order):
    """phi_k(z) = int_0^1 e^((1 - x) z) x^(k-1) / (k-1)! dx, by quadrature, across the series and
    the recursion's ranges of |z| (13: a quintic's piece input, where the series reaches 4.7)."""
    from scipy.integrate import quad
    for z in (1e-6, 0.3 + 0.4j, -1.9 + 0.1j, 2.5j, -3.0 + 20j, -40.0, 4.5 - 1.0j, -4.8, 5.2j):
        ph = phi_functions(np.array([z]), order)[:, 0]
        assert ph[0] == pytest.approx(np.exp(z), rel=1e-14)
        for k in range(1, order + 1):
            f = lambda x, part: getattr(np.exp((1 - x) * z) * x ** (k - 1) / math.factorial(k - 1), part)
            ref = quad(f, 0, 1, args=("real",), epsabs=1e-16, epsrel=1e-13, limit=200)[0] + \
                1j * quad(f, 0, 1, args=("imag",), epsabs=1e-16, epsrel=1e-13, limit=200)[0]
            assert abs(ph[k] - ref) <= 1e-11 * max(abs(ref), 1e-300), (z, k)

"""The exact stepping of the reduced structure (weld_robot.along_path.stepping) against closed
forms: a single-mode oscillator driven by dual-S laws with breakpoints anywhere, at any step."""
import math

import numpy as np
import pytest
from scipy.linalg import expm

from weld_robot.along_path.reduced import ReducedPath
from weld_robot.along_path.stepping import phi_functions, tabulate
from weld_robot.trajectory.profiles import DoubleS, LawBatch, Quintic


def oscillator_tables(f_hz: float, zeta: float, c: float, step: float, length: float = 1.0):
    """FlexTables of one time-invariant mode x'' + 2 zeta w x' + w^2 x = -c sddot (the torch's
    dx is x), the same at every path position."""
    w = 2 * np.pi * f_hz
    k = 3
    one = np.ones((k, 1, 1))
    red = ReducedPath(s=np.linspace(0.0, length, k), M=one, C=2 * zeta * w * one, K=w * w * one,
                      inertial=np.concatenate([-c * np.ones((k, 1, 1)), np.zeros((k, 1, 1))], axis=1),
                      gravity=np.zeros((k, 1)), torch=np.tile(np.eye(6, 1)[None], (k, 1, 1)),
                      static_full=np.zeros((k, 6)), frequencies_hz=np.full((k, 1), f_hz),
                      basis=np.eye(1), first_mode_hz=f_hz, first_mode_damping=zeta)
    return tabulate(red, step)


def exact_response(law, f_hz: float, zeta: float, c: float, times: np.ndarray) -> np.ndarray:
    """x at ``times`` (sorted) by the matrix exponential of the oscillator augmented with the law's
    acceleration and jerk, piece by piece between the law's breakpoints (the acceleration of a
    cubic law is linear on each piece): an independent closed form."""
    w = 2 * np.pi * f_hz
    A = np.array([[0, 1, 0, 0], [-w * w, -2 * zeta * w, -c, 0], [0, 0, 0, 1], [0, 0, 0, 0]], float)
    cuts = np.unique(np.r_[0.0, law.breaks[(law.breaks > 0)], times])
    xi = np.zeros(4)
    out, t_prev = {}, 0.0
    for t in cuts:
        if t > t_prev:
            xi = expm(A * (t - t_prev)) @ xi
        t_prev = t
        if t < law.duration:               # the piece that starts here: its right limits
            _, _, a, j = law.evaluate(t + 1e-9 * max(1.0, law.duration))
            xi[2], xi[3] = float(a) - float(j) * 1e-9 * max(1.0, law.duration), float(j)
        else:
            xi[2], xi[3] = 0.0, 0.0
        out[t] = xi[0]
    return np.array([out[t] for t in times])


def stepped_response(ft, law, samples: int, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """The torch's dx at the sample instants of steps of ft.step over [0, t_end]."""
    batch = LawBatch([law])
    x = ft.initial_state(*[np.array([v]) for v in law.evaluate(0.0)[:1]], np.array([0.0]), np.array([0.0]))
    h, ts, xs = ft.step, [], []
    for k in range(int(round(t_end / h))):
        t0 = k * h
        times = t0 + h * np.arange(1, samples + 1)[None, :] / samples
        x, d = ft.advance(x, t0, t0 + h, batch, times)
        s, sd, sdd = batch.evaluate_many(times)
        tor = ft.torch_array(d[0], s[0], sd[0], sdd[0])
        ts += list(times[0]); xs += list(tor[:, 1, 0])          # the motion-induced dx
    return np.array(ts), np.array(xs)


def test_phi_functions_against_their_integral_definition():
    """phi_k(z) = int_0^1 e^((1 - x) z) x^(k-1) / (k-1)! dx, by quadrature, across the series and
    the recursion's ranges of |z|."""
    from scipy.integrate import quad
    for z in (1e-6, 0.3 + 0.4j, -1.9 + 0.1j, 2.5j, -3.0 + 20j, -40.0):
        ph = phi_functions(np.array([z]), 6)[:, 0]
        assert ph[0] == pytest.approx(np.exp(z), rel=1e-14)
        for k in range(1, 7):
            f = lambda x, part: getattr(np.exp((1 - x) * z) * x ** (k - 1) / math.factorial(k - 1), part)
            ref = quad(f, 0, 1, args=("real",), epsabs=1e-16, epsrel=1e-13, limit=200)[0] + \
                1j * quad(f, 0, 1, args=("imag",), epsabs=1e-16, epsrel=1e-13, limit=200)[0]
            assert abs(ph[k] - ref) <= 1e-11 * max(abs(ref), 1e-300), (z, k)


@pytest.mark.parametrize("step", [0.0025, 0.011, 0.08, 0.16])
@pytest.mark.parametrize("limits", [(0.2, 1.0, 10.0), (0.18, 0.8, 8.0), (0.035, 0.036, 0.016)])
def test_a_single_mode_oscillator_is_stepped_exactly_at_any_step(step, limits):
    """A 5.66 Hz mode with 2 % damping, driven by a dual-S whose jerk switches fall anywhere in
    the steps, sampled 8 times a step: the stepped response is the closed form to 1e-9 of its
    peak, at every sample, through the motion and the hold after it."""
    f, zeta, c = 5.66, 0.02, 1e-3
    law = DoubleS(0.0, 0.2076, *limits)
    ft = oscillator_tables(f, zeta, c, step, length=0.2076)
    t_end = step * np.ceil((law.duration + 1.0) / step)
    ts, xs = stepped_response(ft, law, 8, t_end)
    ref = exact_response(law, f, zeta, c, ts)
    np.testing.assert_allclose(xs, ref, rtol=0, atol=1e-9 * np.abs(ref).max())


def test_a_quintic_is_stepped_exactly_too():
    """The quintic's input is of higher degree (sdot^2 of degree 8): the same agreement, at 80 ms,
    against an ODE solver with tight tolerances."""
    from scipy.integrate import solve_ivp
    f, zeta, c = 5.66, 0.02, 1e-3
    law = Quintic(0.0, 0.2076, 1.3)
    ft = oscillator_tables(f, zeta, c, 0.08, length=0.2076)
    ts, xs = stepped_response(ft, law, 8, 2.4)
    w = 2 * np.pi * f
    sol = solve_ivp(lambda t, y: [y[1], -w * w * y[0] - 2 * zeta * w * y[1] - c * float(law.evaluate(t)[2])],
                    (0, 2.4), [0.0, 0.0], t_eval=ts, rtol=1e-12, atol=1e-16, method="DOP853", max_step=1e-3)
    np.testing.assert_allclose(xs, sol.y[0], rtol=0, atol=1e-8 * np.abs(sol.y[0]).max())

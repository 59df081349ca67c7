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
        x, d, _ = ft.advance(x, t0, t0 + h, batch, times)
        s, sd, sdd = batch.evaluate_many(times)
        tor = ft.torch_array(d[0], s[0], sd[0], sdd[0])
        ts += list(times[0]); xs += list(tor[:, 1, 0])          # the motion-induced dx
    return np.array(ts), np.array(xs)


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


def ringing_integrals(ft, law, hold: float, samples: int = 1) -> np.ndarray:
    """The stepped ringing integrals over the law's weld window and its hold (2,) m^2 s."""
    batch = LawBatch([law])
    windows = batch.ringing_windows(hold)
    x = ft.initial_state(np.array([0.0]), np.array([0.0]), np.array([0.0]))
    h, total = ft.step, np.zeros(2)
    for k in range(int(np.ceil((law.duration + hold) / h - 1e-9))):
        times = k * h + h * np.arange(1, samples + 1)[None, :] / samples
        x, _, ring = ft.advance(x, k * h, (k + 1) * h, batch, times, windows)
        total += ring[0]
    return total


def quadrature(f, cuts: np.ndarray, nodes: int = 12) -> float:
    """int f over [cuts[0], cuts[-1]] by Gauss-Legendre on each interval between the cuts."""
    u, wts = np.polynomial.legendre.leggauss(nodes)
    a, b = cuts[:-1], cuts[1:]
    t = (0.5 * (b - a)[:, None] * (u + 1) + a[:, None]).ravel()
    return float((f(t).reshape(len(a), nodes) * wts * 0.5 * (b - a)[:, None]).sum())


@pytest.mark.parametrize("step", [0.0025, 0.011, 0.08, 0.16])
@pytest.mark.parametrize("limits", [(0.2, 1.0, 10.0), (0.035, 0.036, 0.016), (0.4, 0.3, 40.0)])
def test_the_ringing_integrals_are_exact_at_any_step(step, limits):
    """int |o|^2 over the weld window (the constant-speed phase; the third limits never reach
    v_max, so the middle third, where the input still changes) and over the hold after the stop,
    o = x - x_static the oscillatory deviation: equal to Gauss-Legendre quadrature (cut at every
    breakpoint, 1/8 s subintervals) of the closed form, to 1e-9, at steps up to 160 ms."""
    f, zeta, c, hold = 5.66, 0.02, 1e-3, 1.0
    law = DoubleS(0.0, 0.2076, *limits)
    ft = oscillator_tables(f, zeta, c, step, length=0.2076)
    got = ringing_integrals(ft, law, hold, samples=3)
    w = 2 * np.pi * f
    windows = LawBatch([law]).ringing_windows(hold)[0]
    ref = []
    for t0, t1 in windows:
        cuts = np.unique(np.r_[t0, t1, law.breaks[(law.breaks > t0) & (law.breaks < t1)]])
        cuts = np.unique(np.r_[cuts, np.arange(t0, t1, 0.125)])

        def o2(t):
            x = exact_response(law, f, zeta, c, np.sort(t))[np.argsort(np.argsort(t))]
            return (x + c * law.evaluate(t)[2] / (w * w)) ** 2
        ref.append(quadrature(o2, cuts))
    np.testing.assert_allclose(got, ref, rtol=1e-9)
    assert min(ref) > 0


def test_the_ringing_integral_of_a_quintic_against_an_ode_solver():
    """The quintic's input is polynomial of degree 8 over its middle third: the integral of o^2
    there and over the hold, at 80 ms steps, against an ODE solver integrating o^2 alongside."""
    from scipy.integrate import solve_ivp
    f, zeta, c, hold = 5.66, 0.02, 1e-3, 1.0
    law = Quintic(0.0, 0.2076, 1.3)
    ft = oscillator_tables(f, zeta, c, 0.08, length=0.2076)
    got = ringing_integrals(ft, law, hold)
    w = 2 * np.pi * f
    (a0, a1), (r0, r1) = LawBatch([law]).ringing_windows(hold)[0]

    def rhs(t, y):
        sdd = float(law.evaluate(t)[2])
        o = y[0] + c * sdd / (w * w)
        return [y[1], -w * w * y[0] - 2 * zeta * w * y[1] - c * sdd, o * o * (a0 <= t <= a1), o * o * (r0 <= t <= r1)]
    ref = [0.0, 0.0]
    y = np.zeros(4)
    for t0, t1 in ((0, a0), (a0, a1), (a1, r0), (r0, r1)):
        y = solve_ivp(rhs, (t0, t1), y, rtol=1e-12, atol=[1e-18, 1e-16, 1e-28, 1e-28], method="DOP853",
                      max_step=1e-3).y[:, -1]
    np.testing.assert_allclose(got, y[2:], rtol=1e-9)

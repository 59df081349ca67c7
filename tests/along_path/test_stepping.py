"""The exact stepping of the reduced structure (weld_robot.along_path.stepping) against closed
forms: a single-mode oscillator driven by dual-S laws with breakpoints anywhere, at any step."""
import numpy as np
import pytest
from scipy.linalg import expm

from oscillator import oscillator_tables
from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.polynomial import Quintic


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


SLOW_LAW = (0.035, 0.036, 0.016)      # scheme B: an 11 s motion, thousands of the shortest steps


def steps_and_laws(fast_laws) -> list:
    """Every step with every law; the slow law at the two shorter steps (where it costs most and
    adds least: the fast laws cover those steps) runs with the slow tests."""
    return [pytest.param(step, limits, marks=pytest.mark.slow) if limits == SLOW_LAW and step < 0.05 else (step, limits)
            for limits in (*fast_laws, SLOW_LAW) for step in (0.0025, 0.011, 0.08, 0.16)]


@pytest.mark.parametrize("step, limits", steps_and_laws([(0.2, 1.0, 10.0), (0.18, 0.8, 8.0)]))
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


@pytest.mark.parametrize("limits", [(0.4, 4.0, 40.0), (0.2, 1.0, 10.0), pytest.param(SLOW_LAW, marks=pytest.mark.slow)])
def test_a_mode_stiffening_along_the_path_is_followed_within_each_piece(limits):
    """A mode whose stiffness grows 40 % along the path (5.66 to 6.7 Hz, like the arm's first
    mode's 5.2-6.1 Hz along the paper's arc) under dual-S laws up to 0.4 m/s: stepped at 80 and
    40 ms pieces, the response is an ODE solver's with K(s(t)) to 3e-5 of its peak.  Where the
    path position moves far within a piece (the two fast laws) it is at least 5 times closer than
    pieces frozen at the nearest grid point (the same tables with the change within a piece, A',
    zeroed for the pieces computed on their own; the common-length pieces' tables, memoised by
    the first run, keep it).  What is left: the second order in A' times the offset from the grid
    point (the step-independent floor the slow law shows) and the path position's curvature
    within a piece (it is taken linear about the middle)."""
    from scipy.integrate import solve_ivp
    f, zeta, c, L, stiff = 5.66, 0.02, 1e-3, 0.2076, 0.4
    w = 2 * np.pi * f
    law = DoubleS(0.0, L, *limits)

    def rhs(t, y):
        s, _, sdd = (float(v) for v in law.evaluate(t)[:3])
        return [y[1], -w * w * (1 + stiff * s / L) * y[0] - 2 * zeta * w * y[1] - c * sdd]
    for step in (0.08, 0.04):
        ft = oscillator_tables(f, zeta, c, step, L, stiffening=stiff, points=17)
        t_end = step * np.ceil((law.duration + 1.0) / step)
        ts, xs = stepped_response(ft, law, 8, t_end)
        ref = solve_ivp(rhs, (0, t_end), [0.0, 0.0], t_eval=ts, rtol=1e-12, atol=1e-16, method="DOP853",
                        max_step=1e-3).y[0]
        object.__setattr__(ft.pieces, "A1", np.zeros_like(ft.pieces.A1))
        _, frozen = stepped_response(ft, law, 8, t_end)
        err, err_frozen = (np.abs(x - ref).max() / np.abs(ref).max() for x in (xs, frozen))
        assert err < 3e-5, (step, err, err_frozen)
        if limits[0] >= 0.2:
            assert err < err_frozen / 5, (step, err, err_frozen)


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


@pytest.mark.parametrize("step, limits", steps_and_laws([(0.2, 1.0, 10.0), (0.4, 0.3, 40.0)]))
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


@pytest.mark.parametrize("step", [0.011, 0.08, 0.16])
@pytest.mark.parametrize("limits", [(0.2, 1.0, 10.0), (0.035, 0.036, 0.016)])
def test_the_eq57_moments_are_exact_at_any_step(step, limits):
    """int e and int e^2 over the motion [0, T], e the torch's motion-induced dx (the oscillator's
    x: T d + Q u), stepped at 11-160 ms with 3 samples a step: equal to Gauss-Legendre quadrature
    of the closed form (cut at every breakpoint, 1/8 s subintervals) to 1e-9; the other five
    components zero."""
    f, zeta, c = 5.66, 0.02, 1e-3
    law = DoubleS(0.0, 0.2076, *limits)
    ft = oscillator_tables(f, zeta, c, step, length=0.2076)
    batch = LawBatch([law])
    profile = np.array([[0.0, law.duration]])
    x = ft.initial_state(np.array([0.0]), np.array([0.0]), np.array([0.0]))
    total = np.zeros(12)
    for k in range(int(np.ceil(law.duration / step - 1e-9)) + 1):
        times = k * step + step * np.arange(1, 4)[None, :] / 3
        x, _, out = ft.advance(x, k * step, (k + 1) * step, batch, times, None, profile)
        total += out[0]
    got = total.reshape(2, 6)
    cuts = np.unique(np.r_[0.0, law.duration, law.breaks[(law.breaks > 0) & (law.breaks < law.duration)],
                           np.arange(0.0, law.duration, 0.125)])

    def x_at(t):
        return exact_response(law, f, zeta, c, np.sort(t))[np.argsort(np.argsort(t))]
    ref = [quadrature(x_at, cuts), quadrature(lambda t: x_at(t) ** 2, cuts)]
    np.testing.assert_allclose(got[:, 0], ref, rtol=1e-9)
    assert np.all(got[:, 1:] == 0) and min(abs(r) for r in ref) > 0

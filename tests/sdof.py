"""A single-mode oscillator driven by a timing law: the analytic reference of the vibration tests.

The mode x (m) of natural frequency f and damping ratio zeta is excited by the path acceleration:
x'' + 2 zeta w x' + w^2 x = -c sddot(t).  Its quasi-static part is x_qs = -c sddot / w^2, and for
zeta = 0 the oscillatory deviation o = x - x_qs obeys o'' + w^2 o = c sddot'' / w^2: each jerk
step dj at t_k adds (c dj / w^3) sin w (t - t_k), so o(t) = Im(Z(t) e^{i w t}) c / w^3 with
Z(t) = sum_{t_k <= t} dj_k e^{-i w t_k}.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp


def jerk_steps(law) -> tuple[np.ndarray, np.ndarray]:
    """Times (K+1,) s and jumps (K+1,) m/s^3 of a cubic piecewise law's jerk."""
    jerk = 6 * law.coeffs[:, 3]
    return np.asarray(law.breaks, float), np.diff(np.r_[0.0, jerk, 0.0])


def simulate(law, f: float, zeta: float = 0.0, c: float = 1.0, hold: float = 1.0, dt: float = 2.5e-4):
    """(t, x, xdot, x_qs) of the oscillator from rest, sampled every dt to the law's end + hold."""
    w = 2 * np.pi * f
    acc = lambda t: float(law.evaluate(t)[2])
    rhs = lambda t, z: [z[1], -c * acc(t) - 2 * zeta * w * z[1] - w * w * z[0]]
    T_end = law.duration + hold
    t = np.minimum(np.arange(0.0, T_end + 0.5 * dt, dt), T_end)
    sol = solve_ivp(rhs, (0.0, T_end), [0.0, 0.0], t_eval=t, method="DOP853", rtol=1e-11, atol=1e-15,
                    max_step=0.002)
    x, xd = sol.y
    return t, x, xd, -c * law.evaluate(t)[2] / (w * w)


def phasor(law, f: float, t: float) -> complex:
    """Z(t) of the module docstring: the oscillation o = Im(Z e^{i w t}) c / w^3 after t."""
    w = 2 * np.pi * f
    tk, dj = jerk_steps(law)
    keep = tk <= t
    return complex(np.sum(dj[keep] * np.exp(-1j * w * tk[keep])))


def sine_rms(amplitude: float, phase: float, w: float, t0: float, t1: float) -> float:
    """RMS of amplitude sin(w t + phase) over [t0, t1] (closed form)."""
    mean_sq = 0.5 - (np.sin(2 * (w * t1 + phase)) - np.sin(2 * (w * t0 + phase))) / (4 * w * (t1 - t0))
    return float(amplitude * np.sqrt(mean_sq))


def residual_amplitude(law, f: float) -> float:
    """Amplitude of the undamped mode's free oscillation after the law's stop (ODE solver)."""
    t, x, xd, _ = simulate(law, f, hold=0.0)
    return float(np.hypot(x[-1], xd[-1] / (2 * np.pi * f)))


def free_ringing(law, f: float, zeta: float = 0.0, t1: float | None = None) -> float:
    """Amplitude at t1 (default the law's end) of the free oscillation that the law's acceleration
    on [0, t1] leaves in x'' + 2 zeta w x' + w^2 x = -sddot, exact on its polynomial pieces
    (Duhamel's integral, by parts): after t1 the oscillator rings freely if the acceleration stays
    zero.  e^{-zeta w t1} |int_0^t1 a(tau) e^{-mu tau} dtau| / w_d, mu = -zeta w + i w_d."""
    w = 2 * np.pi * f
    wd = w * np.sqrt(1 - zeta**2)
    mu = complex(-zeta * w, wd)
    b, c = np.asarray(law.breaks, float), np.asarray(law.coeffs, float)
    t1 = b[-1] if t1 is None else t1
    total = 0j
    for k in range(len(c)):
        lo, hi = b[k], min(b[k + 1], t1)
        if hi <= lo:
            continue
        acc = np.polynomial.polynomial.polyder(c[k], 2)                 # in powers of tau - b[k] = tau - lo
        e = np.exp(-mu * (hi - lo))
        moments = [(1 - e) / mu]                                        # int_0^d u^p e^{-mu u} du
        for p in range(1, len(acc)):
            moments.append((-(hi - lo) ** p * e + p * moments[-1]) / mu)
        total += np.exp(-mu * lo) * sum(acc[p] * moments[p] for p in range(len(acc)))
    return float(abs(total) * np.exp(-zeta * w * t1) / wd)

"""The robust synchronised law against a single-mode oscillator's analytic response.

The reference is independent of the law's own bookkeeping: for a time-invariant mode
x'' + 2 zeta w x' + w^2 x = -sddot(t), Duhamel's integral gives, after the acceleration has
stopped at t1, a free oscillation of amplitude e^{-zeta w t1} |int a(tau) e^{-mu tau} dtau| / w_d
with mu = -zeta w + i w_d (the pole), w_d = w sqrt(1 - zeta^2).  The integral is done exactly on
each polynomial segment of the law (integration by parts of tau^p e^{-mu tau}), from the law's
``coeffs`` only; one test checks it against scipy's solve_ivp at tight tolerances.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.shapers import Shaped, zv_shaper
from weld_robot.trajectory.robust import RobustSyncedDoubleS
from weld_robot.trajectory.synced import SyncedDoubleS

L, LIMITS, F = 0.2076, (0.18, 0.8, 8.0), 5.6        # the paper's seam and fast point, f1 at mid-path
BAND = np.linspace(0.9, 1.1, 9)                     # true / model frequency
TARGET = 0.1                                        # of the dual-S's nominal ringing


def _moments(mu: complex, T: float, p_max: int) -> list[complex]:
    """I_p = int_0^T u^p e^{-mu u} du, p = 0..p_max (exact, by parts)."""
    e = np.exp(-mu * T)
    out = [(1 - e) / mu]
    for p in range(1, p_max + 1):
        out.append((-T**p * e + p * out[-1]) / mu)
    return out


def ringing(law, f: float, zeta: float = 0.0, t0: float | None = None, t1: float | None = None) -> float:
    """Amplitude of the free oscillation the law's acceleration on [t0, t1] (default: all of it)
    leaves in the mode (f Hz, zeta), at t1; exact on the polynomial segments."""
    w = 2 * np.pi * f
    wd = w * math.sqrt(1 - zeta**2)
    mu = complex(-zeta * w, wd)
    b, c = np.asarray(law.breaks), np.asarray(law.coeffs)
    t0 = b[0] if t0 is None else t0
    t1 = b[-1] if t1 is None else t1
    total = 0j
    for k in range(len(c)):
        lo, hi = max(b[k], t0), min(b[k + 1], t1)
        if hi <= lo:
            continue
        # acceleration on the segment in powers of (tau - lo)
        acc = np.polynomial.polynomial.polyder(c[k], 2)
        shift = lo - b[k]
        n = len(acc)
        acc_lo = np.array([sum(acc[m] * math.comb(m, p) * shift ** (m - p) for m in range(p, n)) for p in range(n)])
        I = _moments(mu, hi - lo, n - 1)
        total += np.exp(-mu * lo) * sum(acc_lo[p] * I[p] for p in range(n))
    return float(abs(total) * np.exp(-zeta * w * t1) / wd)


def ode_ringing(law, f: float, zeta: float = 0.0) -> float:
    """The same after the whole law, from scipy's solve_ivp (DOP853, rtol 1e-12) through each
    segment in turn."""
    w = 2 * np.pi * f
    wd = w * math.sqrt(1 - zeta**2)
    z = np.zeros(2)
    for lo, hi in zip(law.breaks[:-1], law.breaks[1:]):
        rhs = lambda t, y: [y[1], -law.evaluate(t)[2] - 2 * zeta * w * y[1] - w * w * y[0]]
        z = solve_ivp(rhs, (lo, hi), z, method="DOP853", rtol=1e-12, atol=1e-16).y[:, -1]
    return float(np.hypot(z[0], (z[1] + zeta * w * z[0]) / wd))


def cruise_ringing(law, f: float, zeta: float = 0.0) -> float:
    """Ringing through the cruise: what the acceleration ramp leaves at the cruise's start."""
    return ringing(law, f, zeta, t1=law.cruise()[0])


def law_at(f_model: float, **kw) -> RobustSyncedDoubleS:
    return RobustSyncedDoubleS(0.0, L, *LIMITS, frequency=lambda s: f_model, **kw)


@pytest.fixture(scope="module")
def laws():
    """The laws of the comparison, all tuned to the model's F."""
    base = DoubleS(0.0, L, *LIMITS)
    return {"dual-S": base,
            "robust": law_at(F),
            "synced": SyncedDoubleS(0.0, L, *LIMITS, frequency=lambda s: F),
            "ZV": Shaped(base, *zv_shaper(F, 0.0))}


def test_the_exact_reference_agrees_with_an_ode_solver(laws):
    for name in ("dual-S", "robust"):
        for f in (0.9 * F, 1.07 * F):
            assert ringing(laws[name], f) == pytest.approx(ode_ringing(laws[name], f), rel=1e-7, abs=1e-13)
    assert ringing(laws["dual-S"], F, 0.02) == pytest.approx(ode_ringing(laws["dual-S"], F, 0.02), rel=1e-7)


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_at_the_tuned_frequency_the_mode_is_left_at_rest(laws, zeta):
    """Tuned to the mode (f, zeta): after the stop and through the cruise the ringing is at
    rounding level, <= 1e-9 of the dual-S's (exact Duhamel integral)."""
    law = laws["robust"] if zeta == 0 else law_at(F, damping=zeta)
    base = laws["dual-S"]
    assert ringing(law, F, zeta) <= 1e-9 * ringing(base, F, zeta)
    assert cruise_ringing(law, F, zeta) <= 1e-9 * cruise_ringing(base, F, zeta)
    np.testing.assert_allclose(law.frequencies, F, rtol=1e-15)


def test_the_ode_solver_sees_no_ringing_at_the_tuned_frequency(laws):
    assert ode_ringing(laws["robust"], F) <= 1e-6 * ode_ringing(laws["dual-S"], F)


def test_its_sensitivity_over_the_band_is_below_the_target_and_the_single_zero_laws(laws):
    """The structure's frequency 0.9..1.1 x the model's (9 points), every law tuned to the model.
    Residual after the stop: its worst case <= 0.1 x the dual-S's nominal and below the
    synchronised law's and ZV's worst.  What each ramp leaves on its own (the start ramp through
    the cruise, the stop ramp after it: free of the phase between the two) <= 0.1 x the dual-S's
    nominal and below the synchronised law's and ZV's at every mistuned point.  For at most +4 %
    time, less than the synchronised law and ZV take."""
    base = laws["dual-S"]

    def curves(law):
        c0, c1 = law.cruise()
        return (np.array([ringing(law, x * F) for x in BAND]),
                np.array([ringing(law, x * F, t1=c0) for x in BAND]),
                np.array([ringing(law, x * F, t0=c1) for x in BAND]))
    nominal = [ringing(base, F), ringing(base, F, t1=base.cruise()[0]), ringing(base, F, t0=base.cruise()[1])]
    ratio = {name: [c / n for c, n in zip(curves(law), nominal)] for name, law in laws.items()}
    robust, off = ratio["robust"], BAND != 1.0
    for k in range(3):
        assert robust[k].max() <= TARGET
    for other in ("synced", "ZV"):
        assert robust[0].max() < ratio[other][0].max(), other                  # after the stop
        for k in (1, 2):                                                       # each ramp alone
            assert np.all(robust[k][off] < ratio[other][k][off]), (other, k)
        assert max(ratio[other][k].max() for k in range(3)) > TARGET           # why a new law
    assert laws["robust"].duration <= 1.04 * base.duration
    assert laws["robust"].duration < laws["synced"].duration < laws["ZV"].duration


def test_each_ramp_keeps_its_ringing_below_the_tolerance_across_the_whole_band(laws):
    """Densely between the programme's 41 frequencies: each ramp leaves at most tolerance x what
    a velocity step v would leave (v / w), over the band; the zero at the tuned frequency."""
    law = laws["robust"]
    c0, c1 = law.cruise()
    for f in np.linspace(0.9 * F, 1.1 * F, 401):
        step = law.v_lim / (2 * np.pi * f)
        assert ringing(law, f, t1=c0) <= law.tolerance * step * (1 + 1e-6)
        assert ringing(law, f, t0=c1) <= law.tolerance * step * (1 + 1e-6)


def dense_peaks(law, n=400001):
    """Peaks of |v|, |a| from evaluate at n samples and the breaks, and of |j| from finite
    differences of the sampled acceleration (not from the law's bookkeeping)."""
    t = np.unique(np.r_[np.linspace(0.0, law.duration, n), law.breaks])
    q, v, a, _ = law.evaluate(t)
    j = np.diff(a) / np.diff(t)
    return q, v, a, j


CASES = [(L, LIMITS, lambda s: 6.1 - 4.7 * s, {}),                    # the paper's, f1 along the seam
         (L, LIMITS, lambda s: 6.1 - 4.7 * s, {"second": lambda s: 16.4, "damping": 0.02, "tolerance": 0.003}),
         (0.2, (0.4, 4.0, 40.0), lambda s: 6.1 - 4.7 * s, {}),         # a_max not reached
         (0.2, (0.035, 0.036, 0.016), lambda s: 6.1 - 4.7 * s, {}),    # slow: the ramp spans periods
         (0.02, LIMITS, lambda s: 5.6, {})]                            # no room to cruise at v_max


@pytest.mark.parametrize("case", range(len(CASES)))
def test_every_limit_holds_and_the_law_lands_at_rest(case):
    """|v| <= v_max, |a| <= a_max, |j| <= j_max by dense sampling; from q0 at rest to q1 at rest;
    the speed never decreases while accelerating; each ramp is tuned to f at its centroid."""
    length, (v_max, a_max, j_max), f, kw = CASES[case]
    law = RobustSyncedDoubleS(0.0, length, v_max, a_max, j_max, frequency=f, **kw)
    q, v, a, j = dense_peaks(law)
    assert np.abs(v).max() <= v_max * (1 + 1e-12)
    assert np.abs(a).max() <= a_max * (1 + 1e-12)
    assert np.abs(j).max() <= j_max * (1 + 1e-6)
    assert q[0] == 0.0 and v[0] == 0.0 and a[0] == 0.0
    assert q[-1] == pytest.approx(length, abs=1e-12) and abs(v[-1]) <= 1e-12 and abs(a[-1]) <= 1e-12
    assert np.all(v >= -1e-12)
    assert law.duration >= DoubleS(0.0, length, v_max, a_max, j_max).duration - 1e-12
    np.testing.assert_allclose([f(s) for s in law.positions], law.frequencies, rtol=1e-8)
    # the positions are those of each ramp's acceleration centroid
    t = np.linspace(0.0, law.duration, 400001)
    _, _, acc, _ = law.evaluate(t)
    for k, part in enumerate((acc > 1e-9 * a_max, acc < -1e-9 * a_max)):
        weight = np.abs(np.where(part, acc, 0.0))
        t_c = np.trapezoid(t * weight, t) / np.trapezoid(weight, t)
        assert law.evaluate(t_c)[0] == pytest.approx(law.positions[k], abs=1e-6 * length)
    # each ramp (split where the acceleration turns negative) leaves its tuned mode at rest
    tiny = 1e-9 * a_max
    split = 0.5 * (t[np.flatnonzero(acc > tiny)[-1]] + t[np.flatnonzero(acc < -tiny)[0]])
    if not kw.get("damping"):
        for k, (lo, hi) in enumerate(((0.0, split), (split, law.duration))):
            assert ringing(law, law.frequencies[k], t0=lo, t1=hi) <= 1e-9 * law.v_lim / law.frequencies[k]


@pytest.mark.parametrize("kwargs, name", [
    ({"j_max": -1.0}, "j_max"), ({"v_max": float("nan")}, "v_max"), ({"q1": -0.1}, "q1 = -0.1"),
    ({"q0": float("inf")}, "q0"), ({"band": 0.7}, "band"), ({"band": 0.0}, "band"),
    ({"tolerance": 0.0}, "tolerance"), ({"second_tolerance": -1.0}, "second_tolerance"),
    ({"step": -0.001}, "step"), ({"damping": 1.0}, "damping"),
    ({"frequency": lambda s: -6.0}, "frequency at s"), ({"frequency": 6.0}, "frequency = 6.0"),
    ({"second": lambda s: float("nan")}, "second at s"), ({"second": 16.0}, "second = 16.0"),
])
def test_bad_inputs_are_refused_by_name(kwargs, name):
    args = dict(q0=0.0, q1=L, v_max=0.18, a_max=0.8, j_max=8.0, frequency=lambda s: F) | kwargs
    with pytest.raises(ValueError, match=name):
        RobustSyncedDoubleS(**args)

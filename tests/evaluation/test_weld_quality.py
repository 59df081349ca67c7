"""The weld-quality metrics on a single-mode oscillator with an analytic answer (tests/sdof.py)."""
import numpy as np
import pytest
from scipy.optimize import brentq

from sdof import phasor, simulate, sine_rms
from weld_robot.evaluation.weld_quality import cruise_window, settling_time, weld_quality
from weld_robot.evaluation.plan import law_on, restep
from weld_robot.evaluation import simulate as candidate
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.polynomial import Quintic

F = 6.37                     # Hz (not a multiple of 1 / (Ta + Tv) = 1 Hz: the move's own zeros)
W = 2 * np.pi * F


def as_torch(x):
    """A 1-D displacement as the torch's (m, 3) translation."""
    return np.c_[x, np.zeros_like(x), np.zeros_like(x)]


@pytest.fixture(scope="module")
def fast_move():
    """The fast regime's kind of move: (0.2 m/s, 1 m/s^2, 10 m/s^3) over 0.2 m, undamped."""
    law = DoubleS(0.0, 0.2, 0.2, 1.0, 10.0)
    return law, simulate(law, F, hold=1.0)


def test_the_cruise_vibration_is_the_ringing_the_acceleration_phase_left(fast_move):
    """Through the constant-speed phase o = A sin(w t + phi), A = |Z| / w^3 from the jerk steps of
    the acceleration phase: the RMS in closed form over the window, the peak A."""
    law, (t, x, _, x_qs) = fast_move
    t0, t1 = law.cruise()
    assert t0 == pytest.approx(law.Ta) and t1 - t0 == pytest.approx(law.Tv)
    assert (t1 - t0) * F > 1                                     # a whole period inside: the peak is A
    Z = phasor(law, F, 0.5 * (t0 + t1))
    A, phi = abs(Z) / W**3, np.angle(Z)
    m = weld_quality(t, as_torch(x), as_torch(x_qs), law.duration, law.cruise())
    assert m["cruise_window"]["definition"] == "the constant-speed phase"
    assert m["cruise_vibration_rms_mm"] == pytest.approx(sine_rms(A, phi, W, t0, t1), rel=1e-5)
    assert m["cruise_vibration_peak_mm"] == pytest.approx(A, rel=1e-4)     # sampling at 0.25 ms
    assert A > 1e-3 * np.abs(x_qs).max()                        # not a vanishing quantity


def test_the_residual_is_the_ringing_all_jerk_steps_left(fast_move):
    """After the stop eps = o = A_r sin(w t + phi_r), every jerk step's contribution summed."""
    law, (t, x, _, x_qs) = fast_move
    T = law.duration
    Z = phasor(law, F, T)
    A, phi = abs(Z) / W**3, np.angle(Z)
    m = weld_quality(t, as_torch(x), as_torch(x_qs), T, law.cruise(), tol=0.1 * A)
    assert m["residual_rms_mm"] == pytest.approx(sine_rms(A, phi, W, T, t[-1]), rel=1e-5)
    assert m["residual_peak_mm"] == pytest.approx(A, rel=1e-4)
    assert m["settling_time_s"] is None and not m["settled_within_hold"]    # undamped: never settles
    assert m["hold_s"] == pytest.approx(1.0)
    assert A > 1e-3 * np.abs(x_qs).max()


def test_a_law_without_cruise_is_measured_over_its_middle_third():
    law = Quintic(0.0, 0.2, 1.3)
    assert law.cruise() is None
    assert DoubleS(0.0, 0.01, 0.2, 1.0, 10.0).cruise() is None         # too short to reach v_max
    t, x, _, x_qs = simulate(law, F, hold=0.2)
    m = weld_quality(t, as_torch(x), as_torch(x_qs), law.duration, None)
    win = m["cruise_window"]
    assert (win["start_s"], win["end_s"]) == pytest.approx((1.3 / 3, 2.6 / 3))
    assert "middle third" in win["definition"]
    inside = (t > win["start_s"]) & (t < win["end_s"])
    assert m["cruise_vibration_peak_mm"] == pytest.approx(np.abs(x - x_qs)[inside].max(), rel=1e-3)


@pytest.mark.parametrize("zeta", [0.02, 0.05])
def test_settling_time_is_the_last_crossing_of_the_tolerance(zeta):
    """A damped free decay x(t) = e^(-zeta w t)(x0 cos w_d t + (v0 + zeta w x0)/w_d sin w_d t)
    from x0 = 0.1 mm: the settling time to 1 um is its last crossing of 1 um (brentq on the
    analytic response)."""
    x0, v0, tol = 0.1, 0.0, 1e-3
    wd = W * np.sqrt(1 - zeta**2)
    x = lambda t: np.exp(-zeta * W * t) * (x0 * np.cos(wd * t) + (v0 + zeta * W * x0) / wd * np.sin(wd * t))
    t = np.arange(0.0, 8.0, 1e-4)
    fine = np.abs(x(t))
    k = np.flatnonzero(fine > tol)[-1]
    exact = brentq(lambda s: abs(x(s)) - tol, t[k], t[k + 1])
    got = settling_time(t, fine, 0.0, tol)
    assert got == pytest.approx(exact, abs=1e-5)
    # the envelope's bound: e^(-zeta w t_s) A0 >= tol at the last crossing
    A0 = np.hypot(x0, (v0 + zeta * W * x0) / wd)
    assert got <= np.log(A0 / tol) / (zeta * W) + 1e-9
    # at the stop of a move: measured from the stop; never exceeded: 0
    assert settling_time(t + 2.0, fine, 2.0, tol) == pytest.approx(exact, abs=1e-5)
    assert settling_time(t, fine * 1e-3, 0.0, tol) == 0.0


def test_the_window_needs_a_law_phase_longer_than_zero():
    assert cruise_window((1.0, 1.0), 3.0)["start_s"] == pytest.approx(1.0)     # empty phase: middle third
    assert cruise_window((0.5, 2.0), 3.0) == {"start_s": 0.5, "end_s": 2.0, "definition": "the constant-speed phase"}


def test_the_exact_ringing_integrals_are_the_records_samples_integrated_finely(paper_plan):
    """The fast diagram's exact ringing integrals (the structure's closed form per piece) against
    the trapezoid of its own record, sampled at 0.5 ms pieces (the record's o comes through the
    torch tables at each sample's position, not the modal closed form): within 0.1 % on the
    cruise and residual RMS, in both regimes; and at 80 ms samples the trapezoid alone would err
    by more than 1 % (so the comparison discriminates)."""
    import dataclasses as dc
    from weld_robot.evaluation.fidelity import piece_settings
    laws = [law_on(paper_plan, "double_s", 0.0445, 0.0376, 0.0454), law_on(paper_plan, "double_s", 0.3, 3.0, 30.0)]
    for piece, tol in ((5e-4, 1e-3), (0.08, None)):
        ev = restep(paper_plan, dc.replace(piece_settings(paper_plan.stepping, piece), stepped=None))
        for rec in candidate.simulate(ev, laws, hold=1.0):
            eps = rec.torch_vibration[:, :3] * 1e3
            qs = rec.torch_quasi_static[:, :3] * 1e3
            exact = weld_quality(rec.t, eps, qs, rec.duration, rec.cruise, end=rec.end, ringing=rec.ringing)
            sampled = weld_quality(rec.t, eps, qs, rec.duration, rec.cruise, end=rec.end)
            for key in ("cruise_vibration_rms_mm", "residual_rms_mm"):
                if tol is None:
                    assert abs(sampled[key] - exact[key]) > 0.01 * exact[key]
                else:
                    assert sampled[key] == pytest.approx(exact[key], rel=tol)

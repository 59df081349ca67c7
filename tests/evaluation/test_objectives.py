"""The objectives on records with analytic answers."""
import numpy as np
import pytest

from weld_robot.evaluation.objectives import metrics_of as score
from weld_robot.task import JointLimits
from weld_robot.evaluation.record import CandidateRecord


def synthetic(T=2.0, hold=1.0, dt=1e-3, n=6, amplitude=2e-6, f=5.0, residual=3e-7):
    t = np.arange(0, T + hold + dt / 2, dt)
    z = np.zeros((len(t), n))
    vib = np.zeros((len(t), 6))
    during = t <= T
    vib[during, 0] = amplitude * np.sin(2 * np.pi * f * t[during])          # whole periods in [0, T]
    vib[~during, 1] = residual * np.cos(2 * np.pi * 7.0 * (t[~during] - T))
    q = z.copy(); q[:, 2] = 0.35 * np.sin(np.pi * t / T)                     # peak 0.35 rad
    v = z.copy(); v[:, 0] = 0.1
    power = z.copy(); power[during, 4] = -3.0                                # |P| = 3 W on drive 5
    torque = z.copy(); torque[:, 1] = 6.0
    return CandidateRecord(t=t, s=t * 0, sdot=t * 0, sddot=t * 0, q=q, v=v, a=z, motor_torque=torque,
                           motor_power=power, torch_total=vib + 1e-3, torch_vibration=vib,
                           torch_quasi_static=vib * 0, duration=T)


LIMITS = JointLimits(lower=np.full(6, -0.7), upper=np.full(6, 0.7), velocity=np.full(6, 0.5),
                     acceleration=np.full(6, 5.0), torque=np.array([25, 12, 7.1, 16, 3, 5.0]))


def test_eq57_energy_constraints_and_residual():
    m = score(synthetic(), LIMITS)
    assert m.Ob1_s == 2.0
    assert m.Ob2_J == pytest.approx(3.0 * 2.0, rel=1e-12)                 # |P| T
    assert m.rms_components["dx_mm"] == pytest.approx(2e-3 / np.sqrt(2), rel=1e-5)   # A / sqrt 2, mm
    assert m.Ob3_mm == pytest.approx(2e-3 / np.sqrt(2), rel=1e-5)
    assert m.Ob3_total_mm == pytest.approx(m.Ob3_mm, rel=1e-9)        # a constant offset has no RMS
    assert m.constraints["position"] == pytest.approx(0.35 / 0.7 - 1, rel=1e-9)
    assert m.constraints["speed"] == pytest.approx(0.1 / 0.5 - 1)
    assert m.constraints["torque"] == pytest.approx(6.0 / 12 - 1)
    assert m.feasible
    assert m.residual_rms_mm == pytest.approx(3e-4 / np.sqrt(2), rel=2e-3)  # B / sqrt 2 over the hold
    assert m.residual_peak_mm == pytest.approx(3e-4, rel=1e-6)


def test_a_limit_crossed_is_infeasible():
    m = score(synthetic(), JointLimits(LIMITS.lower, LIMITS.upper, np.full(6, 0.05), LIMITS.acceleration, LIMITS.torque))
    assert m.constraints["speed"] == pytest.approx(1.0) and not m.feasible

"""Identification that refuses what it cannot read: clipped recordings, a short record's band,
each mode's uncertainty against the known truth of seeded noisy taps, and a warning when the
noise leaves a mode unresolved."""
import numpy as np
import pytest

from weld_robot.identification.modes import identify_modes
from weld_robot.identification.recording import synthetic_recording

# Table 4's modes (Hz), damping, amplitude (m/s^2), direction
TRUTH = [(6.836, 0.02, 1.0, (1.0, 0.3, 0.2)), (15.625, 0.02, 0.5, (0.1, 1.0, -0.4)),
         (23.438, 0.01, 0.25, (-0.3, 0.2, 1.0))]


@pytest.mark.parametrize("fraction", [0.5, 0.6, 0.7])
def test_a_clipped_recording_is_refused_saying_so(fraction):
    rec = synthetic_recording(TRUTH, 4.0, 1000.0, 0.02, 1)
    peak = np.abs(rec.acceleration).max()
    clipped = np.clip(rec.acceleration, -fraction * peak, fraction * peak)
    with pytest.raises(ValueError, match=r"is clipped: axis \w holds \d+ samples at .* saturated") as err:
        identify_modes(rec.t, clipped)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("rate", [500.0, 1000.0])
def test_a_short_record_finds_what_a_long_one_does(seed, rate):
    """1.5 s (1 s of decay) against 4 s: the same modes, within 0.5 %."""
    long = synthetic_recording(TRUTH, 4.0, rate, 0.02, seed)
    short = synthetic_recording(TRUTH, 1.5, rate, 0.02, seed)
    f_long = sorted(m.frequency_hz for m in identify_modes(long.t, long.acceleration))
    f_short = sorted(m.frequency_hz for m in identify_modes(short.t, short.acceleration))
    assert len(f_long) == len(f_short) == 3
    np.testing.assert_allclose(f_short, f_long, rtol=0.005)


def test_the_uncertainty_covers_the_truth():
    """frequency +- 2 standard errors holds the true frequency in >= 90 % of 20 seeds at 5 % noise
    (95 % expected for white noise), for every mode; the damping's likewise."""
    hits_f, hits_z, total = 0, 0, 0
    for seed in range(20):
        rec = synthetic_recording(TRUTH, 4.0, 500.0, 0.05, 100 + seed)
        found = sorted(identify_modes(rec.t, rec.acceleration), key=lambda m: m.frequency_hz)
        assert len(found) == 3
        for m, (f, zeta, _, _) in zip(found, TRUTH):
            assert 0 < m.frequency_se_hz < 0.01 * f and 0 < m.damping_ratio_se < zeta
            hits_f += abs(m.frequency_hz - f) <= 2 * m.frequency_se_hz
            hits_z += abs(m.damping_ratio - zeta) <= 2 * m.damping_ratio_se
            total += 1
    assert hits_f >= 0.9 * total and hits_z >= 0.9 * total


def test_noise_that_hides_a_mode_is_warned_about():
    """At 40 % noise (seed 3) a mode the fit had is dropped below the noise: one warning line."""
    warnings = []
    rec = synthetic_recording(TRUTH, 4.0, 500.0, 0.4, 3)
    found = identify_modes(rec.t, rec.acceleration, warn=warnings.append)
    assert len(found) < 3
    assert len(warnings) == 1 and "unresolved" in warnings[0] and "\n" not in warnings[0]

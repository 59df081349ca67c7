"""Identification that refuses what it cannot read: clipped recordings, a short record's band,
each mode's uncertainty against the known truth of seeded noisy taps, and a warning when the
noise leaves a mode unresolved."""
import numpy as np
import pytest

from weld_robot.identification.modes import identify_modes
from weld_robot.identification.recording import synthetic_recording
from weld_robot.identification.spectrum import CONTACT_GUARD, free_decay_start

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


@pytest.mark.parametrize("noise", [0.2, 0.3])
def test_noise_before_the_tap_is_not_taken_for_it(noise):
    """Noise of 20-30 % of the largest mode's amplitude reaches half the peak before the tap at
    0.5 s: the free decay still starts just after the tap (within 20 ms of the guard)."""
    for seed in range(10):
        rec = synthetic_recording(TRUTH, 4.0, 500.0, noise, seed)
        assert 0.5 + CONTACT_GUARD <= free_decay_start(rec.t, rec.acceleration) <= 0.52 + CONTACT_GUARD


def test_twenty_per_cent_noise_keeps_every_mode():
    """At 20 % noise, ten seeds: the three modes, each within 0.5 %, frequency and damping +- 2
    standard errors holding the truth in >= 90 % of them."""
    hits_f, hits_z, total = 0, 0, 0
    for seed in range(10):
        rec = synthetic_recording(TRUTH, 4.0, 500.0, 0.2, 200 + seed)
        found = sorted(identify_modes(rec.t, rec.acceleration, warn=pytest.fail), key=lambda m: m.frequency_hz)
        assert len(found) == 3
        for m, (f, zeta, _, _) in zip(found, TRUTH):
            assert m.frequency_hz == pytest.approx(f, rel=0.005)
            hits_f += abs(m.frequency_hz - f) <= 2 * m.frequency_se_hz
            hits_z += abs(m.damping_ratio - zeta) <= 2 * m.damping_ratio_se
            total += 1
    assert hits_f >= 0.9 * total and hits_z >= 0.9 * total


def test_a_tap_lost_in_the_noise_is_refused_unless_its_start_is_given():
    """At 40 % noise the largest sample is no larger than the noise alone reaches: one line naming
    both; given the free decay's start, the modes the noise leaves are read."""
    rec = synthetic_recording(TRUTH, 4.0, 500.0, 0.4, 3)
    with pytest.raises(ValueError, match=r"no tap stands out of the recording's noise: its largest \|a\| is "
                                         r"[\d.]+ m/s\^2 and its noise alone reaches [\d.]+ m/s\^2") as err:
        identify_modes(rec.t, rec.acceleration)
    assert "\n" not in str(err.value)
    found = sorted(m.frequency_hz for m in identify_modes(rec.t, rec.acceleration, start=0.5 + CONTACT_GUARD))
    np.testing.assert_allclose(found, [6.836, 15.625], rtol=0.005)


def test_noise_that_hides_a_mode_is_warned_about():
    """At 30 % noise (seed 5) a mode the fit had is dropped below the noise: one warning line."""
    warnings = []
    rec = synthetic_recording(TRUTH, 4.0, 500.0, 0.3, 5)
    found = identify_modes(rec.t, rec.acceleration, warn=warnings.append)
    assert len(found) < 3
    assert len(warnings) == 1 and "unresolved" in warnings[0] and "\n" not in warnings[0]

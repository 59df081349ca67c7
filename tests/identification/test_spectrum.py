"""The spectral estimates of a recording (weld_robot.identification.spectrum): the start of the
free decay and the Welch PSD."""
import numpy as np
import pytest

from weld_robot.identification.recording import synthetic_recording
from weld_robot.identification.spectrum import CONTACT_GUARD, free_decay_start, welch_psd

# (frequency Hz, damping ratio, amplitude m/s^2, direction): one of test_modes.py's cases
TWO_MODES = [(5.7, 0.03, 1.0, (1.0, 0.3, 0.2)),
             (15.6, 0.01, 0.3, (0.1, 1.0, -0.4))]


def test_free_decay_start_is_just_after_the_tap():
    """Without noise, the start is the guard after the first sample at half the peak: within a
    quarter period of the tap, plus the guard."""
    rec = synthetic_recording(TWO_MODES, 4.0, 1000.0, 0.0, 1, tap_time=0.8)
    t0 = free_decay_start(rec.t, rec.acceleration)
    assert 0.8 + CONTACT_GUARD <= t0 <= 0.8 + CONTACT_GUARD + 0.25 / 5.7


def test_welch_psd_holds_the_variance_and_the_peak():
    """White noise: the PSD integrates to the variance summed over the axes; a mode: the peak at
    its frequency.  A Recording and (t, acc) give the same."""
    noise = synthetic_recording([], 20.0, 500.0, 0.1, 6)
    f, psd = welch_psd(noise)
    assert f.shape == psd.shape and psd.ndim == 1
    assert np.sum(psd) * (f[1] - f[0]) == pytest.approx(3 * 0.1 ** 2, rel=0.05)
    rec = synthetic_recording([(15.6, 0.01, 1.0, (1.0, 1.0, 0.0))], 8.0, 500.0, 0.01, 6)
    f, psd = welch_psd(rec.t, rec.acceleration)
    assert f[np.argmax(psd)] == pytest.approx(15.6, abs=f[1] - f[0])
    np.testing.assert_array_equal(welch_psd(rec)[1], psd)

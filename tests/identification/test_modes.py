"""Mode identification from tap tests (weld_robot.identification.modes): against the known truth
of seeded synthetic recordings, and the refusal of bad arguments and of recordings that are not a
free decay."""
import numpy as np
import pytest

from weld_robot.identification.modes import IdentifiedMode, identify_modes
from weld_robot.identification.recording import Recording, synthetic_recording
from weld_robot.identification.spectrum import free_decay_start

# (frequency Hz, damping ratio, amplitude m/s^2, direction), strongest first; duration s, rate Hz
CASES = {
    "one mode": ([(5.7, 0.02, 1.0, (1.0, 0.3, 0.2))], 6.0, 500.0),
    "two modes": ([(5.7, 0.03, 1.0, (1.0, 0.3, 0.2)),
                   (15.6, 0.01, 0.3, (0.1, 1.0, -0.4))], 8.0, 800.0),
    "three modes": ([(5.7, 0.05, 1.0, (1.0, 0.3, 0.2)),
                     (15.6, 0.02, 0.4, (0.1, 1.0, -0.4)),
                     (23.4, 0.005, 0.1, (-0.3, 0.2, 1.0))], 10.0, 1000.0),
    "three modes, short and slow": ([(5.7, 0.05, 1.0, (1.0, 0.3, 0.2)),
                                     (15.6, 0.02, 0.4, (0.1, 1.0, -0.4)),
                                     (23.4, 0.01, 0.1, (-0.3, 0.2, 1.0))], 5.0, 500.0),
}
FREQUENCY_TOL = 0.005        # relative
DAMPING_TOL = 0.20           # relative
AMPLITUDE_TOL = 0.10         # relative, against the envelope at the start of the fitted window
DIRECTION_TOL = 0.02         # 1 - |cos| of the angle to the true direction


def unit(d) -> np.ndarray:
    """The direction made unit, largest component positive (IdentifiedMode's convention)."""
    d = np.asarray(d, float) / np.linalg.norm(d)
    return d * np.sign(d[np.argmax(np.abs(d))])


def check_against_truth(found: list[IdentifiedMode], truth, rec: Recording, tap_time: float) -> None:
    """Same count and order; frequency, damping, amplitude (the envelope at the start of the
    free decay) and direction of each within the tolerances."""
    assert [round(m.frequency_hz, 1) for m in found] == pytest.approx([f for f, *_ in truth], rel=0.02)
    t0 = free_decay_start(rec.t, rec.acceleration)
    for mode, (f, zeta, amplitude, direction) in zip(found, truth):
        assert mode.frequency_hz == pytest.approx(f, rel=FREQUENCY_TOL)
        assert mode.damping_ratio == pytest.approx(zeta, rel=DAMPING_TOL)
        envelope = amplitude * np.exp(-zeta * 2 * np.pi * f * (t0 - tap_time))
        assert mode.amplitude == pytest.approx(envelope, rel=AMPLITUDE_TOL)
        assert np.linalg.norm(mode.direction) == pytest.approx(1.0, abs=1e-12)
        assert np.max(np.abs(mode.direction)) == max(mode.direction)
        assert np.dot(mode.direction, unit(direction)) > 1 - DIRECTION_TOL
    amplitudes = [m.amplitude for m in found]
    assert amplitudes == sorted(amplitudes, reverse=True)


@pytest.mark.parametrize("noise", [0.01, 0.05])
@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("case", list(CASES))
def test_identifies_known_modes(case, seed, noise):
    """1, 2 and 3 modes (damping 0.5-5 %, amplitudes over a factor 10, noise 1-5 % of the
    largest amplitude) come back within 0.5 % in frequency and 20 % in damping, strongest first."""
    truth, duration, rate = CASES[case]
    rec = synthetic_recording(truth, duration, rate, noise, seed)
    found = identify_modes(rec.t, rec.acceleration)
    assert len(found) == len(truth)
    check_against_truth(found, truth, rec, tap_time=0.5)


@pytest.mark.parametrize("noise", [0.01, 0.05])
@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("f2, zeta, duration", [(6.6, 0.03, 5.0), (6.6, 0.01, 8.0), (6.1, 0.01, 10.0)])
def test_close_modes_are_resolved(f2, zeta, duration, seed, noise):
    """6.0 Hz and 6.6 Hz (and 6.1 Hz when lightly damped over 10 s: 0.1 Hz is a little less than
    the half-power bandwidths' sum, 0.12 Hz), different directions, are two modes."""
    truth = [(6.0, zeta, 1.0, (1.0, 0.2, 0.0)), (f2, zeta, 0.5, (0.0, 1.0, 0.3))]
    rec = synthetic_recording(truth, duration, 500.0, noise, seed)
    found = identify_modes(rec.t, rec.acceleration)
    assert len(found) == 2
    check_against_truth(found, truth, rec, tap_time=0.5)


@pytest.mark.parametrize("seed", [1, 2])
def test_unresolvable_modes_come_back_as_one(seed):
    """6.00 and 6.02 Hz at 2 % damping over 5 s (a separation a tenth of the bandwidth) are one
    mode, between the two, at about their amplitude-weighted frequency, with their damping; not
    two modes of garbage."""
    truth = [(6.0, 0.02, 1.0, (1.0, 0.2, 0.0)), (6.02, 0.02, 0.5, (1.0, 0.25, 0.0))]
    rec = synthetic_recording(truth, 5.0, 500.0, 0.02, seed)
    found = identify_modes(rec.t, rec.acceleration)
    assert len(found) == 1
    assert 6.0 < found[0].frequency_hz < 6.02
    assert found[0].frequency_hz == pytest.approx((6.0 + 0.5 * 6.02) / 1.5, abs=0.002)
    assert found[0].damping_ratio == pytest.approx(0.02, rel=0.05)


@pytest.mark.parametrize("seed", [1, 2])
def test_frequency_is_the_undamped_natural_one(seed):
    """At 15 % damping the damped frequency is 1.1 % below the natural one; the natural one is
    reported, and the damping with it."""
    truth = [(12.0, 0.15, 1.0, (1.0, 0.5, 0.0))]
    rec = synthetic_recording(truth, 3.0, 500.0, 0.01, seed)
    (mode,) = identify_modes(rec.t, rec.acceleration)
    assert mode.frequency_hz == pytest.approx(12.0, rel=0.002)
    assert abs(mode.frequency_hz - 12.0 * np.sqrt(1 - 0.15 ** 2)) > 0.1
    assert mode.damping_ratio == pytest.approx(0.15, rel=0.02)


def test_tap_late_in_a_long_recording():
    """The tap 20 s into a 25 s recording at 1 kHz: the free decay, not the quiet start, is used."""
    truth = CASES["two modes"][0]
    rec = synthetic_recording(truth, 25.0, 1000.0, 0.02, 9, tap_time=20.0)
    found = identify_modes(rec.t, rec.acceleration)
    assert len(found) == 2
    check_against_truth(found, truth, rec, tap_time=20.0)


def test_max_modes_keeps_the_strongest():
    truth, duration, rate = CASES["three modes"]
    rec = synthetic_recording(truth, duration, rate, 0.02, 7)
    found = identify_modes(rec.t, rec.acceleration, max_modes=2)
    assert len(found) == 2
    check_against_truth(found, truth[:2], rec, tap_time=0.5)


def test_band_restricts_the_search():
    truth, duration, rate = CASES["three modes"]
    rec = synthetic_recording(truth, duration, rate, 0.02, 8)
    found = identify_modes(rec.t, rec.acceleration, band=(10.0, 30.0))
    assert len(found) == 2
    check_against_truth(found, truth[1:], rec, tap_time=0.5)


def test_more_modes_than_max_modes_are_fitted_and_left_out():
    """Five modes in band with max_modes = 2: the fit holds the others too, so the two strongest
    come back as accurate as with max_modes = 5."""
    truth = [(5.7, 0.02, 1.0, (1.0, 0.3, 0.2)), (15.6, 0.01, 0.3, (0.1, 1.0, -0.4)),
             (31.0, 0.01, 0.2, (1.0, 1.0, 1.0)), (45.0, 0.01, 0.15, (1.0, -1.0, 0.0)),
             (23.4, 0.005, 0.1, (-0.3, 0.2, 1.0))]
    rec = synthetic_recording(truth, 8.0, 800.0, 0.01, 2)
    found = identify_modes(rec.t, rec.acceleration, max_modes=2)
    check_against_truth(found, truth[:2], rec, tap_time=0.5)


def test_test_motion_needs_start_and_band():
    """A test motion (a 0.8 Hz, 3 m/s^2 swing until 1.25 s, gravity on z) then the free decay:
    the default window starts inside the motion and is refused in one line; from start = 1.25 s
    with a band above the motion the modes come back."""
    truth = [(5.7, 0.02, 1.0, (1.0, 0.3, 0.2)), (15.6, 0.01, 0.3, (0.1, 1.0, -0.4))]
    rec = synthetic_recording(truth, 6.0, 500.0, 0.02, 4, tap_time=1.25)
    acc = rec.acceleration.copy()
    moving = rec.t < 1.25
    acc[moving, 0] += 3.0 * np.sin(2 * np.pi * 0.8 * rec.t[moving])
    acc[:, 2] += 9.81
    with pytest.raises(ValueError, match="is not a free decay") as err:
        identify_modes(rec.t, acc)
    assert "\n" not in str(err.value) and "start" in str(err.value)
    found = identify_modes(rec.t, acc, start=1.25, band=(3.0, 100.0))
    assert len(found) == 2
    for mode, (f, zeta, *_rest) in zip(found, truth):
        assert mode.frequency_hz == pytest.approx(f, rel=FREQUENCY_TOL)
        assert mode.damping_ratio == pytest.approx(zeta, rel=DAMPING_TOL)


def test_noise_alone_is_refused():
    """No tap stands out of white noise; given a start, no PSD peak does either."""
    rec = synthetic_recording([], 5.0, 500.0, 0.05, 3)
    with pytest.raises(ValueError, match="no tap stands out of the recording's noise"):
        identify_modes(rec.t, rec.acceleration)
    with pytest.raises(ValueError, match="no PSD peak in the band"):
        identify_modes(rec.t, rec.acceleration, start=1.0)


@pytest.mark.parametrize("kwargs, match", [
    (dict(max_modes=0), "max_modes = 0; an integer >= 1 expected"),
    (dict(band=(30.0, 10.0)), r"band = \(30.0, 10.0\) Hz; 0 <= low < high <= 250 Hz"),
    (dict(band=(1.0, 400.0)), "<= 250 Hz"),
    (dict(min_prominence=0.0), "min_prominence = 0.0; > 0 expected"),
    (dict(start=5.99), "start = 5.99 s leaves 5 samples"),
])
def test_bad_arguments_are_refused(kwargs, match):
    rec = synthetic_recording(CASES["one mode"][0], 6.0, 500.0, 0.01, 1)
    with pytest.raises(ValueError, match=match):
        identify_modes(rec.t, rec.acceleration, **kwargs)

"""Modes (frequency, damping, amplitude, direction) of an accelerometer recording at the torch.

:func:`identify_modes` takes a recording's free decay (weld_robot.identification.recording reads
recordings), finds the peaks of its spectrum (weld_robot.identification.spectrum), fits damped
sinusoids from them to the three axes jointly (weld_robot.identification.decay_fit) and returns the
strongest modes.

Reported per mode
-----------------
* ``frequency_hz`` = ``sqrt(sigma^2 + omega^2) / 2 pi``, the undamped natural frequency (Hz);
* ``damping_ratio`` = ``sigma / omega_n``;
* ``amplitude`` = ``sqrt(sum_c B_kc^2 + C_kc^2)`` (m/s^2): the envelope of the mode at ``t0``,
  norm over the three axes (not extrapolated back to the tap's onset);
* ``direction``: the principal left singular vector of the 3x2 matrix ``[B_k C_k]`` (a
  classically damped mode moves the three axes in phase, so the matrix has rank one), sign fixed
  so that its largest component is positive;

with ``sigma``, ``omega``, ``B``, ``C`` the decay fit's (weld_robot.identification.decay_fit).

Window and assumptions
----------------------
The fit's window runs from ``t0``, the start of the free decay, to the end of the recording;
``t0`` is ``start`` when given, else ``CONTACT_GUARD`` after the tap's onset
(weld_robot.identification.spectrum.free_decay_start).  One tap per recording, a structure that is
linear and time-invariant over the recording (the robot holds its pose) and white measurement
noise are assumed.  A test-motion recording has the motion's own, large, low-frequency content and
its peak lies inside the motion: pass ``start`` = a time after the motion has stopped, and a
``band`` that excludes the motion's content.  ``band`` chooses which peaks and poles are sought;
the fit is on the raw signal from ``t0``, so that window must be free decay.  Modes outside the
band are not fitted: their ringing stays in the residual, which biases the in-band modes little
when it is well apart in frequency (tested with a strong 5.7 Hz mode outside a (10, 30) Hz band).

Steps
-----
1. Peaks of the free decay's Welch PSD in ``band`` (weld_robot.identification.spectrum, which
   also gives the default band); no peak: ``ValueError``.
2. Starting poles, 3. pruning, 4. weak modes from the residual, 5. the residual's check
   (weld_robot.identification.decay_fit); a fit that does not converge, no mode left or a
   residual that is not stationary noise: ``ValueError``.
6. The ``max_modes`` largest amplitudes are returned, strongest first.

Accuracy
--------
tests/identification holds seeded synthetic taps (modes at 5.7, 15.6 and 23.4 Hz or 6.0 with 6.1
or 6.6 Hz, damping 0.5-5 %, amplitudes over a factor 10, noise of 1-5 % of the largest amplitude,
5-10 s at 500-1000 Hz) to 0.5 % in frequency, 20 % in damping ratio and 10 % in amplitude.  A mode
that is both weak and heavily damped (a short time constant) is found but is intrinsically less
certain; it is not in the tests' tolerance (docs/results.md gives the errors found).
"""
from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Callable

import numpy as np
from threadpoolctl import threadpool_limits

from weld_robot.identification.clipping import check_clipping
from weld_robot.identification.decay_fit import check_residual, fit_decay
from weld_robot.identification.recording import MIN_SAMPLES, Recording, check_sampling
from weld_robot.identification.spectrum import free_decay_start, spectral_peaks


@dataclass(frozen=True)
class IdentifiedMode:
    """One identified mode.

    ``frequency_hz``: undamped natural frequency (Hz); ``damping_ratio``: fraction of critical;
    ``amplitude`` (m/s^2): initial envelope of the fitted damped sinusoid at the start of the free
    decay, norm over the three axes; ``direction``: unit vector of the mode's acceleration at the
    torch (sensor axes), sign fixed so that its largest component is positive;
    ``frequency_se_hz``, ``damping_ratio_se``: standard errors from the fit's covariance
    (s^2 (J^T J)^-1; white noise assumed): frequency_hz +- 2 frequency_se_hz is a 95 % interval.
    """
    frequency_hz: float
    damping_ratio: float
    amplitude: float
    direction: tuple[float, float, float]
    frequency_se_hz: float = float("nan")     # Hz, standard error of frequency_hz (white noise)
    damping_ratio_se: float = float("nan")    # -, standard error of damping_ratio


def _direction(b: np.ndarray, c: np.ndarray) -> tuple[float, float, float]:
    """Unit vector of a mode's per-axis amplitudes [b c] (3, 2): the principal left singular
    vector, its largest component positive."""
    u = np.linalg.svd(np.column_stack([b, c]))[0][:, 0]
    u = u * np.sign(u[np.argmax(np.abs(u))])
    return tuple(float(v) for v in u)


def identify_modes(t: np.ndarray, acc: np.ndarray, max_modes: int = 4,
                   band: tuple[float, float] | None = None, min_prominence: float = 1e-3,
                   start: float | None = None, warn: Callable[[str], None] | None = None) -> list[IdentifiedMode]:
    """The dominant modes of a tap test's recording, strongest (largest amplitude) first.

    t (m,) s uniformly sampled, acc (m, 3) m/s^2.  ``max_modes``: at most this many are returned.
    ``band`` (Hz): where modes are sought, default from the decay's length and rate
    (weld_robot.identification.spectrum.default_band).  A clipped recording is refused
    (weld_robot.identification.clipping).  ``warn`` (default stderr) gets one line when the noise
    leaves a mode unresolved (a PSD peak or a fitted mode dropped as insignificant or merged).
    ``min_prominence``: a PSD peak's least prominence, as a fraction of the largest PSD value in
    band.  ``start`` (s): the start of the free decay, default :func:`free_decay_start`.  The
    method, the window and what is dropped are in the module docstring.  BLAS runs
    single-threaded here, as in weld_robot.along_path.tables (docs/results.md, Speed, says why).
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _identify(t, acc, max_modes, band, min_prominence, start, warn)


def _identify(t: np.ndarray, acc: np.ndarray, max_modes: int, band: tuple[float, float] | None,
              min_prominence: float, start: float | None, warn=None) -> list[IdentifiedMode]:
    """identify_modes without the thread limit."""
    rec = Recording(t, acc, "identify_modes")
    t, acc = rec.t, rec.acceleration
    check_sampling("identify_modes", t)
    check_clipping(acc)
    if not (isinstance(max_modes, int) and max_modes >= 1):
        raise ValueError(f"max_modes = {max_modes!r}; an integer >= 1 expected")
    if not min_prominence > 0:
        raise ValueError(f"min_prominence = {min_prominence!r}; > 0 expected")
    nyquist = rec.rate_hz / 2
    if band is not None and not 0 <= band[0] < band[1] <= nyquist:
        raise ValueError(f"band = {band} Hz; 0 <= low < high <= {nyquist:g} Hz (Nyquist) expected")
    t0 = free_decay_start(t, acc) if start is None else float(start)
    i0 = int(np.searchsorted(t, t0))
    if not (t[0] <= t0 <= t[-1] and t.size - i0 >= MIN_SAMPLES):
        raise ValueError(f"start = {t0:g} s leaves {t.size - i0} samples of the recording "
                         f"[{t[0]:g}, {t[-1]:g}] s; at least {MIN_SAMPLES} expected")
    tau, y = t[i0:] - t[i0], acc[i0:]
    given_band = band is not None
    peaks, band = spectral_peaks(t[i0:], y, band, min_prominence, max_modes + 2)
    notes: list = []
    fit = fit_decay(t, acc, peaks, band, max_modes, tau, y, notes)
    check_residual(tau, y, fit, band, float(t[i0]), given_band)
    order = np.argsort(fit.amplitude)[::-1][:max_modes]
    lost = [(f, why) for f, why in notes if np.min(np.abs(fit.frequency - f) / f) > 0.02]
    if lost:
        (warn or (lambda m: print(m, file=sys.stderr)))(
            "warning: the noise leaves " + "; ".join(f"a mode near {f:.4g} Hz unresolved ({why})" for f, why in lost)
            + ": a longer record, a harder tap or less noise would resolve it")
    return [IdentifiedMode(float(fit.frequency[i]), float(fit.damping[i]), float(fit.amplitude[i]),
                           _direction(fit.b[i], fit.c[i]), float(fit.frequency_se[i]), float(fit.damping_se[i]))
            for i in order]

"""Spectral estimates of a recording's free decay: where it starts, its Welch PSD, and the PSD's
peaks, from which weld_robot.identification.modes starts its fit.

Start of the free decay
-----------------------
``t0`` is ``CONTACT_GUARD`` (5 ms) after the tap's onset (:func:`free_decay_start`): a hammer's
contact (0.5-5 ms, steel to rubber tip) is over by then.  The onset is found in two steps on
``|a - median(a)|`` (norm over the axes).  First its level crossing: the first sample at half its
largest value, or at the level the noise alone reaches in the record with a chance of
``ONSET_FALSE_ALARM`` if that is higher (white Gaussian noise on each axis, its variance the least
mean square of ``NOISE_BLOCKS`` blocks of the record: the quiet before the tap or the decay's end).
Without that floor, a noise sample before the tap that reaches half the peak is taken for the tap
in a noisy record.  Then where the signal rises out of the noise before the crossing: the start of
the stretch up to it with the most energy above twice the noise's mean square (a CUSUM change
point).  The onset rather than the largest value, because the largest value of a lightly damped
response can come several cycles after the tap, and the cycles before it hold the well-damped
modes.  A record whose largest value does not reach the noise's level holds no tap that stands out
of it: ``ValueError``, naming both, unless the start is given.

Peaks (step 1 of weld_robot.identification.modes)
-------------------------------------------------
The Welch PSD (Hann; :func:`welch_psd`) of the free decay, summed over the axes, and
``scipy.signal.find_peaks`` in ``band`` with a prominence of at least ``min_prominence`` times the
largest PSD value there and a height of at least ``OVER_FLOOR`` times the band's median PSD (the
noise floor: a white noise's Welch PSD seldom reaches 3 times its mean, so noise wiggles are not
taken for modes).  The default band comes from the free decay's length T and rate
(:func:`default_band`): from ``LOW_CYCLES / T`` (three periods of a mode fit in the decay) to 0.8
of the Nyquist frequency (below an accelerometer's anti-alias roll-off).  The Welch segments are
the largest power of two in half the decay; when they are too short to resolve the band's low edge
(a short record), the whole decay is one segment under a falling half-Hann window
(:func:`decay_periodogram`), zero-padded four times.  No peak:
``ValueError``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal, stats

from weld_robot.identification.recording import Recording

OVER_FLOOR = 10.0             # a PSD peak's least height over the band's median PSD (the noise floor)
CONTACT_GUARD = 0.005         # s after the tap's onset: a hammer's contact (0.5-5 ms) is over
LOW_CYCLES = 3.0              # periods of the default band's low edge in the free decay
ONSET_FALSE_ALARM = 0.01      # chance that the noise alone reaches the onset's level in a record
NOISE_BLOCKS = 16             # blocks of a record whose least mean square is its noise's variance


def _as_arrays(rec_or_t: Recording | np.ndarray, acc: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(rec_or_t, Recording):
        return rec_or_t.t, rec_or_t.acceleration
    if acc is None:
        raise ValueError("welch_psd: acc (m, 3) is needed with a time array; or pass a Recording")
    rec = Recording(rec_or_t, acc, "welch_psd")
    return rec.t, rec.acceleration


def welch_psd(rec_or_t: Recording | np.ndarray, acc: np.ndarray | None = None,
              nperseg: int | None = None, nfft: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD (Hann window, half overlap, mean removed per segment) summed over the three axes.

    ``rec_or_t``: a Recording, or t (m,) s with ``acc`` (m, 3) m/s^2.  ``nperseg`` defaults to
    the largest power of two not above m / 2.  Returns f (k,) Hz and psd (k,) (m/s^2)^2/Hz.
    """
    t, a = _as_arrays(rec_or_t, acc)
    if nperseg is None:
        nperseg = 2 ** int(np.floor(np.log2(max(t.size // 2, 8))))
    fs = 1.0 / float(np.median(np.diff(t)))
    nperseg = min(nperseg, t.size)
    f, p = signal.welch(a, fs=fs, window="hann", nperseg=nperseg, nfft=max(nfft or nperseg, nperseg), axis=0,
                        detrend="constant", scaling="density")
    return f, p.sum(axis=1)


def free_decay_start(t: np.ndarray, acc: np.ndarray, guard: float = CONTACT_GUARD) -> float:
    """The start of the free decay (s): the first sample ``guard`` s or more after the tap's onset
    (the module docstring says how the onset is found).  t (m,) s, acc (m, 3) m/s^2.  ValueError
    when no sample stands out of the noise."""
    t = np.asarray(t, dtype=float)
    a = np.asarray(acc, dtype=float)
    size = np.linalg.norm(a - np.median(a, axis=0), axis=1)
    variance = noise_variance(size)
    noise = noise_onset_level(variance, size.size)
    level = max(0.5 * size.max(), noise)
    if not size.max() > level or not np.isfinite(level):
        raise ValueError(f"no tap stands out of the recording's noise: its largest |a| is {size.max():.3g} m/s^2 "
                         f"and its noise alone reaches {noise:.3g} m/s^2; tap harder, use a quieter sensor "
                         "or give the free decay's start (identify --start S; a recording's start: in "
                         "measurements)")
    crossing = int(np.argmax(size >= level))
    onset = t[_rise_start(size[:crossing + 1], variance)]
    return float(t[min(int(np.searchsorted(t, onset + guard - 1e-6 * (t[1] - t[0]))), t.size - 1)])


def _rise_start(size: np.ndarray, variance: float) -> int:
    """Where the signal rises out of the noise before its level crossing, the last sample of
    ``size`` (m,): the start of the stretch up to the crossing with the most energy above twice the
    noise's mean square (a CUSUM change point; the latest of equal ones)."""
    gain = np.cumsum((size ** 2 - 6.0 * variance)[::-1])[::-1]
    return int(np.flatnonzero(gain >= gain.max())[-1])


def noise_onset_level(variance: float, samples: int) -> float:
    """The level (m/s^2) that white Gaussian noise of three axes, ``variance`` ((m/s^2)^2) per axis
    (:func:`noise_variance`), reaches anywhere in a record of ``samples`` samples (the norm over
    the axes) with a chance of ``ONSET_FALSE_ALARM``."""
    return float(np.sqrt(variance * stats.chi2.isf(ONSET_FALSE_ALARM / samples, 3)))


def noise_variance(size: np.ndarray) -> float:
    """The noise's variance per axis ((m/s^2)^2) in a record of ``size`` (m,) samples (the norm
    over three axes): the least mean square of ``NOISE_BLOCKS`` blocks of it, over 3."""
    m = size.size // NOISE_BLOCKS
    if m < 1:
        return 0.0
    return float(np.min(np.mean(size[:NOISE_BLOCKS * m].reshape(NOISE_BLOCKS, m) ** 2, axis=1))) / 3


def decay_periodogram(acc: np.ndarray, fs: float, nfft: int) -> tuple[np.ndarray, np.ndarray]:
    """The periodogram of a whole free decay acc (m, 3), summed over the axes, with a falling
    half-Hann window (1 at the decay's start, 0 at its end: the decay's own start, where a
    well-damped mode lives, is kept), zero-padded to ``nfft``."""
    m = acc.shape[0]
    window = 0.5 * (1 + np.cos(np.pi * np.arange(m) / m))
    f, p = signal.periodogram(acc, fs=fs, window=window, nfft=nfft, detrend="constant", axis=0, scaling="density")
    return f, p.sum(axis=1)


def default_band(samples: int, rate_hz: float) -> tuple[float, float]:
    """The band modes are sought in by default (Hz), from the free decay's length and rate:
    ``LOW_CYCLES`` periods of its low edge fit in the decay (a slower mode cannot be told from a
    drift), and its high edge is 0.8 of the Nyquist frequency (below an accelerometer's
    anti-alias roll-off)."""
    return LOW_CYCLES * rate_hz / samples, 0.8 * rate_hz / 2


@dataclass(frozen=True)
class Peak:
    """A peak of the PSD: where it is, how wide, and the damping its width suggests."""
    frequency: float      # Hz
    lower: float          # Hz, the half-prominence width widened by two PSD bins
    upper: float
    damping: float        # from the half-prominence width, a starting value only


def spectral_peaks(t: np.ndarray, acc: np.ndarray, band: tuple[float, float] | None,
                   min_prominence: float, count: int) -> tuple[list[Peak], tuple[float, float]]:
    """The ``count`` most prominent PSD peaks of the free decay in band, and the band used."""
    fs = 1.0 / float(np.median(np.diff(t)))
    lo, hi = default_band(t.size, fs) if band is None else band
    nperseg = 2 ** int(np.floor(np.log2(max(t.size // 2, 8))))
    if fs / nperseg > lo / 2:           # segments too short to resolve the band's low edge: the whole decay
        nfft = 2 ** int(np.ceil(np.log2(4 * t.size)))
        f, psd = decay_periodogram(acc, fs, nfft)
        df = fs / nfft
    else:
        f, psd = welch_psd(t, acc, nperseg=nperseg)
        df = fs / nperseg
    inside = np.flatnonzero((f >= lo) & (f <= hi))
    if inside.size < 3:
        raise ValueError(f"band ({lo:.4g}, {hi:.4g}) Hz holds {inside.size} PSD bins of {df:.3g} Hz; "
                         "a band of at least 3 bins expected (a wider band or a longer decay)")
    p = psd[inside]
    idx, props = signal.find_peaks(p, prominence=min_prominence * p.max(), height=OVER_FLOOR * np.median(p))
    if idx.size == 0:
        raise ValueError(f"no PSD peak in the band ({lo:.4g}, {hi:.4g}) Hz with a prominence of at least "
                         f"min_prominence = {min_prominence:g} times the largest PSD value and a "
                         f"height of {OVER_FLOOR:g} times the median (the noise floor); a recording "
                         "with a resonance in band (or a smaller min_prominence) expected")
    keep = np.argsort(props["prominences"])[::-1][:count]
    idx = idx[keep]
    width, _, left, right = signal.peak_widths(p, idx, rel_height=0.5)
    base = f[inside[0]]
    peaks = [Peak(frequency=float(f[inside[i]]), lower=float(base + (left[k] - 2) * df),
                  upper=float(base + (right[k] + 2) * df),
                  damping=float(np.clip(width[k] * df / (2 * f[inside[i]]), 0.002, 0.1)))
             for k, i in enumerate(idx)]
    return peaks, (lo, hi)

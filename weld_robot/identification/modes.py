"""Modes (frequency, damping, amplitude, direction) of an accelerometer recording at the torch.

A recording is a CSV with the columns ``t,ax,ay,az`` (s, m/s^2; any order, uniform sampling) of
the torch's acceleration after a tap with a hammer, or after a short test motion stops.

What is fitted
--------------
Over the free decay, ``tau = t - t0 >= 0`` with ``t0`` the start of the free decay, every axis
``c`` of the acceleration is modelled as a constant plus K exponentially damped sinusoids with a
frequency and a decay rate shared by the three axes::

    a_c(tau) = o_c + sum_k exp(-sigma_k tau) (B_kc cos(omega_k tau) + C_kc sin(omega_k tau))

``sigma_k = zeta_k omega_nk`` (1/s), ``omega_k = omega_nk sqrt(1 - zeta_k^2)`` (rad/s, damped),
``B_kc, C_kc`` (m/s^2) give axis c's amplitude and phase, ``o_c`` (m/s^2) absorbs gravity and the
sensor's bias.  The 8K + 3 parameters minimise the plain (unweighted) sum of squared residuals of
all three axes over every sample from ``t0`` to the end of the recording
(``scipy.optimize.least_squares``, Levenberg-Marquardt, analytic Jacobian).  The noise-only tail
does not bias the fit; it only costs time.  Reported per mode:

* ``frequency_hz`` = ``sqrt(sigma^2 + omega^2) / 2 pi``, the undamped natural frequency (Hz);
* ``damping_ratio`` = ``sigma / omega_n``;
* ``amplitude`` = ``sqrt(sum_c B_kc^2 + C_kc^2)`` (m/s^2): the envelope of the mode at ``t0``,
  norm over the three axes (not extrapolated back to the tap's onset);
* ``direction``: the principal left singular vector of the 3x2 matrix ``[B_k C_k]`` (a
  classically damped mode moves the three axes in phase, so the matrix has rank one), sign fixed
  so that its largest component is positive.

Window and assumptions
----------------------
``t0`` is ``CONTACT_GUARD`` (5 ms) after the tap's onset, the first sample where
``|a - median(a)|`` (norm over the axes) reaches half its largest value (:func:`free_decay_start`):
a hammer's contact (0.5-5 ms, steel to rubber tip) is over by then.  The onset rather than the
largest value, because the largest value of a lightly damped response can come several cycles
after the tap, and the cycles before it are the ones that hold the well-damped modes.  One tap per
recording, a structure that is linear and time-invariant over the recording (the robot holds its
pose) and white measurement noise are assumed.  A test-motion recording has the motion's own,
large, low-frequency content and its peak lies inside the motion: pass ``start`` = a time after the
motion has stopped, and a ``band`` that excludes the motion's content.  ``band`` chooses which
peaks and poles are sought; the fit is on the raw signal from ``t0``, so that window must be free
decay.  Modes outside the band are not fitted: their ringing stays in the residual, which biases
the in-band modes little when it is well apart in frequency (tested with a strong 5.7 Hz mode
outside a (10, 30) Hz band).

How the fit is started, what is dropped, what is refused
-------------------------------------------------------
1. Peaks: the Welch PSD (Hann; :func:`welch_psd`) of the free decay, summed over the axes, and
   ``scipy.signal.find_peaks`` in ``band`` with a prominence of at least ``min_prominence``
   times the largest PSD value there and a height of at least ``OVER_FLOOR`` times the band's
   median PSD (the noise floor: a white noise's Welch PSD seldom reaches 3 times its mean, so
   noise wiggles are not taken for modes).  The default band is ``(4 df, 0.8 f_Nyquist)`` with
   ``df`` the PSD's resolution: the lowest frequency clear of the Hann window's zero-frequency main
   lobe (a fraction of the Nyquist frequency would exclude a robot's first mode at a high sampling
   rate), and below an accelerometer's anti-alias roll-off.  No peak: ``ValueError``.
2. Starting poles: ESPRIT (the three axes' Hankel matrices stacked) on the free decay,
   band-passed (zero phase) and decimated to about four times ``ESPRIT_REACH`` times the top
   peak's frequency.  A pole is a candidate if it is a decaying mode with ``zeta < MAX_DAMPING``
   that lies under a peak (its half-prominence width widened by two PSD bins), so that one broad
   peak can hold two close modes; a peak with no such pole is seeded with its own frequency and
   the damping of its width.  The candidates whose amplitude in a linear fit (poles fixed)
   reaches ``SIGNIFICANCE`` standard errors (at most ``max_modes + 2``, at least the best) start
   the nonlinear fit.
3. Pruning: after a fit a mode is dropped and the rest refitted if it is not a decaying mode in
   band (``zeta <= 0``, ``zeta >= MAX_DAMPING``, frequency outside ``band``), weaker than
   ``AMPLITUDE_FLOOR`` times the strongest, below ``SIGNIFICANCE`` standard errors of amplitude
   (covariance ``s^2 (J^T J)^-1`` at the solution), or not resolved from another mode
   (frequencies closer than ``SIGNIFICANCE`` combined standard errors; the weaker goes).  Modes
   too close to be resolved thus come back as one mode, at about their amplitude-weighted
   frequency.  A fit that does not converge raises ``ValueError``; so does a fit with no mode
   left.
4. Weak modes: a weak, well-damped mode hardly shows in a Welch PSD (most segments are noise), so
   the residual of the fit is searched too: ESPRIT over the whole band gives poles, the one with
   the most significant amplitude (linear fit to the residual) is added if it reaches
   ``SIGNIFICANCE``, everything is refitted and pruned, and so on while the mode count grows, up
   to ``2 max_modes + 2`` modes (fitting the modes beyond ``max_modes`` keeps them out of the
   residual).
5. Check: the residual must be stationary noise: a stretch of the window (one of
   ``RESIDUAL_CHUNKS``) with an RMS above ``RESIDUAL_LIMIT`` times the median stretch's and
   above ``RESIDUAL_FRACTION`` of the peak acceleration is refused (``ValueError``): the window
   holds a motion or a second tap, or more modes than were fitted.  With a ``band`` given, the
   residual is band-passed first (8th-order Butterworth, zero phase; the out-of-band modes are not
   fitted) and its first two periods of the band's low edge, the filter's settling on the window's
   abrupt start, are left out.
6. The ``max_modes`` largest amplitudes are returned, strongest first.

Accuracy (tests/identification, seeded synthetic taps with modes at 5.7, 15.6 and 23.4 Hz or
6.0 with 6.1 or 6.6 Hz, damping 0.5-5 %, amplitudes over a factor 10, noise of 1-5 % of the
largest amplitude, 5-10 s at 500-1000 Hz): worst errors 0.21 % in frequency, 5.1 % in damping
ratio, 5 % in amplitude.  A mode that is both weak and heavily damped (10 % of the largest
amplitude, 5 % damping at 23.4 Hz: 0.14 s time constant) is found but is intrinsically less
certain: up to 0.44 % and 6 % at 1 % noise, 2.3 % and 26 % at 5 % noise (6 seeds); it is not in
the tests' tolerance.
"""
from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import signal
from scipy.optimize import least_squares
from threadpoolctl import threadpool_limits

from weld_robot.atomic import write_atomic

COLUMNS = ("t", "ax", "ay", "az")
MIN_SAMPLES = 64              # fewer samples hold no resolvable decay
UNIFORM_TOLERANCE = 0.01      # largest |dt - median dt| / median dt of a uniform sampling
MAX_DAMPING = 0.2             # a fitted "mode" with more damping is not a structural mode
SIGNIFICANCE = 5.0            # standard errors a mode's amplitude and separation must exceed
OVER_FLOOR = 10.0             # a PSD peak's least height over the band's median PSD (the noise floor)
CONTACT_GUARD = 0.005         # s after the tap's onset: a hammer's contact (0.5-5 ms) is over
ESPRIT_REACH = 1.5            # ESPRIT seeks poles up to this times the highest PSD peak's upper edge
RESIDUAL_POLES = 4            # poles ESPRIT seeks in a fit's residual
ESPRIT_SAMPLES = 2048         # at most this many (decimated) samples of the decay go to ESPRIT
ESPRIT_ROWS = 256             # at most this many rows of its Hankel matrices
MAX_EVALUATIONS = 400         # of the least-squares fit, per fit
AMPLITUDE_FLOOR = 1e-4        # modes weaker than this times the strongest are dropped (a 16-bit ADC's resolution)
RESIDUAL_CHUNKS = 20          # the residual's RMS is compared over this many stretches of the window
RESIDUAL_LIMIT = 3.0          # a stretch's in-band residual RMS over the median stretch's that is refused...
RESIDUAL_FRACTION = 0.01      # ... if it also exceeds this fraction of the peak acceleration


@dataclass(frozen=True, eq=False)
class Recording:
    """An accelerometer recording at the torch.

    ``t`` (m,) s, strictly increasing and uniformly sampled; ``acceleration`` (m, 3) m/s^2 along
    the sensor's x, y, z; ``source``: where it came from (a file name, or "synthetic ...").
    """
    t: np.ndarray
    acceleration: np.ndarray
    source: str

    def __post_init__(self) -> None:
        t = np.array(self.t, dtype=float)
        acc = np.array(self.acceleration, dtype=float)
        if t.ndim != 1 or acc.shape != (t.size, 3):
            raise ValueError(f"{self.source}: t has shape {t.shape} and acceleration {acc.shape}; "
                             "(m,) and (m, 3) expected")
        t.setflags(write=False)
        acc.setflags(write=False)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "acceleration", acc)

    @property
    def rate_hz(self) -> float:
        """The sampling rate, 1 / median step (Hz)."""
        return 1.0 / float(np.median(np.diff(self.t)))


@dataclass(frozen=True)
class IdentifiedMode:
    """One identified mode.

    ``frequency_hz``: undamped natural frequency (Hz); ``damping_ratio``: fraction of critical;
    ``amplitude`` (m/s^2): initial envelope of the fitted damped sinusoid at the start of the free
    decay, norm over the three axes; ``direction``: unit vector of the mode's acceleration at the
    torch (sensor axes), sign fixed so that its largest component is positive.
    """
    frequency_hz: float
    damping_ratio: float
    amplitude: float
    direction: tuple[float, float, float]


# ------------------------------------------------------------------------------------------ CSV

def _refuse(source: str, what: str) -> ValueError:
    return ValueError(f"{source}: {what}")


def _read_text(path: Path) -> str:
    """The file's text; refused if missing, not a file, or not text."""
    if not path.exists():
        raise _refuse(str(path), "no such file; a CSV with the header t,ax,ay,az expected")
    if not path.is_file():
        raise _refuse(str(path), "is not a file; a CSV with the header t,ax,ay,az expected")
    raw = path.read_bytes()
    try:
        if b"\x00" in raw:
            raise UnicodeDecodeError("utf-8", raw, raw.index(b"\x00"), raw.index(b"\x00") + 1, "NUL byte")
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise _refuse(str(path), f"binary content at byte {err.start}; a text CSV with the header "
                      "t,ax,ay,az expected") from None


def _column_order(source: str, header: list[str]) -> list[int]:
    """Index of t, ax, ay, az in the header; refused unless it names each exactly once."""
    names = [h.strip() for h in header]
    if sorted(names) != sorted(COLUMNS):
        raise _refuse(source, f"header {','.join(names)!r}; the columns t,ax,ay,az (any order, "
                      "each once, nothing else) expected")
    return [names.index(c) for c in COLUMNS]


def _parse_cells(source: str, rows: list[list[str]], line_numbers: list[int], order: list[int]) -> np.ndarray:
    """The (m, 4) values of the data rows in the order t, ax, ay, az; refused at the first cell
    that is not a finite number."""
    cells = np.array(rows, dtype=object)[:, order].astype(str)
    values = np.full(cells.shape, np.nan)
    bad = None
    try:
        values = np.char.strip(cells).astype(float)
    except ValueError:
        for (i, j), cell in np.ndenumerate(cells):
            try:
                float(cell)
            except ValueError:
                bad = (i, j)
                break
    if bad is not None:
        i, j = bad
        raise _refuse(source, f"row {line_numbers[i]}, column {COLUMNS[j]}: {cells[i, j].strip()!r} "
                      "is not a number; a decimal number expected")
    finite = np.isfinite(values)
    if not finite.all():
        i, j = np.argwhere(~finite)[0]
        raise _refuse(source, f"row {line_numbers[i]}, column {COLUMNS[j]}: {cells[i, j].strip()!r} "
                      "is not finite; a finite number expected")
    return values


def _check_sampling(source: str, t: np.ndarray, rows: list[int] | None = None) -> None:
    """Refuse fewer than MIN_SAMPLES samples, times not strictly increasing, or a sampling that
    is not uniform within UNIFORM_TOLERANCE.  ``rows``: the file row of each sample, if any."""
    where = (lambda i: f"row {rows[i]}, column t: ") if rows is not None else (lambda i: f"t[{i}]: ")
    if t.size < MIN_SAMPLES:
        raise _refuse(source, f"{t.size} samples; at least {MIN_SAMPLES} expected")
    dt = np.diff(t)
    if (dt <= 0).any():
        i = int(np.argmax(dt <= 0)) + 1
        raise _refuse(source, f"{where(i)}{float(t[i])!r} s is not after the previous time "
                      f"{float(t[i - 1])!r} s; strictly increasing times expected")
    step = np.median(dt)
    spread = np.abs(dt - step) / step
    if spread.max() > UNIFORM_TOLERANCE:
        i = int(np.argmax(spread)) + 1
        raise _refuse(source, f"{where(i)}step {dt[i - 1]:.6g} s differs from the median step "
                      f"{step:.6g} s by {100 * spread[i - 1]:.3g} %; uniform sampling within "
                      f"{100 * UNIFORM_TOLERANCE:g} % expected")


def read_recording(path: str | Path) -> Recording:
    """Read a CSV with the header ``t,ax,ay,az`` (any order; s and m/s^2), one sample per row.

    Rows are numbered as in a spreadsheet (the header is row 1); blank rows are skipped.  Refuses,
    with a ``ValueError`` of one line naming the file, the row and column and the value: a missing
    or binary file, a header other than the four columns, a row of another length, a cell that is
    not a finite number, fewer than MIN_SAMPLES samples, times not strictly increasing, a
    sampling not uniform within UNIFORM_TOLERANCE.
    """
    path = Path(path)
    source = str(path)
    reader = csv.reader(io.StringIO(_read_text(path)))
    rows, numbers, header = [], [], None
    try:
        for row in reader:
            if not any(cell.strip() for cell in row):
                continue
            if header is None:
                header = row
                order = _column_order(source, header)
                continue
            if len(row) != len(COLUMNS):
                raise _refuse(source, f"row {reader.line_num}: {len(row)} cells {','.join(row)!r}; "
                              f"{len(COLUMNS)} expected (t,ax,ay,az)")
            rows.append(row)
            numbers.append(reader.line_num)
    except csv.Error as err:
        raise _refuse(source, f"row {reader.line_num}: not CSV ({err}); a CSV with the header "
                      "t,ax,ay,az expected") from None
    if header is None:
        raise _refuse(source, "empty; a CSV with the header t,ax,ay,az expected")
    if len(rows) < MIN_SAMPLES:
        raise _refuse(source, f"{len(rows)} samples; at least {MIN_SAMPLES} expected")
    values = _parse_cells(source, rows, numbers, order)
    _check_sampling(source, values[:, 0], numbers)
    return Recording(values[:, 0], values[:, 1:], source)


def write_recording(rec: Recording, path: str | Path) -> Path:
    """Write ``rec`` as a CSV ``t,ax,ay,az`` (s, m/s^2; shortest round-trip decimals, so
    :func:`read_recording` gives back the same numbers), atomically.  Returns the path."""
    data = np.column_stack([rec.t, rec.acceleration]).tolist()
    lines = [",".join(COLUMNS)] + [",".join(map(repr, row)) for row in data]
    return write_atomic(path, "\n".join(lines) + "\n")


# ------------------------------------------------------------------------------------ synthetic

def synthetic_recording(modes: list[tuple[float, float, float, np.ndarray]], duration: float,
                        rate_hz: float, noise: float, seed: int, tap_time: float = 0.5) -> Recording:
    """A tap test's recording: zero before ``tap_time`` (s), then the sum over ``modes`` of
    ``amplitude * direction * exp(-zeta omega_n tau) sin(omega_d tau)`` (tau = t - tap_time, the
    acceleration of an ideal impulse), plus white Gaussian noise of standard deviation ``noise``
    (m/s^2) on every axis.

    ``modes``: (frequency_hz (undamped, Hz), damping_ratio, amplitude (m/s^2, the envelope at the
    tap, norm over the axes), direction (3,), normalised here).  ``duration`` s and ``rate_hz``
    Hz give ``round(duration * rate_hz)`` samples at ``t = i / rate_hz``; ``seed`` seeds the noise.
    """
    if not (duration > 0 and rate_hz > 0 and noise >= 0):
        raise ValueError(f"duration = {duration} s, rate_hz = {rate_hz} Hz, noise = {noise} m/s^2; "
                         "duration > 0, rate_hz > 0 and noise >= 0 expected")
    if not 0 <= tap_time < duration:
        raise ValueError(f"tap_time = {tap_time} s; within [0, duration = {duration}) expected")
    t = np.arange(int(round(duration * rate_hz))) / rate_hz
    tau = t - tap_time
    on = tau >= 0
    acc = np.zeros((t.size, 3))
    for i, (f, zeta, amplitude, direction) in enumerate(modes):
        d = np.asarray(direction, dtype=float)
        if not (0 < f < rate_hz / 2 and 0 <= zeta < 1 and amplitude >= 0 and d.shape == (3,)
                and np.linalg.norm(d) > 0):
            raise ValueError(f"modes[{i}] = ({f}, {zeta}, {amplitude}, {direction}); 0 < frequency < "
                             f"{rate_hz / 2:g} Hz (Nyquist), 0 <= damping < 1, amplitude >= 0 and a "
                             "non-zero direction of 3 components expected")
        wn = 2 * np.pi * f
        wave = np.exp(-zeta * wn * tau[on]) * np.sin(wn * np.sqrt(1 - zeta ** 2) * tau[on])
        acc[on] += amplitude * wave[:, None] * (d / np.linalg.norm(d))
    acc += np.random.default_rng(seed).normal(0.0, noise, acc.shape)
    return Recording(t, acc, f"synthetic ({len(modes)} modes, seed {seed})")


# ------------------------------------------------------------------------------------------ PSD

def _as_arrays(rec_or_t: Recording | np.ndarray, acc: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(rec_or_t, Recording):
        return rec_or_t.t, rec_or_t.acceleration
    if acc is None:
        raise ValueError("welch_psd: acc (m, 3) is needed with a time array; or pass a Recording")
    rec = Recording(rec_or_t, acc, "welch_psd")
    return rec.t, rec.acceleration


def welch_psd(rec_or_t: Recording | np.ndarray, acc: np.ndarray | None = None,
              nperseg: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Welch PSD (Hann window, half overlap, mean removed per segment) summed over the three axes.

    ``rec_or_t``: a Recording, or t (m,) s with ``acc`` (m, 3) m/s^2.  ``nperseg`` defaults to
    the largest power of two not above m / 2.  Returns f (k,) Hz and psd (k,) (m/s^2)^2/Hz.
    """
    t, a = _as_arrays(rec_or_t, acc)
    if nperseg is None:
        nperseg = 2 ** int(np.floor(np.log2(max(t.size // 2, 8))))
    fs = 1.0 / float(np.median(np.diff(t)))
    f, p = signal.welch(a, fs=fs, window="hann", nperseg=min(nperseg, t.size), axis=0,
                        detrend="constant", scaling="density")
    return f, p.sum(axis=1)


# ------------------------------------------------------------------------------- identification

def free_decay_start(t: np.ndarray, acc: np.ndarray, guard: float = CONTACT_GUARD) -> float:
    """The start of the free decay (s): the first sample ``guard`` s or more after the tap's onset,
    the first sample where ``|a - median(a)|`` (norm over the three axes) reaches half its
    largest value.  t (m,) s, acc (m, 3) m/s^2."""
    t = np.asarray(t, dtype=float)
    a = np.asarray(acc, dtype=float)
    size = np.linalg.norm(a - np.median(a, axis=0), axis=1)
    onset = t[np.argmax(size >= 0.5 * size.max())]
    return float(t[min(int(np.searchsorted(t, onset + guard - 1e-6 * (t[1] - t[0]))), t.size - 1)])


@dataclass(frozen=True)
class _Peak:
    frequency: float      # Hz
    lower: float          # Hz, the half-prominence width widened by two PSD bins
    upper: float
    damping: float        # from the half-prominence width, a starting value only


def _spectral_peaks(t: np.ndarray, acc: np.ndarray, band: tuple[float, float] | None,
                    min_prominence: float, count: int) -> tuple[list[_Peak], tuple[float, float]]:
    """The ``count`` most prominent PSD peaks of the free decay in band, and the band used."""
    fs = 1.0 / float(np.median(np.diff(t)))
    nperseg = 2 ** int(np.floor(np.log2(max(t.size // 2, 8))))
    f, psd = welch_psd(t, acc, nperseg=nperseg)
    df = fs / nperseg
    lo, hi = (4 * df, 0.8 * fs / 2) if band is None else band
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
    peaks = [_Peak(frequency=float(f[inside[i]]), lower=float(base + (left[k] - 2) * df),
                   upper=float(base + (right[k] + 2) * df),
                   damping=float(np.clip(width[k] * df / (2 * f[inside[i]]), 0.002, 0.1)))
             for k, i in enumerate(idx)]
    return peaks, (lo, hi)


def _esprit_poles(x: np.ndarray, dt: float, order: int) -> np.ndarray:
    """Continuous-time poles s (1/s, complex, Im s > 0) of the signal x (n, 3) sampled every dt s
    by ESPRIT: the three axes' Hankel matrices stacked, the ``order``-dimensional signal subspace,
    its shift invariance solved by least squares."""
    n = x.shape[0]
    rows = min(n // 3, ESPRIT_ROWS)
    if rows <= order + 1:
        return np.zeros(0, complex)
    windows = np.concatenate([np.lib.stride_tricks.sliding_window_view(x[:, c], rows) for c in range(3)])
    _, vectors = np.linalg.eigh(windows.T @ windows)
    u = vectors[:, ::-1][:, :order]
    shift = np.linalg.lstsq(u[:-1], u[1:], rcond=None)[0]
    z = np.linalg.eigvals(shift)
    z = z[(np.abs(z) > 0) & (z.imag > 0)]
    return np.log(z) / dt


def _basis(tau: np.ndarray, sigma: np.ndarray, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """exp(-sigma tau) cos(omega tau) and ... sin(...), each (n, K)."""
    e = np.exp(-np.outer(tau, sigma))
    return e * np.cos(np.outer(tau, omega)), e * np.sin(np.outer(tau, omega))


def _linear_fit(tau: np.ndarray, y: np.ndarray, sigma: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """B (K, 3), C (K, 3) and o (3,) of the least-squares fit with the poles fixed, as the
    (2K + 1, 3) array [B; C; o]."""
    ec, es = _basis(tau, sigma, omega)
    design = np.column_stack([ec, es, np.ones_like(tau)])
    return np.linalg.lstsq(design, y, rcond=None)[0]


def _pack(sigma: np.ndarray, omega: np.ndarray, lin: np.ndarray) -> np.ndarray:
    k = sigma.size
    return np.concatenate([sigma, omega, lin[:k].ravel(), lin[k:2 * k].ravel(), lin[2 * k]])


def _unpack(p: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    return p[:k], p[k:2 * k], p[2 * k:5 * k].reshape(k, 3), p[5 * k:8 * k].reshape(k, 3), p[8 * k:]


def _residual(p: np.ndarray, tau: np.ndarray, y: np.ndarray, k: int) -> np.ndarray:
    """Model minus data (3n,), axis by axis."""
    sigma, omega, b, c, o = _unpack(p, k)
    ec, es = _basis(tau, sigma, omega)
    return (ec @ b + es @ c + o - y).T.ravel()


def _jacobian(p: np.ndarray, tau: np.ndarray, y: np.ndarray, k: int) -> np.ndarray:
    """d residual / d p (3n, 8K + 3)."""
    sigma, omega, b, c, _ = _unpack(p, k)
    n = tau.size
    ec, es = _basis(tau, sigma, omega)
    t3 = tau[None, :, None]
    d_sigma = -t3 * (ec[None] * b.T[:, None, :] + es[None] * c.T[:, None, :])       # (3, n, K)
    d_omega = t3 * (-es[None] * b.T[:, None, :] + ec[None] * c.T[:, None, :])
    eye = np.eye(3)[:, None, None, :]                                                # (3, 1, 1, 3)
    d_b = (ec[None, :, :, None] * eye).reshape(3, n, 3 * k)
    d_c = (es[None, :, :, None] * eye).reshape(3, n, 3 * k)
    d_o = np.broadcast_to(np.eye(3)[:, None, :], (3, n, 3))
    return np.concatenate([d_sigma, d_omega, d_b, d_c, d_o], axis=2).reshape(3 * n, 8 * k + 3)


@dataclass(frozen=True)
class _Fit:
    sigma: np.ndarray        # (K,) 1/s
    omega: np.ndarray        # (K,) rad/s, damped
    b: np.ndarray            # (K, 3) m/s^2
    c: np.ndarray            # (K, 3)
    offset: np.ndarray       # (3,) m/s^2
    frequency_se: np.ndarray   # (K,) Hz, standard error of the natural frequency
    amplitude_se: np.ndarray   # (K,) m/s^2

    @property
    def frequency(self) -> np.ndarray:
        return np.hypot(self.sigma, self.omega) / (2 * np.pi)

    @property
    def damping(self) -> np.ndarray:
        return self.sigma / np.hypot(self.sigma, self.omega)

    @property
    def amplitude(self) -> np.ndarray:
        return np.sqrt((self.b ** 2 + self.c ** 2).sum(axis=1))

    def model(self, tau: np.ndarray) -> np.ndarray:
        """The fitted acceleration (n, 3) m/s^2 at tau (n,) s after the start of the decay."""
        ec, es = _basis(tau, self.sigma, self.omega)
        return ec @ self.b + es @ self.c + self.offset


def _fit(tau: np.ndarray, y: np.ndarray, sigma: np.ndarray, omega: np.ndarray) -> _Fit:
    """The nonlinear least-squares fit from the poles (sigma, omega) (K,); refused if it does not
    converge."""
    k = sigma.size
    p0 = _pack(sigma, omega, _linear_fit(tau, y, sigma, omega))
    res = least_squares(_residual, p0, jac=_jacobian, args=(tau, y, k), method="lm",
                        x_scale="jac", max_nfev=MAX_EVALUATIONS)
    if res.status <= 0 or not np.isfinite(res.x).all():
        start = ", ".join(f"{f:.4g}" for f in np.hypot(sigma, omega) / (2 * np.pi))
        raise ValueError(f"the least-squares fit of {k} modes from {start} Hz did not converge "
                         f"({res.message}); a recording of a free decay, or a narrower band or fewer "
                         "max_modes, expected")
    s, w, b, c, o = _unpack(res.x, k)
    jac = res.jac
    scale = np.linalg.norm(jac, axis=0)
    scale[scale == 0] = 1.0
    js = jac / scale
    dof = max(jac.shape[0] - jac.shape[1], 1)
    cov = np.linalg.pinv(js.T @ js) / np.outer(scale, scale) * (2 * res.cost / dof)
    wn = np.hypot(s, w)
    f_se, a_se = np.empty(k), np.empty(k)
    amp = np.sqrt((b ** 2 + c ** 2).sum(axis=1))
    for i in range(k):
        pole = [i, k + i]
        g = np.array([s[i], w[i]]) / (wn[i] * 2 * np.pi)
        f_se[i] = np.sqrt(max(g @ cov[np.ix_(pole, pole)] @ g, 0.0))
        lin = [2 * k + 3 * i + j for j in range(3)] + [5 * k + 3 * i + j for j in range(3)]
        ga = np.concatenate([b[i], c[i]]) / max(amp[i], np.finfo(float).tiny)
        a_se[i] = np.sqrt(max(ga @ cov[np.ix_(lin, lin)] @ ga, 0.0))
    return _Fit(s, w, b, c, o, f_se, a_se)


def _worst(fit: _Fit, band: tuple[float, float]) -> int | None:
    """The mode to drop (see the module docstring, step 3), or None if every mode stands."""
    f, zeta, amp = fit.frequency, fit.damping, fit.amplitude
    bad = ((zeta <= 0) | (zeta >= MAX_DAMPING) | (f < band[0]) | (f > band[1])
           | (amp < AMPLITUDE_FLOOR * amp.max()))
    if bad.any():
        return int(np.flatnonzero(bad)[np.argmin(amp[bad])])
    snr = amp / np.maximum(fit.amplitude_se, np.finfo(float).tiny)
    if snr.min() < SIGNIFICANCE:
        return int(np.argmin(snr))
    if f.size > 1:
        i, j = np.triu_indices(f.size, 1)
        z = np.abs(f[i] - f[j]) / np.maximum(np.hypot(fit.frequency_se[i], fit.frequency_se[j]),
                                             np.finfo(float).tiny)
        if z.min() < SIGNIFICANCE:
            m = np.argmin(z)
            return int(i[m] if amp[i[m]] < amp[j[m]] else j[m])
    return None


def _band_limited(x: np.ndarray, fs: float, low: float, top: float, decimate: bool = True,
                  order: int = 4, first: int = 0) -> tuple[np.ndarray, int]:
    """x (n, 3) band-passed to [low, top] Hz (Butterworth of ``order``, zero phase), from sample
    ``first`` on, and with ``decimate`` decimated to about 4 top and cut to ESPRIT_SAMPLES;
    returns the signal (mean removed) and the decimation factor."""
    top = min(top, 0.45 * fs)
    sos = signal.butter(order, [low, top], btype="bandpass", fs=fs, output="sos") if low > 0 else \
        signal.butter(order, top, btype="lowpass", fs=fs, output="sos")
    x = signal.sosfiltfilt(sos, x, axis=0)[first:]
    q = max(1, int(fs // (4 * top))) if decimate else 1
    if decimate:
        x = x[::q][:ESPRIT_SAMPLES]
    return x - x.mean(axis=0), q


def _to_rates(fn: np.ndarray, zeta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(sigma 1/s, omega rad/s damped) of natural frequencies fn (Hz) and damping ratios."""
    wn = 2 * np.pi * np.asarray(fn, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    return zeta * wn, wn * np.sqrt(1 - zeta ** 2)


def _admissible(poles: np.ndarray, low: float, high: float) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequency (Hz) and damping of the poles (1/s) that are decaying modes with
    zeta < MAX_DAMPING in [low, high] Hz."""
    fn, zeta = np.abs(poles) / (2 * np.pi), -poles.real / np.abs(poles)
    keep = (zeta > 0) & (zeta < MAX_DAMPING) & (fn >= low) & (fn <= high)
    return fn[keep], zeta[keep]


def _linear_snr(tau: np.ndarray, y: np.ndarray, sigma: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Amplitude over its standard error (K,) of each mode in the linear fit of y (n, 3) with the
    poles fixed (white noise of a variance per axis)."""
    ec, es = _basis(tau, sigma, omega)
    design = np.column_stack([ec, es, np.ones_like(tau)])
    coef = np.linalg.lstsq(design, y, rcond=None)[0]
    var = ((y - design @ coef) ** 2).sum(axis=0) / max(tau.size - design.shape[1], 1)    # (3,)
    g = np.linalg.pinv(design.T @ design)
    k = sigma.size
    pair = np.stack([np.arange(k), k + np.arange(k)], axis=1)                          # (K, 2)
    bc = coef[pair]                                                                    # (K, 2, 3)
    amp = np.sqrt((bc ** 2).sum(axis=(1, 2)))
    gk = g[pair[:, :, None], pair[:, None, :]]                                         # (K, 2, 2)
    amp_var = np.einsum("kic,kij,kjc,c->k", bc, gk, bc, var) / np.maximum(amp, np.finfo(float).tiny) ** 2
    return amp / np.sqrt(np.maximum(amp_var, np.finfo(float).tiny))


def _candidates(t: np.ndarray, acc: np.ndarray, peaks: list[_Peak], band: tuple[float, float],
                max_modes: int, tau: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Starting poles (sigma (K,) 1/s, omega (K,) rad/s) for the first fit (module docstring,
    step 2): ESPRIT's poles under the PSD peaks, and the peaks with none."""
    fs = 1.0 / float(np.median(np.diff(t)))
    top = min(max(p.upper for p in peaks) * ESPRIT_REACH, band[1])
    x, q = _band_limited(acc, fs, 0.5 * band[0], top, first=t.size - tau.size)
    poles = _esprit_poles(x, q / fs, 2 * (max(len(peaks), max_modes) + 2))
    fn, zeta = _admissible(poles, band[0], band[1])
    under = np.array([[p.lower <= fi <= p.upper for p in peaks] for fi in fn], bool).reshape(fn.size, -1)
    fn, zeta = fn[under.any(axis=1)], zeta[under.any(axis=1)]
    seeded = [p for p in peaks if not ((p.lower <= fn) & (fn <= p.upper)).any()]
    sigma, omega = _to_rates(np.concatenate([fn, [p.frequency for p in seeded]]),
                             np.concatenate([zeta, [p.damping for p in seeded]]))
    snr = _linear_snr(tau, y, sigma, omega)
    best = np.argsort(snr)[::-1][:max_modes + 2]
    best = best[(snr[best] >= SIGNIFICANCE) | (best == best[0])]
    return sigma[best], omega[best]


def _residual_pole(tau: np.ndarray, residual: np.ndarray,
                   band: tuple[float, float]) -> tuple[float, float] | None:
    """The most significant further pole (sigma 1/s, omega rad/s) in the residual (n, 3) of a
    fit, by ESPRIT over the band; None if none reaches SIGNIFICANCE in a linear fit."""
    fs = 1.0 / float(tau[1] - tau[0])
    x, q = _band_limited(residual, fs, 0.5 * band[0], band[1])
    fn, zeta = _admissible(_esprit_poles(x, q / fs, 2 * RESIDUAL_POLES), band[0], band[1])
    if fn.size == 0:
        return None
    sigma, omega = _to_rates(fn, zeta)
    snr = _linear_snr(tau, residual, sigma, omega)
    best = int(np.argmax(snr))
    return (float(sigma[best]), float(omega[best])) if snr[best] >= SIGNIFICANCE else None


def _fit_and_prune(tau: np.ndarray, y: np.ndarray, sigma: np.ndarray, omega: np.ndarray,
                   band: tuple[float, float]) -> _Fit:
    """Fit, drop the worst mode (module docstring, step 3) and refit until every mode stands;
    ValueError if none does."""
    while True:
        fit = _fit(tau, y, sigma, omega)
        drop = _worst(fit, band)
        if drop is None:
            return fit
        if fit.sigma.size == 1:
            raise ValueError(f"no mode resolved in the band ({band[0]:.4g}, {band[1]:.4g}) Hz: the last one "
                             f"({fit.frequency[0]:.4g} Hz, damping {fit.damping[0]:.3g}, amplitude "
                             f"{fit.amplitude[0]:.3g} +- {fit.amplitude_se[0]:.2g} m/s^2) is not a "
                             "significant decaying mode; a recording of a free decay expected")
        sigma, omega = np.delete(fit.sigma, drop), np.delete(fit.omega, drop)


def _check_residual(tau: np.ndarray, y: np.ndarray, fit: _Fit, band: tuple[float, float], t0: float,
                    given_band: bool) -> None:
    """Refuse a fit whose residual is not stationary: the RMS (norm over the axes) of one of
    RESIDUAL_CHUNKS stretches of the window above RESIDUAL_LIMIT times the median stretch's and
    RESIDUAL_FRACTION times the peak acceleration.  That is a window that is not a free decay (a
    motion, a second tap) or more modes than were fitted.  With a ``given_band`` the residual is
    band-passed first (the modes outside the band are not fitted) and its first two periods of
    the band's low edge, the filter's settling on the window's abrupt start, are left out."""
    fs = 1.0 / float(tau[1] - tau[0])
    x = y - fit.model(tau)
    skip = 0
    if given_band:
        x, _ = _band_limited(x, fs, band[0], band[1], decimate=False, order=8)
        skip = min(int(np.ceil(2 * fs / band[0])), x.shape[0] // 2)
    x = x[skip:]
    n = max(x.shape[0] // RESIDUAL_CHUNKS, 2)
    m = x.shape[0] // n
    rms = np.sqrt((x[:m * n].reshape(m, n, 3) ** 2).sum(axis=2).mean(axis=1))
    worst = int(np.argmax(rms))
    peak = float(np.linalg.norm(y - fit.offset, axis=1).max())
    if rms[worst] > RESIDUAL_LIMIT * np.median(rms) and rms[worst] > RESIDUAL_FRACTION * peak:
        k = fit.sigma.size
        when = t0 + (skip + worst * n) / fs, t0 + (skip + (worst + 1) * n) / fs
        raise ValueError(f"the fit of {k} mode{'s' if k != 1 else ''} leaves a residual of {rms[worst]:.3g} "
                         f"m/s^2 RMS at t = {when[0]:.3f}-{when[1]:.3f} s, {rms[worst] / np.median(rms):.3g} "
                         f"times the median ({100 * rms[worst] / peak:.2g} % of the peak): the window from "
                         f"t0 = {t0:.3f} s is not a free decay of modes in ({band[0]:.4g}, {band[1]:.4g}) Hz; "
                         "a start after the tap or the motion (start=), a band without the motion's "
                         "content, or a larger max_modes expected")


def _direction(b: np.ndarray, c: np.ndarray) -> tuple[float, float, float]:
    """Unit vector of a mode's per-axis amplitudes [b c] (3, 2): the principal left singular
    vector, its largest component positive."""
    u = np.linalg.svd(np.column_stack([b, c]))[0][:, 0]
    u = u * np.sign(u[np.argmax(np.abs(u))])
    return tuple(float(v) for v in u)


def identify_modes(t: np.ndarray, acc: np.ndarray, max_modes: int = 4,
                   band: tuple[float, float] | None = None, min_prominence: float = 1e-3,
                   start: float | None = None) -> list[IdentifiedMode]:
    """The dominant modes of a tap test's recording, strongest (largest amplitude) first.

    t (m,) s uniformly sampled, acc (m, 3) m/s^2.  ``max_modes``: at most this many are returned.
    ``band`` (Hz): where modes are sought, default ``(4 df, 0.8 f_Nyquist)`` (module docstring).
    ``min_prominence``: a PSD peak's least prominence, as a fraction of the largest PSD value in
    band.  ``start`` (s): the start of the free decay, default :func:`free_decay_start`.  The
    method, the window and what is dropped are in the module docstring.  BLAS runs
    single-threaded here (as in weld_robot.evaluation.path_tables): its tall least-squares and
    Hankel products ran 5-40 times slower with OpenBLAS's threads on a shared 2-core machine.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _identify(t, acc, max_modes, band, min_prominence, start)


def _identify(t: np.ndarray, acc: np.ndarray, max_modes: int, band: tuple[float, float] | None,
              min_prominence: float, start: float | None) -> list[IdentifiedMode]:
    """identify_modes without the thread limit."""
    rec = Recording(t, acc, "identify_modes")
    t, acc = rec.t, rec.acceleration
    _check_sampling("identify_modes", t)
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
    peaks, band = _spectral_peaks(t[i0:], y, band, min_prominence, max_modes + 2)
    fit = _fit_and_prune(tau, y, *_candidates(t, acc, peaks, band, max_modes, tau, y), band)
    while fit.sigma.size < 2 * max_modes + 2:
        pole = _residual_pole(tau, y - fit.model(tau), band)
        if pole is None:
            break
        trial = _fit_and_prune(tau, y, np.append(fit.sigma, pole[0]), np.append(fit.omega, pole[1]), band)
        if trial.sigma.size <= fit.sigma.size:
            break
        fit = trial
    _check_residual(tau, y, fit, band, float(t[i0]), given_band)
    order = np.argsort(fit.amplitude)[::-1][:max_modes]
    return [IdentifiedMode(float(fit.frequency[i]), float(fit.damping[i]), float(fit.amplitude[i]),
                           _direction(fit.b[i], fit.c[i])) for i in order]

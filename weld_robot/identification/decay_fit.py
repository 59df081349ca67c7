"""The decay fit: exponentially damped sinusoids fitted jointly to the three axes of a free decay.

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
does not bias the fit; it only costs time.  :class:`DecayFit` holds the result, with each mode's
natural frequency, damping ratio and amplitude (weld_robot.identification.modes defines them) and
the standard errors of frequency and amplitude (step 3).

How the fit is started, what is dropped, what is refused
-------------------------------------------------------
Step 1, the peaks of the PSD, is weld_robot.identification.spectrum's.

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
   residual).  Steps 2-4 are :func:`fit_decay`.
5. Check (:func:`check_residual`): the residual must be stationary noise: a stretch of the window
   (one of ``RESIDUAL_CHUNKS``) with an RMS above ``RESIDUAL_LIMIT`` times the median stretch's
   and above ``RESIDUAL_FRACTION`` of the peak acceleration is refused (``ValueError``): the
   window holds a motion or a second tap, or more modes than were fitted.  With a ``band`` given,
   the residual is band-passed first (8th-order Butterworth, zero phase; the out-of-band modes are
   not fitted) and its first two periods of the band's low edge, the filter's settling on the
   window's abrupt start, are left out.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import signal
from scipy.optimize import least_squares

from weld_robot.identification.spectrum import Peak

MAX_DAMPING = 0.2             # a fitted "mode" with more damping is not a structural mode
SIGNIFICANCE = 5.0            # standard errors a mode's amplitude and separation must exceed
ESPRIT_REACH = 1.5            # ESPRIT seeks poles up to this times the highest PSD peak's upper edge
RESIDUAL_POLES = 4            # poles ESPRIT seeks in a fit's residual
ESPRIT_SAMPLES = 2048         # at most this many (decimated) samples of the decay go to ESPRIT
ESPRIT_ROWS = 256             # at most this many rows of its Hankel matrices
MAX_EVALUATIONS = 400         # of the least-squares fit, per fit
AMPLITUDE_FLOOR = 1e-4        # modes weaker than this times the strongest are dropped (a 16-bit ADC's resolution)
RESIDUAL_CHUNKS = 20          # the residual's RMS is compared over this many stretches of the window
RESIDUAL_LIMIT = 3.0          # a stretch's in-band residual RMS over the median stretch's that is refused...
RESIDUAL_FRACTION = 0.01      # ... if it also exceeds this fraction of the peak acceleration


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
class DecayFit:
    """A fit of K damped sinusoids: the poles, the per-axis amplitudes, the offset, and the standard
    errors of each mode's natural frequency and amplitude."""
    sigma: np.ndarray        # (K,) 1/s
    omega: np.ndarray        # (K,) rad/s, damped
    b: np.ndarray            # (K, 3) m/s^2
    c: np.ndarray            # (K, 3)
    offset: np.ndarray       # (3,) m/s^2
    frequency_se: np.ndarray   # (K,) Hz, standard error of the natural frequency
    amplitude_se: np.ndarray   # (K,) m/s^2
    damping_se: np.ndarray = None   # (K,) -, standard error of the damping ratio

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


def _fit(tau: np.ndarray, y: np.ndarray, sigma: np.ndarray, omega: np.ndarray) -> DecayFit:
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
    f_se, a_se, z_se = np.empty(k), np.empty(k), np.empty(k)
    amp = np.sqrt((b ** 2 + c ** 2).sum(axis=1))
    for i in range(k):
        pole = [i, k + i]
        g = np.array([s[i], w[i]]) / (wn[i] * 2 * np.pi)
        f_se[i] = np.sqrt(max(g @ cov[np.ix_(pole, pole)] @ g, 0.0))
        gz = np.array([w[i] ** 2, -s[i] * w[i]]) / wn[i] ** 3           # d zeta / d (sigma, omega)
        z_se[i] = np.sqrt(max(gz @ cov[np.ix_(pole, pole)] @ gz, 0.0))
        lin = [2 * k + 3 * i + j for j in range(3)] + [5 * k + 3 * i + j for j in range(3)]
        ga = np.concatenate([b[i], c[i]]) / max(amp[i], np.finfo(float).tiny)
        a_se[i] = np.sqrt(max(ga @ cov[np.ix_(lin, lin)] @ ga, 0.0))
    return DecayFit(s, w, b, c, o, f_se, a_se, z_se)


def _worst(fit: DecayFit, band: tuple[float, float]) -> int | None:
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


def _why(fit: DecayFit, i: int, band: tuple[float, float]) -> str | None:
    """Why mode i is dropped, when the noise is the reason (else None: not a decaying mode in band)."""
    f, zeta, amp = fit.frequency, fit.damping, fit.amplitude
    if zeta[i] <= 0 or zeta[i] >= MAX_DAMPING or not band[0] <= f[i] <= band[1] or amp[i] < AMPLITUDE_FLOOR * amp.max():
        return None
    snr = amp[i] / max(fit.amplitude_se[i], np.finfo(float).tiny)
    if snr < SIGNIFICANCE:
        return f"its amplitude is {snr:.2g} standard errors, below {SIGNIFICANCE:g}"
    return f"it is not resolved from another mode within {SIGNIFICANCE:g} standard errors of frequency"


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


def _candidates(t: np.ndarray, acc: np.ndarray, peaks: list[Peak], band: tuple[float, float],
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
                   band: tuple[float, float], notes: list | None = None) -> DecayFit:
    """Fit, drop the worst mode (module docstring, step 3) and refit until every mode stands;
    ValueError if none does.  ``notes`` collects (frequency Hz, why) of each mode dropped for
    being below the noise (insignificant, or not resolved from another)."""
    while True:
        fit = _fit(tau, y, sigma, omega)
        drop = _worst(fit, band)
        if drop is None:
            return fit
        why = _why(fit, drop, band)
        if notes is not None and why:
            notes.append((float(fit.frequency[drop]), why))
        if fit.sigma.size == 1:
            raise ValueError(f"no mode resolved in the band ({band[0]:.4g}, {band[1]:.4g}) Hz: the last one "
                             f"({fit.frequency[0]:.4g} Hz, damping {fit.damping[0]:.3g}, amplitude "
                             f"{fit.amplitude[0]:.3g} +- {fit.amplitude_se[0]:.2g} m/s^2) is not a "
                             "significant decaying mode; a recording of a free decay expected")
        sigma, omega = np.delete(fit.sigma, drop), np.delete(fit.omega, drop)


def check_residual(tau: np.ndarray, y: np.ndarray, fit: DecayFit, band: tuple[float, float], t0: float,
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


def fit_decay(t: np.ndarray, acc: np.ndarray, peaks: list[Peak], band: tuple[float, float],
              max_modes: int, tau: np.ndarray, y: np.ndarray, notes: list | None = None) -> DecayFit:
    """Steps 2-4 (module docstring): the fit from the starting poles under the PSD ``peaks``,
    pruned, then grown by the residual's most significant pole while the mode count grows, up to
    ``2 max_modes + 2`` modes.  t (m,) s and acc (m, 3) m/s^2: the whole recording; tau (n,) s
    and y (n, 3) m/s^2: its free decay."""
    fit = _fit_and_prune(tau, y, *_candidates(t, acc, peaks, band, max_modes, tau, y), band, notes)
    while fit.sigma.size < 2 * max_modes + 2:
        pole = _residual_pole(tau, y - fit.model(tau), band)
        if pole is None:
            break
        trial = _fit_and_prune(tau, y, np.append(fit.sigma, pole[0]), np.append(fit.omega, pole[1]), band)
        if trial.sigma.size <= fit.sigma.size:
            break
        fit = trial
    return fit

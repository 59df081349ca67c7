"""What the weld sees of the torch's vibration (beyond the paper's Eq 57), plain numpy.

Definitions (translations only, mm; d(t) is the Euclidean norm of a 3-vector):

* **Oscillatory deviation** o(t) = eps(t) - eps_qs(t): the motion-induced elastic displacement of
  the torch minus its quasi-static part (the static response to the motion's inertial load at
  that instant).  It is what rings on after a jerk step, not what follows the acceleration.
* **Cruise vibration**: over the constant-speed phase [t0, t1] of the law (where the weld is
  laid at its nominal speed), ``cruise_vibration_rms_mm`` = sqrt(1/(t1 - t0) int |o|^2 dt) and
  ``cruise_vibration_peak_mm`` = max |o|.  For a law without a constant-speed phase (a quintic,
  a dual-S that never reaches v_max) the window is the middle third of the motion
  [T/3, 2T/3], and ``cruise_window`` says so.
* **Residual** (after the stop, t >= T): RMS and peak of |eps| (the load is zero then, so
  eps = o): ``residual_rms_mm``, ``residual_peak_mm``.
* **Settling time** ``settling_time_s``: from the stop T to the last instant at which |eps|
  exceeds the tolerance (default 1 µm), linearly interpolated between samples; 0 if it never
  does after T; None when it still exceeds it at the end of the simulated hold
  (``settled_within_hold`` False).

The RMS integrals: with the fast diagram's ``ringing`` integrals (int |o|^2 dt over the weld
window and over the hold, integrated exactly over its pieces by
:meth:`weld_robot.along_path.stepping.FlexTables.advance`), those, so that the RMS does not
depend on how often the record is sampled (the trapezoid of a ringing of a few hertz sampled every
80 ms misses the cruise's RMS badly: docs/results.md); without (the reference diagram's records),
trapezoidal over the record's samples.  Peaks and the settling time always come from the samples.
"""
from __future__ import annotations

import numpy as np

from weld_robot.trajectory.profile import weld_window

SETTLING_TOLERANCE_MM = 1e-3        # 1 µm


def window_rms_peak(t: np.ndarray, d: np.ndarray, t0: float, t1: float) -> tuple[float, float]:
    """RMS (trapezoidal, over [t0, t1]) and peak of d (m,) sampled at t (m,), the window's ends
    interpolated; (nan, nan) for an empty window."""
    if not t1 > t0:
        return float("nan"), float("nan")
    inside = (t > t0) & (t < t1)
    tw = np.r_[t0, t[inside], t1]
    dw = np.r_[np.interp(t0, t, d), d[inside], np.interp(t1, t, d)]
    return float(np.sqrt(np.trapezoid(dw**2, tw) / (t1 - t0))), float(dw.max())


def exact_rms(integral: float, t0: float, t1: float) -> float:
    """mm: the RMS over [t0, t1] s of a signal whose square integrates to ``integral`` m^2 s."""
    return float(np.sqrt(max(integral, 0.0) / (t1 - t0)) * 1e3) if t1 > t0 else float("nan")


def cruise_window(cruise: tuple[float, float] | None, duration: float) -> dict:
    """The cruise metrics' window: the law's constant-speed phase, else the middle third
    (:func:`weld_robot.trajectory.profile.weld_window`)."""
    t0, t1 = weld_window(cruise, duration)
    phase = cruise is not None and cruise[1] > cruise[0]
    return {"start_s": t0, "end_s": t1, "definition": "the constant-speed phase" if phase else
            "the middle third of the motion (the law has no constant-speed phase)"}


def settling_time(t: np.ndarray, d: np.ndarray, stop: float, tol: float = SETTLING_TOLERANCE_MM) -> float | None:
    """Time from ``stop`` until d (m,) at t (m,) stays within ``tol`` to the end of the samples
    (see the module docstring); None if the last sample still exceeds it."""
    after = t >= stop
    ta, da = t[after], d[after]
    if len(ta) == 0 or da[-1] > tol:
        return None
    over = np.flatnonzero(da > tol)
    if over.size == 0:
        return 0.0
    k = over[-1]                                   # da[k] > tol >= da[k + 1]
    w = (da[k] - tol) / (da[k] - da[k + 1])
    return float(ta[k] + w * (ta[k + 1] - ta[k]) - stop)


def weld_quality(t: np.ndarray, eps_mm: np.ndarray, eps_qs_mm: np.ndarray, duration: float,
                 cruise: tuple[float, float] | None, tol: float = SETTLING_TOLERANCE_MM,
                 end: float | None = None, ringing: tuple[float, float] | None = None) -> dict:
    """The metrics of the module docstring from the torch's motion-induced displacement eps
    (m, 3) mm and its quasi-static part (m, 3) mm at t (m,) s; ``cruise`` the law's
    constant-speed phase (or None); ``end`` the end of the hold (default the last sample);
    ``ringing`` the exact integrals of |o|^2 (m^2 s) over the weld window and the hold, or None."""
    o = np.linalg.norm(eps_mm - eps_qs_mm, axis=1)
    win = cruise_window(cruise, duration)
    rms, peak = window_rms_peak(t, o, win["start_s"], win["end_s"])
    if ringing is not None:
        rms = exact_rms(ringing[0], win["start_s"], win["end_s"])
    out = {"cruise_vibration_rms_mm": rms, "cruise_vibration_peak_mm": peak, "cruise_window": win}
    hold = t >= duration - 1e-9
    end = float(t[-1]) if end is None else min(float(end), float(t[-1]))
    if np.count_nonzero(hold) >= 2 and end > duration + 1e-9:      # a simulated hold after the stop
        d = np.linalg.norm(eps_mm, axis=1)
        rms_r, peak_r = window_rms_peak(t, d, duration, end)
        if ringing is not None:
            rms_r = exact_rms(ringing[1], duration, end)
        within = t <= end + 1e-9
        settle = settling_time(t[within], d[within], duration, tol)
        out |= {"residual_rms_mm": rms_r, "residual_peak_mm": peak_r, "settling_time_s": settle,
                "settled_within_hold": settle is not None, "settling_tolerance_mm": tol,
                "hold_s": end - duration}
    return out

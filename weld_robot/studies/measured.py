"""A measured torch path (a laser tracker's, a camera's) against the seam and the plan's timing.

The file (CSV, a header line, one sample a row): ``t`` s on the measuring device's own clock,
``x, y, z`` m, the torch's position in the robot's base frame (the scenario's world frame), and
optionally ``qw, qx, qy, qz``, its attitude as a unit quaternion in that frame; other columns are
ignored, rows in increasing time, at least :data:`MIN_ROWS`.

* **Cross-track error**: each measured point's distance vector to the nearest point of the seam
  (independent of timing), its components smoothed along time by a penalised smoother
  (Whittaker-Henderson, the discrete smoothing spline) whose weight minimises Mallows' C_p for
  the noise level estimated from the samples' differences (:func:`noise_level`), so that the
  maximum is the torch's and not the measurement noise's; its maximum and RMS over the weld
  (the plan's weld window on the device's clock), the raw maximum and the noise's RMS beside them.
* **Clock offset and along-track lag**: the nearest points' arc lengths s_m(t) against the plan's
  s(t): the offset dt and a constant along-track offset c that minimise the squared difference of
  s(t - dt) and s_m(t) + c over the motion (:func:`clock_offset`: scans at 10 ms and 1 ms, then a
  bounded refinement), then the lag s(t - dt) - s_m(t) (mm; > 0: the torch behind the plan,
  smoothed as the cross-track error is) over the weld: its mean (the constant c) and its largest,
  and the mean as a time (over the plan's speed).  A lag that is a constant delay cannot be told
  from a clock offset: the offset takes it, and the lag is what the torch does beyond it (a
  constant distance behind, behind while it speeds up, ahead while it slows down).
* With an attitude: the rotation from the seam's attitude at the nearest point to the torch's (mrad).
"""
from __future__ import annotations

import dataclasses as dc
import math
from pathlib import Path

import numpy as np
from scipy import sparse
from scipy.interpolate import interp1d
from scipy.optimize import minimize_scalar
from scipy.linalg import solveh_banded
from scipy.spatial import cKDTree

MIN_ROWS = 10
FAR_MM = 50.0                # a torch further from the seam (median over the weld) is not on this plan's seam
FULL_COVER = 0.9             # a measurement covering less of the weld window is warned about
SEAM_POINTS = 20001          # the seam's polyline for the nearest-point search (refined on its segment)
FORMAT = ("t s (device clock); x, y, z m (robot base frame); optional qw, qx, qy, qz (unit quaternion); "
          "a header line, one sample a row, times increasing")


@dc.dataclass(frozen=True)
class MeasuredPath:
    """t (m,) s, p (m, 3) m, quat (m, 4) (w, x, y, z) or None; ``source`` the file."""
    t: np.ndarray
    p: np.ndarray
    quat: np.ndarray | None
    source: str = ""


def read_measured(path: str | Path) -> MeasuredPath:
    """A measured torch path from its CSV (the module docstring's format).

    Raises:
        ValueError: one line naming the file, the row or column and what is wrong.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"--measured {path}: no such file")
    lines = [ln for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
    if not lines:
        raise ValueError(f"{path}: empty; expected {FORMAT}")
    header = [h.strip() for h in lines[0].split(",")]
    missing = [c for c in ("t", "x", "y", "z") if c not in header]
    if missing:
        raise ValueError(f"{path}: no column {missing[0]!r} in its header {lines[0]!r}; expected {FORMAT}")
    quat_cols = [c for c in ("qw", "qx", "qy", "qz") if c in header]
    if quat_cols and len(quat_cols) != 4:
        raise ValueError(f"{path}: an attitude needs all of qw, qx, qy, qz; the header has {', '.join(quat_cols)}")
    cols = [header.index(c) for c in ("t", "x", "y", "z", *quat_cols)]
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        try:
            rows.append([float(cells[c]) for c in cols])
        except (ValueError, IndexError):
            bad = next(c for c in cols if c >= len(cells) or not is_number(cells[c]))
            shown = repr(cells[bad]) if bad < len(cells) else "missing"
            raise ValueError(f"{path}: row {k}, column {header[bad]}: {shown} is not a number") from None
        if not all(math.isfinite(v) for v in rows[-1]):
            raise ValueError(f"{path}: row {k} has a value that is not finite")
    if len(rows) < MIN_ROWS:
        raise ValueError(f"{path}: {len(rows)} samples; at least {MIN_ROWS} needed")
    a = np.array(rows)
    bad = np.flatnonzero(np.diff(a[:, 0]) <= 0)
    if bad.size:
        raise ValueError(f"{path}: row {bad[0] + 3}: t = {a[bad[0] + 1, 0]:g} s is not after the row before it "
                         f"({a[bad[0], 0]:g} s): times must increase")
    quat = None
    if quat_cols:
        quat = a[:, 4:8]
        norm = np.linalg.norm(quat, axis=1)
        k = int(np.argmax(np.abs(norm - 1)))
        if abs(norm[k] - 1) > 1e-3:
            raise ValueError(f"{path}: row {k + 2}: the quaternion's norm is {norm[k]:.6g}, not 1")
        quat = quat / norm[:, None]
    return MeasuredPath(a[:, 0], a[:, 1:4], quat, str(path))


def is_number(text: str) -> bool:
    """Whether a CSV cell holds a number."""
    try:
        float(text)
        return True
    except ValueError:
        return False


def nearest_on_seam(seam, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For points p (m, 3): the arc length s* (m,) of the nearest seam point and the cross-track
    vector p - seam(s*) (m, 3) (a polyline of :data:`SEAM_POINTS` points, each nearest point
    refined on its two segments)."""
    s_grid = np.linspace(0.0, seam.length, SEAM_POINTS)
    pts = seam.position(s_grid)
    _, k = cKDTree(pts).query(p)
    best_s, best_d = np.empty(len(p)), np.full(len(p), np.inf)
    for lo in (np.maximum(k - 1, 0), k):                       # the segments either side
        hi = np.minimum(lo + 1, SEAM_POINTS - 1)
        a, b = pts[lo], pts[hi]
        ab = b - a
        w = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0, 1)
        s = s_grid[lo] + w * (s_grid[hi] - s_grid[lo])
        d = np.linalg.norm(p - (a + w[:, None] * ab), axis=1)
        better = d < best_d
        best_s[better], best_d[better] = s[better], d[better]
    return best_s, p - seam.position(best_s)


def clock_offset(t_m: np.ndarray, s_m: np.ndarray, t_plan: np.ndarray, s_plan: np.ndarray) -> float:
    """dt s (measured clock minus the plan's) minimising sum (s_plan(t - dt) - s_m(t) - c)^2 over
    the measured samples while the torch moves (s strictly inside the seam), c the best constant
    along-track offset for that dt (the residual's mean: the cost is its variance).  A constant
    along-track offset of the torch (the sag's component along the seam, a tool offset) and a
    clock offset look alike at constant speed and differently where the speed changes: fitting
    both keeps the first out of the second."""
    plan = interp1d(t_plan, s_plan, bounds_error=False, fill_value=(s_plan[0], s_plan[-1]))
    L = s_plan[-1]
    moving = (s_m > 0.01 * L) & (s_m < 0.99 * L)
    if np.count_nonzero(moving) < 3:
        raise ValueError("the measured torch hardly moves along the seam: no clock offset can be estimated")
    tm, sm = t_m[moving], s_m[moving]
    cost = lambda dt: float(np.var(plan(tm - dt) - sm))
    lo, hi = t_m[0] - t_plan[-1], t_m[-1] - t_plan[0]
    for step in (10e-3, 1e-3):                                # a scan, then a finer one about its best
        grid = np.arange(lo, hi + step, step)
        k = int(np.argmin([cost(dt) for dt in grid]))
        lo, hi = grid[max(k - 2, 0)], grid[min(k + 2, len(grid) - 1)]
    return float(minimize_scalar(cost, bounds=(lo, hi), method="bounded", options={"xatol": 1e-6}).x)


def noise_level(y: np.ndarray) -> float:
    """The RMS of white noise on a densely sampled smooth signal y (m,): the RMS of its second
    differences over sqrt(6) (the signal's own second differences are far smaller between
    samples this close)."""
    return float(np.sqrt(np.mean(np.diff(y, 2) ** 2) / 6.0)) if len(y) > 2 else 0.0


def whittaker(y: np.ndarray, lam: float) -> np.ndarray:
    """The Whittaker-Henderson smoother: f minimising |y - f|^2 + lam |D2 f|^2 (D2 the second
    differences; the discrete penalised spline of evenly spaced samples), a banded solve."""
    n = len(y)
    D = sparse.diags([1.0, -2.0, 1.0], [0, 1, 2], shape=(n - 2, n))
    P = (D.T @ D).tocsr()
    ab = np.zeros((3, n))                                   # the upper bands, as solveh_banded takes them
    ab[0, 2:], ab[1, 1:], ab[2] = lam * P.diagonal(2), lam * P.diagonal(1), 1.0 + lam * P.diagonal(0)
    return solveh_banded(ab, y)


LOG_WEIGHTS = np.arange(-2.0, 12.01, 0.25)   # the smoother's weights tried (1e12: about 1e3 samples wide)


def _smooth_column(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """y smoothed (:func:`whittaker`) with the weight that minimises Mallows' C_p, |y - f|^2 +
    2 sigma^2 tr(H) (an unbiased estimate of the error against the noise-free signal, sigma the
    :func:`noise_level`; tr(H) = sum 1 / (1 + lam mu_k) with mu_k = (2 - 2 cos(pi k / n))^2 the
    second-difference penalty's eigenvalues)."""
    n = len(y)
    sigma = noise_level(y)
    if sigma <= 0 or n < 5:
        return y.copy()
    mu = (2.0 - 2.0 * np.cos(np.pi * np.arange(n) / n)) ** 2
    best = None
    for L in LOG_WEIGHTS:
        f = whittaker(y, 10.0 ** L)
        cp = float(np.sum((y - f) ** 2) + 2 * sigma ** 2 * np.sum(1.0 / (1.0 + 10.0 ** L * mu)))
        if best is None or cp < best[0]:
            best = (cp, f)
    return best[1]


def _smoothed(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Each column of x (m, k) smoothed along t (:func:`_smooth_column`)."""
    x = np.asarray(x, float).reshape(len(t), -1)
    return np.column_stack([_smooth_column(t, x[:, j]) for j in range(x.shape[1])])


def compare_measured(seam, measured: MeasuredPath, t_plan: np.ndarray, s_plan: np.ndarray,
                     weld_window: tuple[float, float]) -> dict:
    """The measured path's errors (the module docstring) against the seam (a pose path) and the
    plan's samples' arc length s_plan (k,) at times t_plan (k,) s; and ``series`` for the figure."""
    s_m, cross = nearest_on_seam(seam, measured.p)
    far = float(np.median(np.linalg.norm(cross, axis=1)) * 1e3)
    if far > FAR_MM:
        raise ValueError(f"{measured.source}: the measured torch is {far:.4g} mm from the seam (the median over the "
                         f"measurement), more than {FAR_MM:g} mm: not this plan's seam, not the robot's base frame, "
                         "or x, y, z not in m")
    dt = clock_offset(measured.t, s_m, t_plan, s_plan)
    t0, t1 = weld_window[0] + dt, weld_window[1] + dt
    w = (measured.t >= t0) & (measured.t <= t1)
    if np.count_nonzero(w) < 5:
        raise ValueError(f"the measurement has {np.count_nonzero(w)} samples in the weld window "
                         f"[{t0:.4g}, {t1:.4g}] s of its clock: it does not cover the weld")
    covered = (min(measured.t[-1], t1) - max(measured.t[0], t0)) / (t1 - t0) if t1 > t0 else 1.0
    smooth = _smoothed(measured.t, cross)
    mag, raw = np.linalg.norm(smooth, axis=1), np.linalg.norm(cross, axis=1)
    plan_s = np.interp(measured.t - dt, t_plan, s_plan)
    lag = _smoothed(measured.t, plan_s - s_m)[:, 0]
    speed = np.gradient(np.interp(measured.t - dt, t_plan, s_plan), measured.t)
    L = s_plan[-1]
    wl = w & (s_m > 0.01 * L) & (s_m < 0.99 * L)          # the lag where the nearest point is inside the seam
    wl = wl if np.count_nonzero(wl) >= 5 else w
    out = {"measured": measured.source, "samples": len(measured.t), "format": FORMAT,
           "clock_offset_s": dt,
           "cross_track": {"max_mm": float(mag[w].max() * 1e3), "rms_mm": float(np.sqrt(np.mean(mag[w] ** 2)) * 1e3),
                           "raw_max_mm": float(raw[w].max() * 1e3),
                           "noise_rms_mm": float(np.sqrt(np.mean(np.sum((cross - smooth)[w] ** 2, axis=1))) * 1e3)},
           "along_track": {"lag_max_mm": float(np.abs(lag[wl]).max() * 1e3), "lag_mean_mm": float(lag[wl].mean() * 1e3),
                           "lag_rms_mm": float(np.sqrt(np.mean(lag[wl] ** 2)) * 1e3),
                           "lag_mean_s": float(lag[wl].mean() / max(float(speed[wl].mean()), 1e-12))},
           "weld_window_device_clock_s": [t0, t1], "weld_window_covered": float(covered)}
    if covered < FULL_COVER:
        out["warnings"] = [f"the measurement covers {covered:.0%} of the weld window: the errors are over that part"]
    if measured.quat is not None:
        from pydrake.common.eigen_geometry import Quaternion
        from weld_robot.robot.kinematics import rotation_error
        rot = np.array([np.linalg.norm(rotation_error(Quaternion(qk).rotation(), seam.rotation(float(sk))))
                        for qk, sk in zip(measured.quat[w], s_m[w])])
        out["orientation"] = {"max_mrad": float(rot.max() * 1e3), "rms_mrad": float(np.sqrt(np.mean(rot ** 2)) * 1e3)}
    out["definitions"] = {
        "cross_track": "the distance from each measured point to the nearest seam point, its components smoothed "
                       "along time (a penalised smoother, its weight by Mallows' C_p); max and RMS over the weld, "
                       "raw_max unsmoothed, noise_rms what the smoothing removed (across the seam: two components, "
                       "so sqrt 2 times a noise of the same RMS on each axis)",
        "weld_window_covered": "the fraction of the weld window (on the device's clock) the measurement spans",
        "clock_offset_s": "the device's clock minus the plan's, minimising the squared difference of the nearest "
                          "seam points' arc length and the plan's",
        "along_track": "the plan's arc length at the offset-corrected time minus the nearest seam point's (> 0: the "
                       "torch behind the plan), mm, over the weld where the nearest point is inside the seam; "
                       "lag_mean_s the mean over the plan's speed"}
    out["series"] = {"t": measured.t - dt, "s": s_m, "cross_track": smooth, "lag": lag}
    return out

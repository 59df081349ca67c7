"""The torch path error: how far the torch is from the seam while it welds.

Definitions (all from a candidate's record, world frame):

* e(t) (6,) = [e_p (m); e_r (rad)], the torch's pose minus the seam's at the same arc length
  s(t): the elastic displacement of the torch (``torch_total``: the static gravity sag of the pose
  plus the motion-induced part) minus the correction c(s) the plan commanded (zero without
  compensation, :mod:`weld_robot.trajectory.corrected`), and minus the correction d(t) it
  commanded in proportion to the motion (``dynamic`` compensation:
  :mod:`weld_robot.along_path.feedforward`; the elastic displacement is relative to the commanded
  pose, which carries it).  e_r is the small rotation vector.
* Its parts, which sum to e: the static error (the sag minus the correction, a function of the
  path position alone), the quasi-static dynamic deflection (``torch_quasi_static``: the static
  response to the motion's inertial load now, minus d(t)) and the oscillation (the motion-induced part minus
  the quasi-static one: what rings).
* The weld: the law's constant-speed phase, or the whole motion [0, T] when it has none.
* ``path_error_max_mm``: max over the weld of |e_p| (Euclidean norm) in mm;
  ``path_error_rms_mm``: sqrt of the time average (trapezoid) of |e_p|^2 over the weld;
  ``path_error_end_mm``: |e_p| at the end of the motion, t = T.  The same with ``_mrad`` for |e_r|
  in mrad (position and orientation are never added).  Each part has its ``_max_mm`` and
  ``_max_mrad``.
"""
from __future__ import annotations

import numpy as np

PARTS = ("static", "quasi_static", "oscillation")


def _window(t: np.ndarray, T: float, cruise: tuple[float, float] | None) -> np.ndarray:
    t0, t1 = cruise if cruise is not None else (0.0, T)
    inside = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    if np.count_nonzero(inside) < 2:                  # a window shorter than the sampling
        inside = (t >= 0.0) & (t <= T + 1e-9)
    return inside


def path_error(t: np.ndarray, total: np.ndarray, vibration: np.ndarray, quasi: np.ndarray,
               correction: np.ndarray, T: float, cruise: tuple[float, float] | None,
               dynamic: np.ndarray | None = None) -> dict:
    """The path error metrics (see the module docstring) of a record: times t (m,) s, the torch's
    total elastic displacement, its motion-induced part and that part's quasi-static share (each
    (m, 6) [m; rad]), the commanded correction at each sample (m, 6), the duration T (s), the
    constant-speed phase (None: none) and the commanded correction that follows the motion (m, 6)
    (None: none)."""
    dyn = 0.0 if dynamic is None else dynamic
    e = total - correction - dyn
    w = _window(t, T, cruise)
    tw = t[w]
    # the error and its parts over the weld, (4, mw, 2, 3): position and orientation, norms in one go
    stack = np.stack([e[w], (total - vibration - correction)[w], (quasi - dyn)[w],
                      (vibration - quasi)[w]]).reshape(4, len(tw), 2, 3)
    norms = np.sqrt((stack * stack).sum(axis=3)) * 1e3                   # (4, mw, 2) mm, mrad
    peaks = norms.max(axis=1)                                           # (4, 2)
    span = tw[-1] - tw[0]
    rms = (np.sqrt(np.trapezoid(norms[0] ** 2, tw, axis=0) / span) if span > 0 else peaks[0])
    end = np.array([np.interp(T, t, e[:, k]) for k in range(6)]).reshape(2, 3)
    out = {}
    for j, unit in enumerate(("mm", "mrad")):
        out[f"path_error_max_{unit}"] = float(peaks[0, j])
        out[f"path_error_rms_{unit}"] = float(rms[j])
        out[f"path_error_end_{unit}"] = float(np.linalg.norm(end[j]) * 1e3)
        for i, name in enumerate(PARTS, start=1):
            out[f"path_error_{name}_max_{unit}"] = float(peaks[i, j])
    return out

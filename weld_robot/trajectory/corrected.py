"""A seam's pose path with a correction subtracted: what is commanded so that a torch that
deflects by the correction lands on the seam (deflection compensation).

The correction c(s) (6,) = [dx, dy, dz (m); rx, ry, rz (rad)] is the torch's predicted elastic
displacement in world coordinates at arc length s, tabulated on a grid and interpolated by a
cubic spline (so that its first two derivatives exist for the path's twist and acceleration).
The commanded pose is p(s) - c_p(s) and exp(-[c_r(s)]x) R(s).  Its twist and acceleration take
the rotation correction to first order (w = w_seam - c_r' sdot): the corrections are millimetres
and milliradians, so the neglected terms are of order |c_r| |c_r'| ~ 1e-6 of the path's own.
The parameter s stays the seam's arc length: a law timed on the seam times the corrected path
point for point.
"""
from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from scipy.interpolate import CubicSpline

from weld_robot.trajectory.path import PosePath


def small_rotation(r: np.ndarray) -> np.ndarray:
    """exp([r]x) (..., 3, 3) of rotation vectors r (..., 3) rad (Rodrigues)."""
    r = np.asarray(r, float)
    th = np.linalg.norm(r, axis=-1)[..., None, None]
    k = np.where(th[..., 0] > 0, r / np.where(th[..., 0] > 0, th[..., 0], 1.0), 0.0)
    K = np.zeros(r.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -k[..., 2], k[..., 1], -k[..., 0]
    K = K - np.swapaxes(K, -1, -2)
    return np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * (K @ K)


class CorrectedPath:
    """``path`` with the correction (k, 6) tabulated at arc lengths ``s`` (k,) subtracted (see the
    module docstring); the same interface as :class:`PosePath`."""

    def __init__(self, path: PosePath, s: np.ndarray, correction: np.ndarray) -> None:
        s, correction = np.asarray(s, float), np.asarray(correction, float)
        if s.ndim != 1 or correction.shape != (len(s), 6) or not np.all(np.diff(s) > 0):
            raise ValueError(f"a correction needs increasing s (k,) and values (k, 6); got {s.shape} and "
                             f"{correction.shape}")
        if not np.all(np.isfinite(correction)):
            raise ValueError("the correction has non-finite values")
        self.seam = path
        self.length = path.length
        self.weave = path.weave
        self.s_table, self.table = s, correction
        self._spline = CubicSpline(s, correction, axis=0, bc_type="natural")

    def correction(self, s) -> np.ndarray:
        """c(s) (..., 6) [m; rad] at arc lengths s (...,)."""
        return self._spline(np.clip(np.asarray(s, float), 0.0, self.length))

    def rotation(self, s) -> np.ndarray:
        return small_rotation(-self.correction(s)[..., 3:]) @ self.seam.rotation(s)

    def position(self, s) -> np.ndarray:
        return self.seam.position(s) - self.correction(s)[..., :3]

    def pose(self, s: float) -> RigidTransform:
        return RigidTransform(RotationMatrix(self.rotation(float(s))), self.position(np.array(float(s))))

    def evaluate(self, s, sd, sdd) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """As :meth:`PosePath.evaluate`, for the corrected pose."""
        s, sd, sdd = (np.asarray(a, float) for a in (s, sd, sdd))
        p, R, V, A = self.seam.evaluate(s, sd, sdd)
        sc = np.clip(s, 0.0, self.length)
        c, c1, c2 = self._spline(sc), self._spline(sc, 1), self._spline(sc, 2)
        sd_, sdd_ = sd[..., None], sdd[..., None]
        dV = np.concatenate([c1[..., 3:], c1[..., :3]], axis=-1) * sd_
        dA = (np.concatenate([c1[..., 3:], c1[..., :3]], axis=-1) * sdd_
              + np.concatenate([c2[..., 3:], c2[..., :3]], axis=-1) * (sd * sd)[..., None])
        return p - c[..., :3], small_rotation(-c[..., 3:]) @ R, V - dV, A - dA

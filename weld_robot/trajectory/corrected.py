"""A seam's pose path with a correction subtracted: what is commanded so that a torch that
deflects by the correction lands on the seam (deflection compensation).

The correction c(s) (6,) = [dx, dy, dz (m); rx, ry, rz (rad)] is the torch's predicted elastic
displacement in world coordinates at arc length s, tabulated on a grid and interpolated by a
cubic spline (so that its first two derivatives exist for the path's twist and acceleration).
The commanded pose is p(s) - c_p(s) and exp(-[c_r(s)]x) R(s).  Its angular velocity is
J_l(r) r' + E w_seam (E = exp([r]x), r = -c_r, J_l the left Jacobian of SO(3), taken to second
order, I + [r]x / 2 + [r]x^2 / 6) and its angular acceleration the time derivative of that
(:func:`rotated_twist`): the seam's own rotation turned by E counts (|r| |w_seam| is as large as
r' where the seam turns, and leaving it out makes the tabulated joint rates disagree with the
joint angles), and what is neglected, J_l's terms of third order in r, is of order |c_r|^3 of
the correction's rate (1e-8 at 2 mrad).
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


def rotated_twist(V: np.ndarray, A: np.ndarray, r: np.ndarray, rd: np.ndarray, rdd: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """The angular velocity and acceleration (..., 3) of exp([r]x) R(t), from R's own in the
    twist V and its derivative A (..., 6) ([w; v]) and the small rotation r, its first and second
    time derivatives (..., 3) rad, rad/s, rad/s^2 (see the module docstring)."""
    E = small_rotation(r)
    Ew = (E @ V[..., :3, None])[..., 0]
    x = lambda a, b: np.cross(a, b)
    wE = rd + x(r, rd) / 2 + x(r, x(r, rd)) / 6          # J_l(r) r', J_l = I + [r]/2 + [r]^2/6 + O(r^3)
    w = wE + Ew
    dwE = rdd + x(r, rdd) / 2 + (x(r, x(r, rdd)) + x(rd, x(r, rd))) / 6      # its time derivative
    alpha = dwE + (E @ A[..., :3, None])[..., 0] + x(wE, Ew)
    return w, alpha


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
        cd, cdd = c1 * sd_, c1 * sdd_ + c2 * (sd * sd)[..., None]          # time derivatives of c
        w, alpha = rotated_twist(V, A, -c[..., 3:], -cd[..., 3:], -cdd[..., 3:])
        return (p - c[..., :3], small_rotation(-c[..., 3:]) @ R, np.concatenate([w, V[..., 3:] - cd[..., :3]], axis=-1),
                np.concatenate([alpha, A[..., 3:] - cdd[..., :3]], axis=-1))


def motion_inputs(sd, sdd, sddd, sdddd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """u = [sddot, sdot^2, sdot] and its first two time derivatives (..., 3) each, from the law's
    speed, acceleration, jerk and snap (arrays of one shape)."""
    sd, sdd, sddd, sdddd = np.broadcast_arrays(*(np.asarray(a, float) for a in (sd, sdd, sddd, sdddd)))
    u = np.stack([sdd, sd * sd, sd], axis=-1)
    u1 = np.stack([sddd, 2 * sd * sdd, sdd], axis=-1)
    u2 = np.stack([sdddd, 2 * sdd * sdd + 2 * sd * sddd, sddd], axis=-1)
    return u, u1, u2


def proportional_motion(spline: CubicSpline, s, sd, sdd, sddd, sdddd) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """X(s) u and its first two time derivatives (..., a) each, for a table X(s) (a, 3) per unit
    u = [sddot, sdot^2, sdot] given as a cubic spline in s, along a law's s, speed, acceleration,
    jerk and snap (s within the spline's range)."""
    u, u1, u2 = motion_inputs(sd, sdd, sddd, sdddd)
    s, sd, sdd = np.asarray(s, float), u[..., 2], u[..., 0]
    X, X1, X2 = spline(s), spline(s, 1), spline(s, 2)
    mv = lambda A, x: np.einsum("...ij,...j->...i", A, x)
    c = mv(X, u)
    c1 = mv(X, u1) + sd[..., None] * mv(X1, u)
    c2 = mv(X, u2) + 2 * sd[..., None] * mv(X1, u1) + (sd * sd)[..., None] * mv(X2, u) + sdd[..., None] * mv(X1, u)
    return c, c1, c2


class FeedforwardPath:
    """A commanded pose path that also subtracts a correction proportional to the motion:
    C(s) u, u = [sddot, sdot^2, sdot], C (k, 6, 3) tabulated at arc lengths ``s`` (cubic spline),
    on top of ``base`` (a :class:`PosePath` or :class:`CorrectedPath`): the pose of the joints
    q(s) + D(s) u (:mod:`weld_robot.along_path.feedforward`, C = -J D to first order).

    Its twist and acceleration need the law's jerk and snap (``evaluate``'s ``sddd``, ``sdddd``);
    the acceleration leaves out the impulses where the jerk jumps (the twist steps there)."""

    def __init__(self, base, s: np.ndarray, per_input: np.ndarray) -> None:
        s, per_input = np.asarray(s, float), np.asarray(per_input, float)
        if per_input.shape != (len(s), 6, 3) or not np.all(np.isfinite(per_input)):
            raise ValueError(f"a feed-forward correction needs finite values (k, 6, 3) on k = {len(s)} points; "
                             f"got {per_input.shape}")
        self.base, self.seam = base, getattr(base, "seam", base)
        self.length, self.weave = base.length, base.weave
        self.s_table, self.table = s, per_input
        self._spline = CubicSpline(s, per_input, axis=0, bc_type="natural")

    def correction(self, s) -> np.ndarray:
        """The base's correction c(s) (..., 6) (zero without one): the part that depends on s alone."""
        s = np.asarray(s, float)
        return self.base.correction(s) if hasattr(self.base, "correction") else np.zeros(s.shape + (6,))

    def dynamic_correction(self, s, sd, sdd) -> np.ndarray:
        """C(s) u (..., 6) [m; rad] at path states."""
        u, _, _ = motion_inputs(sd, sdd, 0.0, 0.0)
        return np.einsum("...ij,...j->...i", self._spline(np.clip(np.asarray(s, float), 0.0, self.length)), u)

    def pose(self, s: float) -> RigidTransform:
        """The base's pose at s (at rest the motion's correction is zero)."""
        return self.base.pose(s)

    def position(self, s) -> np.ndarray:
        """The base's position (..., 3) m at s: the part that depends on s alone."""
        return self.base.position(s)

    def rotation(self, s) -> np.ndarray:
        """The base's attitude (..., 3, 3) at s."""
        return self.base.rotation(s)

    def evaluate(self, s, sd, sdd, sddd=0.0, sdddd=0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """As :meth:`PosePath.evaluate`, with the law's jerk ``sddd`` (m/s^3) and snap ``sdddd``
        (m/s^4, without the impulses at jerk switches) for the twist and acceleration."""
        s, sd, sdd = (np.asarray(a, float) for a in (s, sd, sdd))
        p, R, V, A = self.base.evaluate(s, sd, sdd)
        c, c1, c2 = proportional_motion(self._spline, np.clip(s, 0.0, self.length), sd, sdd, sddd, sdddd)
        w, alpha = rotated_twist(V, A, -c[..., 3:], -c1[..., 3:], -c2[..., 3:])
        return (p - c[..., :3], small_rotation(-c[..., 3:]) @ R, np.concatenate([w, V[..., 3:] - c1[..., :3]], axis=-1),
                np.concatenate([alpha, A[..., 3:] - c2[..., :3]], axis=-1))

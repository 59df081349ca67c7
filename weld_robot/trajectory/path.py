"""Spatial circular-arc pose path with synchronised position and attitude (paper Sec 4.1, Eq 41-49).

How the arc is chosen (the paper's R = 0.6 m and centre P_c need not fit our reconstructed arm):
the arc lies in the plane through the two torch positions and the hint point P_c; of the two circles
of radius R through both positions in that plane, the one whose centre lies on P_c's side of the
chord; of its two arcs, the shorter.  No arc exists when the chord exceeds 2R, or when P_c lies on
the line through the two positions (no plane): both are refused with ``ValueError``.

One path parameter drives both motions (Eq 49): with s the arc length (m) and lambda = s / L,
the position turns by lambda * Theta about the circle's axis and the attitude is
R(lambda) = R_0 Rot(k, lambda * phi), (k, phi) the axis-angle of R_0^T R_1 (Eq 43-44).
Twists and accelerations are in Drake's order [angular; translational], world frame.
"""
from __future__ import annotations

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix


def _skew(k: np.ndarray) -> np.ndarray:
    return np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])


class ArcPath:
    """Circular arc of radius ``radius`` (m) from pose ``X_start`` to ``X_end``; see module doc.

    Attributes:
        length: arc length L (m).  centre: circle centre (3,).  angle: arc angle Theta (rad).
        rotation_axis_W, rotation_angle: axis (world) and angle (rad) of the attitude change.
    """

    def __init__(self, X_start: RigidTransform, X_end: RigidTransform, radius: float,
                 centre_hint: np.ndarray) -> None:
        if not (np.isfinite(radius) and radius > 0):
            raise ValueError(f"arc radius {radius} m must be finite and > 0")
        p0, p1 = X_start.translation(), X_end.translation()
        hint = np.asarray(centre_hint, float)
        chord_vec = p1 - p0
        chord = float(np.linalg.norm(chord_vec))
        if chord < 1e-9:
            raise ValueError(f"start and end positions coincide at {np.round(p0, 4).tolist()} m")
        if chord > 2 * radius:
            raise ValueError(f"no arc of radius {radius} m joins points {chord:.4f} m apart "
                             f"(the chord must be at most 2R = {2 * radius} m)")
        normal = np.cross(chord_vec, hint - p0)
        if np.linalg.norm(normal) < 1e-9 * chord * max(1.0, np.linalg.norm(hint - p0)):
            raise ValueError(f"centre hint {hint.tolist()} lies on the line through the two "
                             "positions: it does not fix the arc's plane")
        normal /= np.linalg.norm(normal)
        mid = 0.5 * (p0 + p1)
        w = np.cross(normal, chord_vec / chord)            # in-plane, normal to the chord
        if w @ (hint - mid) < 0:
            w = -w
        self.centre = mid + w * np.sqrt(radius**2 - chord**2 / 4)
        self.radius, self.chord = float(radius), chord
        self.angle = 2.0 * np.arcsin(chord / (2 * radius))
        self.length = self.radius * self.angle
        self._e1 = (p0 - self.centre) / radius
        axis = np.cross(self._e1, (p1 - self.centre) / radius)
        self._e2 = np.cross(axis / np.linalg.norm(axis), self._e1)
        R0, R1 = X_start.rotation().matrix(), X_end.rotation().matrix()
        aa = AngleAxis(R0.T @ R1)
        self._R0, self.rotation_angle = R0, float(aa.angle())
        self._k = aa.axis()                                  # in the start frame (Eq 44)
        self.rotation_axis_W = R0 @ self._k
        self.X_start, self.X_end = X_start, X_end

    def _lam(self, s):
        return np.asarray(s, float) / self.length

    def position(self, s: np.ndarray) -> np.ndarray:
        """Positions (..., 3) m at arc lengths s (...,) m."""
        phi = self._lam(s)[..., None] * self.angle
        return self.centre + self.radius * (np.cos(phi) * self._e1 + np.sin(phi) * self._e2)

    def rotation(self, s: np.ndarray) -> np.ndarray:
        """Attitudes R_WE (..., 3, 3) at arc lengths s (...,) m (Rodrigues, vectorised)."""
        th = self._lam(s)[..., None, None] * self.rotation_angle
        K = _skew(self._k)
        rel = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * (K @ K)
        return self._R0 @ rel

    def pose(self, s: float) -> RigidTransform:
        """X_WE at arc length s (m)."""
        return RigidTransform(RotationMatrix(self.rotation(float(s))), self.position(float(s)))

    def evaluate(self, s, sd, sdd) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Desired pose, twist and spatial acceleration for path states.

        Args:
            s, sd, sdd: arc length (m), its rate (m/s) and acceleration (m/s^2), shapes (...,).
        Returns:
            p (..., 3) m; R (..., 3, 3); twist (..., 6) [w rad/s; v m/s];
            accel (..., 6) [alpha rad/s^2; a m/s^2] (classical acceleration of the torch tip).
        """
        s, sd, sdd = (np.asarray(a, float) for a in (s, sd, sdd))
        phi = self._lam(s)[..., None] * self.angle
        radial = np.cos(phi) * self._e1 + np.sin(phi) * self._e2
        tangent = -np.sin(phi) * self._e1 + np.cos(phi) * self._e2
        rate = self.rotation_angle / self.length              # rad of attitude per m of path
        w = self.rotation_axis_W * (rate * sd)[..., None]
        alpha = self.rotation_axis_W * (rate * sdd)[..., None]
        v = tangent * sd[..., None]
        a = tangent * sdd[..., None] - radial * (sd**2 / self.radius)[..., None]
        return (self.centre + self.radius * radial, self.rotation(s),
                np.concatenate([w, v], axis=-1), np.concatenate([alpha, a], axis=-1))

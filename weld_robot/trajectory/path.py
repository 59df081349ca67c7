"""Pose paths for the torch: seams of lines and arcs with rounded corners and an optional weave,
with position and attitude driven by one path parameter (paper Sec 4.1, Eq 41-49).

The path parameter s is the arc length along the seam (m): the weld's length, what the timing
law moves along.  The torch position is p(s) = c(s) + w(s) n(s), c the seam's centreline, w(s) =
A sin(2 pi s / lambda) the weave (zero without one) and n(s) the unit vector across the seam,
normal to its tangent and to the torch's approach axis.  The attitude is either fixed (the start
attitude) or interpolated with one axis-angle rotation from the start attitude to the end's
(Eq 43-44, 49): R(s) = R_0 Rot(k, phi s / L).

Segments are parametrised by their own arc length and give exact derivatives up to the third:
lines and circular arcs in closed form; the corner blends (a quintic that matches position,
tangent and curvature of both neighbours, so the path is curvature-continuous there) by a
numerical arc-length reparametrisation.  Twists and accelerations are in Drake's order
[angular; translational], world frame.
"""
from __future__ import annotations

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix


def _skew(k: np.ndarray) -> np.ndarray:
    return np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


# -- segments: c(u), c', c'', c''' at their own arc length u ---------------------------------------
class Line:
    """Straight segment from a to b (m)."""

    def __init__(self, a, b) -> None:
        self.a, self.b = np.asarray(a, float), np.asarray(b, float)
        self.length = float(np.linalg.norm(self.b - self.a))
        if self.length < 1e-9:
            raise ValueError(f"a line from {self.a.round(4).tolist()} to {self.b.round(4).tolist()} m has no length")
        self.t = (self.b - self.a) / self.length
        self.kind = "line"

    def frame(self, u: float):
        z = np.zeros(3)
        return self.a + u * self.t, self.t, z, z


class Circle:
    """Circular arc: centre + radius (cos(u/R) e1 + sin(u/R) e2), u in [0, length] (m)."""

    def __init__(self, centre, e1, e2, radius: float, length: float) -> None:
        self.centre, self.e1, self.e2 = (np.asarray(x, float) for x in (centre, e1, e2))
        self.radius, self.length = float(radius), float(length)
        self.kind = "arc"

    def frame(self, u: float):
        phi = u / self.radius
        c, s = np.cos(phi), np.sin(phi)
        radial = c * self.e1 + s * self.e2
        t = -s * self.e1 + c * self.e2
        return self.centre + self.radius * radial, t, -radial / self.radius, -t / self.radius**2

    @classmethod
    def through(cls, p0, via, p1) -> "Circle":
        """The arc from p0 through via to p1.  ValueError for collinear points."""
        p0, via, p1 = (np.asarray(x, float) for x in (p0, via, p1))
        a, b = via - p0, p1 - p0
        n = np.cross(a, b)
        if np.linalg.norm(n) < 1e-9 * max(1.0, np.linalg.norm(a) * np.linalg.norm(b)):
            raise ValueError(f"the arc's points {p0.round(4).tolist()}, {via.round(4).tolist()} and "
                             f"{p1.round(4).tolist()} m lie on one line: no circle through them")
        # circumcentre of the triangle (p0, via, p1)
        centre = p0 + (np.cross(n, a) * (b @ b) + np.cross(b, n) * (a @ a)) / (2 * n @ n)
        radius = float(np.linalg.norm(p0 - centre))
        e1 = (p0 - centre) / radius
        e2 = np.cross(_unit(n), e1)                       # turning from p0 towards via
        ang = lambda p: np.arctan2((p - centre) @ e2, (p - centre) @ e1) % (2 * np.pi)
        return cls(centre, e1, e2, radius, radius * ang(p1))


class Blend:
    """A corner's rounding: the quintic B(v), v in [0, 1], that leaves one segment at P0 with its
    tangent t0 and curvature k0 and joins the next at P1 with t1 and k1; arc-length parametrised."""

    _GL = np.polynomial.legendre.leggauss(12)

    def __init__(self, P0, t0, k0, P1, t1, k1) -> None:
        P0, t0, k0, P1, t1, k1 = (np.asarray(x, float) for x in (P0, t0, k0, P1, t1, k1))
        ell = float(np.linalg.norm(P1 - P0))
        # B(0) = P0, B'(0) = ell t0, B''(0) = ell^2 k0, and likewise at v = 1
        A = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 2, 0, 0, 0],
                      [1, 1, 1, 1, 1, 1], [0, 1, 2, 3, 4, 5], [0, 0, 2, 6, 12, 20]], float)
        rhs = np.vstack([P0, ell * t0, ell**2 * k0, P1, ell * t1, ell**2 * k1])
        self.c = np.linalg.solve(A, rhs)                                   # (6, 3) ascending powers
        self.d1 = self.c[1:] * np.arange(1, 6)[:, None]
        self.d2 = self.d1[1:] * np.arange(1, 5)[:, None]
        self.d3 = self.d2[1:] * np.arange(1, 4)[:, None]
        self._v = np.linspace(0.0, 1.0, 65)
        self._s = np.r_[0.0, np.cumsum([self._arc(a, b) for a, b in zip(self._v[:-1], self._v[1:])])]
        self.length = float(self._s[-1])
        self.kind = "blend"

    @staticmethod
    def _poly(c: np.ndarray, v: float) -> np.ndarray:
        return np.polynomial.polynomial.polyval(v, c)       # c (k, 3): sum c_i v^i

    def _speed(self, v) -> np.ndarray:
        return np.linalg.norm(np.polynomial.polynomial.polyval(np.atleast_1d(v), self.d1).T, axis=-1)

    def _arc(self, a: float, b: float) -> float:
        x, w = self._GL
        return float(0.5 * (b - a) * w @ self._speed(0.5 * (b - a) * x + 0.5 * (a + b)))

    def _v_of(self, u: float) -> float:
        i = int(np.clip(np.searchsorted(self._s, u, side="right") - 1, 0, len(self._s) - 2))
        v = self._v[i] + (u - self._s[i]) / (self._s[i + 1] - self._s[i]) * (self._v[i + 1] - self._v[i])
        for _ in range(30):                                   # Newton on s(v) = u
            f = self._s[i] + self._arc(self._v[i], v) - u
            v -= f / self._speed(v)[0]
            if abs(f) < 1e-15 * max(1.0, self.length):
                break
        return v

    def frame(self, u: float):
        v = self._v_of(u)
        P, Q, R = (np.polynomial.polynomial.polyval(v, d) for d in (self.d1, self.d2, self.d3))
        sigma = np.linalg.norm(P)
        t = P / sigma
        sig_v = t @ Q
        k = (Q - t * (t @ Q)) / sigma**2
        t_v = sigma * k
        dk_v = (R - t_v * (t @ Q) - t * (t_v @ Q) - t * (t @ R)) / sigma**2 - 2 * k * sig_v / sigma
        return np.polynomial.polynomial.polyval(v, self.c), t, k, dk_v / sigma


class _Trimmed:
    """Segment ``seg`` between its own arc lengths u0 and u1."""

    def __init__(self, seg, u0: float, u1: float) -> None:
        self.seg, self.u0, self.length, self.kind = seg, u0, u1 - u0, seg.kind

    def frame(self, u: float):
        return self.seg.frame(self.u0 + u)


def round_corners(segments: list, blend: float, tol: float = 1e-6) -> list:
    """The segments with every corner (tangent turning by more than ``tol`` rad) rounded by a
    :class:`Blend` that starts and ends ``blend`` m along the two segments from the corner.

    Raises:
        ValueError: a corner with ``blend`` = 0, or a segment too short for its blends.
    """
    corners = []
    for k in range(len(segments) - 1):
        t_a = segments[k].frame(segments[k].length)[1]
        t_b = segments[k + 1].frame(0.0)[1]
        turn = float(np.arccos(np.clip(t_a @ t_b, -1.0, 1.0)))
        if turn > tol:
            if not blend > 0:
                p = segments[k].frame(segments[k].length)[0]
                raise ValueError(f"seam.blend_radius = {blend}: the corner at {p.round(4).tolist()} m "
                                 f"(segments {k + 1} and {k + 2} turn by {np.degrees(turn):.1f} deg) needs a "
                                 "blend radius > 0")
            corners.append(k)
    trims = [[0.0, s.length] for s in segments]
    for k in corners:
        trims[k][1] -= blend
        trims[k + 1][0] += blend
    for k, (u0, u1) in enumerate(trims):
        if u1 - u0 <= 1e-9:
            raise ValueError(f"seam.blend_radius = {blend} m is longer than segment {k + 1} (a {segments[k].kind} "
                             f"of {segments[k].length:.4g} m) allows: its blends would meet")
    out = []
    for k, seg in enumerate(segments):
        if k - 1 in corners:
            a, b = out[-1], _Trimmed(seg, *trims[k])
            pa, ta, ka, _ = a.frame(a.length)
            pb, tb, kb, _ = b.frame(0.0)
            out.append(Blend(pa, ta, ka, pb, tb, kb))
            out.append(b)
        else:
            out.append(_Trimmed(seg, *trims[k]) if trims[k] != [0.0, seg.length] else seg)
    return out


# -- the pose path --------------------------------------------------------------------------------
class PosePath:
    """The torch's pose along a seam (see the module docstring).

    Args:
        segments: the seam's segments in order (each starts where the last ended).
        R_start: the torch attitude at s = 0 (3, 3).
        R_end: the attitude at the end, interpolated towards (None: fixed at R_start).
        weave: (amplitude m, wavelength m) of a sine across the seam, or None.
    """

    def __init__(self, segments: list, R_start: np.ndarray, R_end: np.ndarray | None = None,
                 weave: tuple[float, float] | None = None) -> None:
        self.segments = list(segments)
        self.breaks = np.r_[0.0, np.cumsum([s.length for s in self.segments])]
        self.length = float(self.breaks[-1])
        self._R0 = np.asarray(R_start, float)
        if R_end is None:
            self.rotation_angle, self._k = 0.0, np.array([0.0, 0.0, 1.0])
        else:
            aa = AngleAxis(self._R0.T @ np.asarray(R_end, float))
            self.rotation_angle, self._k = float(aa.angle()), aa.axis()  # axis in the start frame (Eq 44)
        self.rotation_axis_W = self._R0 @ self._k
        self._omega = self.rotation_axis_W * (self.rotation_angle / self.length)   # rad per m of path
        self.weave = weave

    def _segment(self, s: float):
        i = int(np.clip(np.searchsorted(self.breaks, s, side="right") - 1, 0, len(self.segments) - 1))
        return self.segments[i], float(s - self.breaks[i])

    def rotation(self, s) -> np.ndarray:
        """Attitudes R_WE (..., 3, 3) at arc lengths s (...,) m (Rodrigues, vectorised)."""
        th = (np.asarray(s, float) / self.length)[..., None, None] * self.rotation_angle
        K = _skew(self._k)
        return self._R0 @ (np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * (K @ K))

    def _point(self, s: float):
        """Torch position and its first two derivatives along s at one s."""
        seg, u = self._segment(s)
        c, t, k, dk = seg.frame(u)
        if self.weave is None:
            return c, t, k
        A, lam = self.weave
        z = self.rotation(s)[:, 2]
        w_ = self._omega
        z1, z2 = np.cross(w_, z), np.cross(w_, np.cross(w_, z))
        m = np.cross(t, z)
        mu = np.linalg.norm(m)
        if mu < 0.1:
            raise ValueError(f"seam.weave: at s = {s:.4g} m the torch axis runs along the seam: no direction "
                             "to weave across")
        m1 = np.cross(k, z) + np.cross(t, z1)
        m2 = np.cross(dk, z) + 2 * np.cross(k, z1) + np.cross(t, z2)
        n = m / mu
        mu1 = n @ m1
        n1 = (m1 - n * mu1) / mu
        mu2 = n1 @ m1 + n @ m2
        n2 = (m2 - 2 * n1 * mu1 - n * mu2) / mu
        a = 2 * np.pi / lam
        w, w1, w2 = A * np.sin(a * s), A * a * np.cos(a * s), -A * a * a * np.sin(a * s)
        return c + w * n, t + w1 * n + w * n1, k + w2 * n + 2 * w1 * n1 + w * n2

    def position(self, s) -> np.ndarray:
        """Torch positions (..., 3) m at arc lengths s (...,) m."""
        s = np.asarray(s, float)
        return np.array([self._point(x)[0] for x in s.ravel()]).reshape(s.shape + (3,))

    def pose(self, s: float) -> RigidTransform:
        """X_WE at arc length s (m)."""
        return RigidTransform(RotationMatrix(self.rotation(float(s))), self._point(float(s))[0])

    def evaluate(self, s, sd, sdd) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Desired pose, twist and spatial acceleration for path states.

        Args:
            s, sd, sdd: arc length (m), its rate (m/s) and acceleration (m/s^2), shapes (...,).
        Returns:
            p (..., 3) m; R (..., 3, 3); twist (..., 6) [w rad/s; v m/s];
            accel (..., 6) [alpha rad/s^2; a m/s^2] (classical acceleration of the torch tip).
        """
        s, sd, sdd = (np.asarray(a, float) for a in (s, sd, sdd))
        pts = [self._point(x) for x in s.ravel()]
        p, d1, d2 = (np.array([q[i] for q in pts]).reshape(s.shape + (3,)) for i in range(3))
        w = self._omega * sd[..., None]
        alpha = self._omega * sdd[..., None]
        v = d1 * sd[..., None]
        a = d1 * sdd[..., None] + d2 * (sd * sd)[..., None]
        return p, self.rotation(s), np.concatenate([w, v], axis=-1), np.concatenate([alpha, a], axis=-1)


class ArcPath(PosePath):
    """Circular arc of radius ``radius`` (m) from pose ``X_start`` towards ``X_end``, the attitude
    interpolated from the start's to the end's (the paper's task, Sec 5.1).

    How the arc is chosen (the paper's R = 0.6 m and centre P_c need not fit our reconstructed arm):
    it lies in the plane through the two torch positions and the hint point P_c; of the two circles
    of radius R through both positions in that plane, the one whose centre lies on P_c's side of
    the chord; of its two arcs, the shorter.  With ``length`` the arc goes that far along the same
    circle (past or short of X_end's position) while the attitude still ends at X_end's.  No arc
    exists when the chord exceeds 2R, or when P_c lies on the line through the two positions (no
    plane): both are refused with ``ValueError``.

    Attributes:
        length: arc length L (m).  centre: circle centre (3,).  angle: arc angle Theta (rad).
        chord: distance between the start and the end pose's positions (m).
        rotation_axis_W, rotation_angle: axis (world) and angle (rad) of the attitude change.
    """

    def __init__(self, X_start: RigidTransform, X_end: RigidTransform, radius: float,
                 centre_hint: np.ndarray, length: float | None = None) -> None:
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
        angle = 2.0 * np.arcsin(chord / (2 * radius))
        if length is not None:
            if not (np.isfinite(length) and 0 < length < 2 * np.pi * radius):
                raise ValueError(f"arc length {length} m must be > 0 and below the circle's {2 * np.pi * radius:.4g} m")
            angle = length / radius
        self.angle = angle
        e1 = (p0 - self.centre) / radius
        axis = np.cross(e1, (p1 - self.centre) / radius)
        e2 = np.cross(axis / np.linalg.norm(axis), e1)
        self.X_start, self.X_end = X_start, X_end
        super().__init__([Circle(self.centre, e1, e2, radius, radius * angle)],
                         X_start.rotation().matrix(), X_end.rotation().matrix())

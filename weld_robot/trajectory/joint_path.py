"""Paths in joint space, and paths joined end to end (plain numpy over the arm's kinematics).

An air move from rest to rest between two joint configurations is a straight line in joint space,
q(s) = q_a + s u, u = (q_b - q_a) / |q_b - q_a|, its parameter s the joint-space distance (rad,
the Euclidean norm over the joints): a jerk-limited phase-synchronised point-to-point move (what
Ruckig's phase synchronisation gives when it exists) is one scalar law s(t) along it, and so is
every structure-aware variant of it.  :class:`JointLine` gives q(s) and its derivatives for the
path tables, and the torch's pose along it (forward kinematics) for a diagram that tracks a pose
path: the synchronous controller then recovers q(s) itself.

:class:`JoinedPath` puts paths end to end (an air move, then the approach along the torch's
axis), each path's own parameter shifted by the lengths before it, so that one law (a
:class:`weld_robot.trajectory.sequence.Sequence` that stops at every junction) moves along all of
them.
"""
from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix


class JointLine:
    """The straight line in joint space from ``q_a`` to ``q_b`` (rad), parametrised by the
    joint-space distance s in [0, length] (rad), with the torch's pose along it from ``arm``
    (a :class:`weld_robot.robot.kinematics.Arm`).

    Raises:
        ValueError: q_a and q_b of different shapes or the same configuration.
    """

    def __init__(self, arm, q_a, q_b) -> None:
        self.arm = arm
        self.q_a, self.q_b = np.asarray(q_a, float), np.asarray(q_b, float)
        if self.q_a.shape != self.q_b.shape or self.q_a.shape != (arm.n,):
            raise ValueError(f"a joint move needs two configurations of {arm.n} joints; got shapes "
                             f"{self.q_a.shape} and {self.q_b.shape}")
        delta = self.q_b - self.q_a
        self.length = float(np.linalg.norm(delta))
        if not self.length > 1e-12:
            raise ValueError(f"a joint move from {np.round(self.q_a, 4).tolist()} rad to itself has no length")
        self.direction = delta / self.length
        self.weave = None
        self._ctx = arm.plant.CreateDefaultContext()

    def joints(self, s) -> np.ndarray:
        """q (..., n) rad at distances s (...,) rad (clamped to the line)."""
        s = np.clip(np.asarray(s, float), 0.0, self.length)
        return self.q_a + s[..., None] * self.direction

    def derivatives(self, s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q' = dq/ds, q'' (..., n) at s (...,): the line's q' is its direction, q'' zero."""
        q = self.joints(s)
        return q, np.broadcast_to(self.direction, q.shape).copy(), np.zeros_like(q)

    def pose(self, s: float) -> RigidTransform:
        """X_WE, the torch's pose at s."""
        self.arm.set_state(self._ctx, self.joints(float(s)))
        return self.arm.pose(self._ctx)

    def position(self, s) -> np.ndarray:
        """Torch positions (..., 3) m at s (...,)."""
        s = np.asarray(s, float)
        return np.array([self.pose(x).translation() for x in s.ravel()]).reshape(s.shape + (3,))

    def evaluate(self, s, sd, sdd) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The torch's pose, twist [w; v] and spatial acceleration at path states (as
        :meth:`weld_robot.trajectory.path.PosePath.evaluate`): twist J u sdot, acceleration
        J u sddot + (Jdot u) sdot^2."""
        s, sd, sdd = np.broadcast_arrays(*(np.asarray(a, float) for a in (s, sd, sdd)))
        p, R, V, A = [], [], [], []
        u = self.direction
        for sk, vk, ak in zip(s.ravel(), sd.ravel(), sdd.ravel()):
            self.arm.set_state(self._ctx, self.joints(sk), u)
            X = self.arm.pose(self._ctx)
            J = self.arm.jacobian(self._ctx)
            p.append(X.translation()); R.append(X.rotation().matrix())
            V.append(J @ u * vk)
            A.append(J @ u * ak + self.arm.bias(self._ctx) * vk * vk)
        shape = s.shape
        return (np.array(p).reshape(shape + (3,)), np.array(R).reshape(shape + (3, 3)),
                np.array(V).reshape(shape + (6,)), np.array(A).reshape(shape + (6,)))


class JoinedPath:
    """Paths end to end, each with ``length``, ``pose(s)`` and ``evaluate(s, sd, sdd)`` (a
    :class:`JointLine`, a pose path, a corrected pose path); s runs over them in turn, from 0 to
    the sum of their lengths.  Each must start where the last ended (the joined path's pose is
    continuous; its derivatives need not be: a law along it stops at every junction)."""

    def __init__(self, paths: list) -> None:
        if not paths:
            raise ValueError("a joined path needs at least one path")
        self.paths = list(paths)
        self.breaks = np.r_[0.0, np.cumsum([p.length for p in self.paths])]
        self.length = float(self.breaks[-1])
        self.weave = None

    def _which(self, s: float) -> tuple[int, float]:
        i = int(np.clip(np.searchsorted(self.breaks, s, side="right") - 1, 0, len(self.paths) - 1))
        return i, float(np.clip(s - self.breaks[i], 0.0, self.paths[i].length))

    def pose(self, s: float) -> RigidTransform:
        i, u = self._which(float(s))
        X = self.paths[i].pose(u)
        return X if isinstance(X, RigidTransform) else RigidTransform(RotationMatrix(X.rotation()), X.translation())

    def evaluate(self, s, sd, sdd) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The pose, twist and acceleration of whichever path holds each s."""
        s, sd, sdd = np.broadcast_arrays(*(np.asarray(a, float) for a in (s, sd, sdd)))
        out = [[], [], [], []]
        for sk, vk, ak in zip(s.ravel(), sd.ravel(), sdd.ravel()):
            i, u = self._which(sk)
            for k, v in enumerate(self.paths[i].evaluate(np.array(u), np.array(vk), np.array(ak))):
                out[k].append(np.asarray(v))
        shape = s.shape
        return tuple(np.array(o).reshape(shape + o[0].shape) for o in out)

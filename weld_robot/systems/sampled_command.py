"""Exported joint samples as a controller replays them, as a Drake LeafSystem."""
from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem
from scipy.interpolate import CubicSpline

from weld_robot.trajectory.interpolation import quintic


class SampledCommand(LeafSystem):
    """The quintic Hermite interpolant of joint samples (t_k, q_k, qd_k, qdd_k), as ROS 2's
    joint_trajectory_controller builds it from positions, velocities and accelerations, held at
    the last sample (at rest) after it and at the first before it.

    Output ports:
        state_command: [q; qdot] (2n,) rad, rad/s.   acceleration_command: qddot (n,) rad/s^2.
        s, sdot, sddot (1,) each: the samples' arc length along the seam (a cubic spline through
            them; m, m/s, m/s^2), what the records and the path error are measured against.

    Args:
        t (m,) s, q, qd, qdd (m, n): the samples.  s (m,) m: the arc length at each sample.
    """

    def __init__(self, t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, s: np.ndarray) -> None:
        super().__init__()
        self.t = np.asarray(t, float)
        self._polys = [[p, p.derivative(1), p.derivative(2)] for p in quintic(t, q, qd, qdd)]
        self._s = CubicSpline(self.t, np.asarray(s, float))
        self._ends = (np.asarray(q[0], float), np.asarray(q[-1], float))
        n = self.n = len(self._polys)
        self.DeclareVectorOutputPort("state_command", 2 * n, self.CalcState)
        self.DeclareVectorOutputPort("acceleration_command", n, self.CalcAcceleration)
        for k, name in enumerate(("s", "sdot", "sddot")):
            self.DeclareVectorOutputPort(name, 1, self._path(k))

    def joints(self, t: float, derivative: int) -> np.ndarray:
        """The interpolant's ``derivative``-th time derivative (n,) at t (held outside the samples)."""
        if t < self.t[0] or t > self.t[-1]:
            return self._ends[0 if t < self.t[0] else 1] if derivative == 0 else np.zeros(self.n)
        return np.array([float(p[derivative](t)) for p in self._polys])

    def CalcState(self, context, output: BasicVector) -> None:
        t = context.get_time()
        output.SetFromVector(np.r_[self.joints(t, 0), self.joints(t, 1)])

    def CalcAcceleration(self, context, output: BasicVector) -> None:
        output.SetFromVector(self.joints(context.get_time(), 2))

    def _path(self, k: int):
        def calc(context, output: BasicVector) -> None:
            t = float(np.clip(context.get_time(), self.t[0], self.t[-1]))
            inside = self.t[0] <= context.get_time() <= self.t[-1]
            output.SetFromVector([float(self._s(t, k)) if (k == 0 or inside) else 0.0])
        return calc

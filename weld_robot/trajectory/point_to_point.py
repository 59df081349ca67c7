"""Point-to-point moves in joint space with per-joint velocity, acceleration and jerk limits: the
limits of a straight joint-space move as limits on its scalar law, and Ruckig's time-optimal
jerk-limited move (Berscheid & Kroger 2021; its free version, local) as such a law.

Along the line q(s) = q_a + s u (|u| = 1, :class:`weld_robot.trajectory.joint_path.JointLine`),
joint i moves at u_i sdot, so the joints' limits are the law's limits v = min_i v_i / |u_i| (and
likewise a, j): :func:`line_limits`.  Ruckig's phase synchronisation moves every joint with the
same normalised profile, i.e. along the line, when that is possible; its profile is then the
limiting joint's seven-phase jerk profile scaled to s, which :func:`ruckig_move` turns into a
:class:`~weld_robot.trajectory.profile.PiecewiseProfile` (rest to rest it is the dual-S with the
line's limits, the same to rounding: tests/trajectory/test_point_to_point.py).  When it is not
possible (the joint with the longest move does not bind all three limits) Ruckig falls back to
time synchronisation, off the line and shorter; :class:`PointToPoint` says so and gives both
durations.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.trajectory.profile import PiecewiseProfile, _segments_from_jerk


def line_limits(direction: np.ndarray, velocity, acceleration, jerk) -> tuple[float, float, float]:
    """(v, a, j) of the scalar law along a joint-space line of unit ``direction`` (n,) under
    per-joint limits (n,) each: the smallest of limit_i / |u_i| over the joints that move."""
    u = np.abs(np.asarray(direction, float))
    moving = u > 1e-12 * u.max()
    return tuple(float(np.min(np.asarray(lim, float)[moving] / u[moving])) for lim in (velocity, acceleration, jerk))


class JerkProfile(PiecewiseProfile):
    """A rest-to-rest law from 0 to ``length`` given by its phases' durations (s) and constant
    jerks (units of s per s^3)."""

    def __init__(self, length: float, durations, jerks) -> None:
        self.q0, self.q1, self.v0, self.v1 = 0.0, float(length), 0.0, 0.0
        breaks, coeffs = _segments_from_jerk(0.0, 0.0, 0.0, list(durations), list(jerks))
        if len(coeffs) == 0:
            breaks, coeffs = np.array([0.0, 0.0]), np.zeros((1, 4))
        self.breaks, self.coeffs = breaks, coeffs


@dc.dataclass(frozen=True)
class PointToPoint:
    """Ruckig's time-optimal move between two configurations at rest.

    ``duration`` (s) is Ruckig's, whatever its synchronisation; ``on_line`` whether its joints
    move along the straight line (phase synchronised); ``law`` then the move as a law along the
    line's distance s (rad), else None; ``line_duration`` the time-optimal move along the line
    (the dual-S with :func:`line_limits`), what a straight move takes."""
    duration: float
    on_line: bool
    law: PiecewiseProfile | None
    line_duration: float


def ruckig_move(q_a, q_b, velocity, acceleration, jerk) -> PointToPoint:
    """Ruckig's time-optimal jerk-limited move from q_a to q_b (n,) at rest, per-joint limits
    (n,) rad/s, rad/s^2, rad/s^3, phase-synchronised where it can be (see the module docstring).

    Raises:
        ValueError: Ruckig refuses the input (a limit not > 0, shapes that do not match).
    """
    import ruckig
    from weld_robot.trajectory.double_s import DoubleS
    q_a, q_b = np.asarray(q_a, float), np.asarray(q_b, float)
    n = len(q_a)
    inp = ruckig.InputParameter(n)
    inp.current_position, inp.target_position = q_a.tolist(), q_b.tolist()
    zero = [0.0] * n
    inp.current_velocity = inp.current_acceleration = inp.target_velocity = inp.target_acceleration = zero
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (np.asarray(x, float).tolist()
                                                             for x in (velocity, acceleration, jerk))
    inp.synchronization = ruckig.Synchronization.Phase
    traj = ruckig.Trajectory(n)
    result = ruckig.Ruckig(n).calculate(inp, traj)
    if result != ruckig.Result.Working:
        raise ValueError(f"Ruckig refused the move from {np.round(q_a, 4).tolist()} to {np.round(q_b, 4).tolist()} "
                         f"rad: {result}")
    delta = q_b - q_a
    length = float(np.linalg.norm(delta))
    u = delta / length
    line = DoubleS(0.0, length, *line_limits(u, velocity, acceleration, jerk)).duration
    k = int(np.argmax(np.abs(u)))
    profile = traj.profiles[0][k]
    durations, jerks = np.array(list(profile.t)), np.array(list(profile.j)) / u[k]
    law = JerkProfile(length, durations, jerks)
    times = np.linspace(0.0, traj.duration, 41)
    on = np.array([traj.at_time(t)[0] for t in times])
    off_line = np.abs(on - (q_a + np.outer(law.evaluate(times)[0], u))).max()
    on_line = bool(off_line <= 1e-9 * max(1.0, length))
    return PointToPoint(float(traj.duration), on_line, law if on_line else None, float(line))

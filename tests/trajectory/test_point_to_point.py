"""Ruckig's move as a law along the joint-space line, held to Ruckig's own trajectory."""
import numpy as np
import pytest
import ruckig

from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.point_to_point import line_limits, ruckig_move


def test_line_limits_are_the_tightest_joint():
    u = np.array([0.6, -0.8, 0.0])
    v, a, j = line_limits(u, [1.0, 2.0, 0.1], [3.0, 3.0, 0.1], [10.0, 40.0, 0.1])
    assert (v, a, j) == pytest.approx((min(1.0 / 0.6, 2.0 / 0.8), 3.0 / 0.8, min(10 / 0.6, 40 / 0.8)))


def _ruckig_positions(q_a, q_b, v, a, j, t):
    n = len(q_a)
    inp = ruckig.InputParameter(n)
    inp.current_position, inp.target_position = list(q_a), list(q_b)
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(v), list(a), list(j)
    inp.synchronization = ruckig.Synchronization.Phase
    traj = ruckig.Trajectory(n)
    ruckig.Ruckig(n).calculate(inp, traj)
    return traj.duration, np.array([traj.at_time(x)[0] for x in t])


def test_uniform_limits_give_ruckig_move_along_the_line(rng):
    """With the same limits on every joint the joint that moves most binds all three, Ruckig
    phase-synchronises, and its move is the dual-S with the line's limits: the law's q_a + s(t) u
    is Ruckig's trajectory at every instant."""
    for _ in range(5):
        q_a, q_b = rng.uniform(-1, 1, 6), rng.uniform(-1, 1, 6)
        v, a, j = np.full(6, 0.5), np.full(6, 5.0), np.full(6, 100.0)
        move = ruckig_move(q_a, q_b, v, a, j)
        assert move.on_line
        L = np.linalg.norm(q_b - q_a)
        u = (q_b - q_a) / L
        t = np.linspace(0, move.duration, 200)
        T, theirs = _ruckig_positions(q_a, q_b, v, a, j, t)
        assert move.duration == pytest.approx(T, rel=1e-12)
        assert np.abs(q_a + np.outer(move.law.evaluate(t)[0], u) - theirs).max() < 1e-12
        dual_s = DoubleS(0, L, *line_limits(u, v, a, j))
        assert dual_s.duration == pytest.approx(T, rel=1e-9)


def test_unequal_limits_leave_the_line_and_are_faster(rng):
    """When the longest joint does not bind all three limits Ruckig synchronises in time, off
    the line; its move is then never longer than the line's time-optimal one."""
    off = 0
    for _ in range(20):
        q_a, q_b = rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 4)
        v, a, j = rng.uniform(0.3, 1, 4), rng.uniform(1, 5, 4), rng.uniform(5, 50, 4)
        move = ruckig_move(q_a, q_b, v, a, j)
        assert move.duration <= move.line_duration * (1 + 1e-9)
        if not move.on_line:
            off += 1
            assert move.law is None
    assert off > 0

"""The corrected pose path's twist and acceleration are the time derivatives of its pose (central
differences of R and p along a timing), on an arc whose attitude turns, with a rotation correction
of 20 mrad (where the seam's own rotation turned by the correction matters), static and
proportional to the motion."""
import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from weld_robot.trajectory.corrected import CorrectedPath, FeedforwardPath
from weld_robot.trajectory.path import ArcPath


@pytest.fixture
def arc():
    X0 = RigidTransform(RollPitchYaw(np.pi, 0, 0), [0.8, 0.0, 0.3])
    X1 = RigidTransform(RollPitchYaw(-2.9, 0.2, 0.1), [0.9, 0.18, 0.2])
    return ArcPath(X0, X1, 0.6, [0.3, 0.495, 0.554])


def corrected(arc):
    s = np.linspace(0.0, arc.length, 15)
    c = np.column_stack([1e-3 * np.sin(9 * s), 2e-3 * np.cos(7 * s), 5e-4 * s, 0.02 * np.cos(5 * s),
                         -0.015 * np.sin(6 * s), 0.01 * np.cos(11 * s)])
    return CorrectedPath(arc, s, c), s


def check_derivatives(path, evaluate, states, h=1e-6):
    for s, sd, sdd, sddd in states:
        traj = lambda t: (s + sd * t + sdd * t * t / 2 + sddd * t ** 3 / 6, sd + sdd * t + sddd * t * t / 2,
                          sdd + sddd * t, sddd)
        p, R, V, A = evaluate(*traj(0.0))
        pp, Rp, Vp, _ = evaluate(*traj(h))
        pm, Rm, Vm, _ = evaluate(*traj(-h))
        W = (Rp - Rm) / (2 * h) @ R.T
        np.testing.assert_allclose(V[:3], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)
        np.testing.assert_allclose(V[3:], (pp - pm) / (2 * h), atol=1e-8)
        np.testing.assert_allclose(A, (Vp - Vm) / (2 * h), atol=1e-6)


STATES = [(0.05, 0.03, 0.01, 0.0), (0.12, 0.2, -0.3, 0.0), (0.2, 0.15, 0.0, 0.0)]


def test_the_static_correction(arc):
    path, _ = corrected(arc)
    check_derivatives(path, lambda s, sd, sdd, sddd: path.evaluate(s, sd, sdd), STATES)


def test_the_correction_proportional_to_the_motion(arc):
    """C(s) u with u = [sddot, sdot^2, sdot], rotations of tens of mrad per unit u, on top of the
    static correction; the law's jerk enters the twist."""
    base, s = corrected(arc)
    C = np.stack([np.outer(np.r_[1e-3, -2e-3, 1e-3, 0.05, -0.04, 0.03] * np.cos(4 * si + 1), [1.0, 0.5, 0.2])
                  for si in s])
    path = FeedforwardPath(base, s, C)
    states = [(0.05, 0.1, 0.3, 2.0), (0.15, 0.18, -0.5, -3.0)]
    check_derivatives(path, lambda s_, sd, sdd, sddd: path.evaluate(s_, sd, sdd, sddd, 0.0), states)

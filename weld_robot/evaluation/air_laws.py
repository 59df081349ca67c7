"""The laws of an air move (a straight joint-space move, :mod:`weld_robot.evaluation.moves`) and
the fastest of them that holds Eq 58.

The joints' acceleration limits are taken at ``HEADROOM`` of themselves (the room a controller's
interpolation of the exported samples needs, below).

A law is named and scaled: ``ruckig`` (Ruckig's time-optimal jerk-limited move, phase-synchronised
along the line: :func:`weld_robot.trajectory.point_to_point.ruckig_move`) or a family of
:mod:`weld_robot.trajectory.families` timed by its limits, tuned to the structure's modes along
the move; ``scale`` (k_v, k_a, k_j) the fractions of the joints' velocity, acceleration and jerk
limits it moves at (:func:`weld_robot.trajectory.point_to_point.line_limits` turns them into the
law's limits along the line).

**Eq 58's torques.**  Ruckig knows the joints' velocity, acceleration and jerk limits, not the
drives' torques; along the line they are tau(s) = a(s) sddot + b(s) sdot^2 + d(s) sdot + g(s)
(the path tables'), and the viscous d sdot alone can exceed a drive's limit well below the joint's
velocity limit.  :func:`torque_scale` scales Ruckig's limits until the torques hold: over a grid of
velocity fractions k_v (with the jerk limit kept: it bounds how fast the acceleration changes, not
a torque), the largest acceleration fraction k_a that holds every constraint (bisection), then
around the best (the shortest move) a finer grid, and at its k_a the largest k_v that still holds
(bisection); the move every structure-aware law is compared
at takes the same limits (and a law that breaks a torque there is slowed by a common factor on
k_v and k_a until it holds).
"""
from __future__ import annotations

import numpy as np

from weld_robot.evaluation.moves import drive_results
from weld_robot.evaluation.plan import Plan, law_on
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.point_to_point import line_limits, ruckig_move
from weld_robot.trajectory.profile import PiecewiseProfile

#: the air moves' laws: Ruckig's and the structure-aware families (robust: a few LPs per law)
AIR_FAMILIES = ("ruckig", "synced_double_s", "synced2_double_s", "zv_double_s", "zvd_double_s", "robust_double_s")
SMALLEST = 0.02          # the smallest fraction of a limit a search takes
#: the share of the joints' acceleration limits the air moves use: a controller interpolating the
#: exported samples overshoots a jerk-limited law's acceleration between them where a jerk switch
#: falls inside an interval h, a cubic Hermite by up to about dj h / 8 (dj <= 2 j: 5 % of a 5 rad/s^2
#: limit at 100 rad/s^3 and 100 Hz), a quintic by less (tests/evaluation/test_program.py checks both)
HEADROOM = 0.95


def joint_limits(plan: Plan, scale, jerk: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The joints' (velocity, acceleration, jerk) limits (n,) each at ``scale`` (k_v, k_a, k_j)
    of the plan's velocity limits, of ``HEADROOM`` times its acceleration limits and of ``jerk``
    (n,) rad/s^3."""
    k_v, k_a, k_j = (float(x) for x in scale)
    lim = plan.limits
    return (k_v * np.asarray(lim.velocity, float), k_a * HEADROOM * np.asarray(lim.acceleration, float),
            k_j * np.asarray(jerk, float))


def limits_at(plan: Plan, scale, jerk: np.ndarray) -> tuple[float, float, float]:
    """(v, a, j) along the plan's joint-space line at ``scale`` (:func:`joint_limits`)."""
    return line_limits(plan.path.direction, *joint_limits(plan, scale, jerk))


def air_law(plan: Plan, name: str, scale, jerk: np.ndarray) -> PiecewiseProfile:
    """The law ``name`` along the plan's line at ``scale`` (module docstring).  ``ruckig``:
    Ruckig's own move when it runs along the line; when Ruckig cannot phase-synchronise it (the
    longest joint does not bind all three limits) the time-optimal move along the line, the
    dual-S at the line's limits, which is what its phase synchronisation would be."""
    if name == "ruckig":
        line = plan.path
        move = ruckig_move(line.q_a, line.q_b, *joint_limits(plan, scale, jerk))
        return move.law if move.law is not None else DoubleS(0.0, line.length, *limits_at(plan, scale, jerk))
    return law_on(plan, name, *limits_at(plan, scale, jerk))


def _feasible(plan: Plan, laws: list[PiecewiseProfile]) -> np.ndarray:
    return np.array([r["feasible"] for r in drive_results(plan, laws)])


def _largest_acceleration(plan: Plan, jerk: np.ndarray, k_v: np.ndarray, steps: int = 12) -> np.ndarray:
    """Per velocity fraction k_v (M,), the largest k_a in [SMALLEST, 1] at which the line's
    dual-S holds Eq 58 (nan: not even the smallest)."""
    build = lambda kv, ka: DoubleS(0.0, plan.path.length, *limits_at(plan, (kv, ka, 1.0), jerk))
    top = _feasible(plan, [build(v, 1.0) for v in k_v])
    low = _feasible(plan, [build(v, SMALLEST) for v in k_v])
    lo, hi = np.full(len(k_v), SMALLEST), np.ones(len(k_v))
    for _ in range(steps):
        mid = np.sqrt(lo * hi)
        ok = _feasible(plan, [build(v, a) for v, a in zip(k_v, mid)])
        lo, hi = np.where(ok, mid, lo), np.where(ok, hi, mid)
    return np.where(top, 1.0, np.where(low, lo, np.nan))


def torque_scale(plan: Plan, jerk: np.ndarray) -> tuple[float, float, float]:
    """(k_v, k_a, k_j = 1): the fastest fractions of the joint limits at which the line's
    time-optimal move (Ruckig's) holds Eq 58 (module docstring).  ValueError when even the
    slowest does not (gravity alone beyond a drive's limit)."""
    duration = lambda kv, ka: DoubleS(0.0, plan.path.length, *limits_at(plan, (kv, ka, 1.0), jerk)).duration
    k_v = np.geomspace(1.0, SMALLEST, 14)
    best = None
    for _ in range(2):
        k_a = _largest_acceleration(plan, jerk, k_v)
        T = np.array([duration(v, a) if np.isfinite(a) else np.inf for v, a in zip(k_v, k_a)])
        i = int(np.argmin(T))
        if not np.isfinite(T[i]):
            raise ValueError("no fraction of the joint limits holds Eq 58 along this air move (gravity alone breaks "
                             "a drive's torque limit?)")
        if best is None or T[i] < best[0]:
            best = (T[i], k_v[i], k_a[i])
        lo, hi = k_v[min(i + 1, len(k_v) - 1)], k_v[max(i - 1, 0)]
        k_v = np.linspace(hi, lo, 12)
    _, kv, ka = best
    lo, hi = kv, 1.0                          # the velocity fraction pushed up at that acceleration
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        law = DoubleS(0.0, plan.path.length, *limits_at(plan, (mid, ka, 1.0), jerk))
        if _feasible(plan, [law])[0] and law.duration <= best[0]:
            lo = mid
        else:
            hi = mid
    return float(lo), float(ka), 1.0


def feasible_at(plan: Plan, name: str, scale, jerk: np.ndarray, steps: int = 10) -> tuple[tuple, PiecewiseProfile]:
    """The law ``name`` at ``scale``, or when it breaks Eq 58 there at the largest common factor
    on k_v and k_a (bisection) at which it holds; (its scale, the law)."""
    k_v, k_a, k_j = (float(x) for x in scale)
    law = air_law(plan, name, scale, jerk)
    if _feasible(plan, [law])[0]:
        return (k_v, k_a, k_j), law
    lo, hi = SMALLEST, 1.0
    found = None
    for _ in range(steps):
        mid = np.sqrt(lo * hi)
        trial = air_law(plan, name, (k_v * mid, k_a * mid, k_j), jerk)
        if _feasible(plan, [trial])[0]:
            lo, found = mid, ((k_v * mid, k_a * mid, k_j), trial)
        else:
            hi = mid
    if found is None:
        raise ValueError(f"the air move's {name} law breaks Eq 58 at every fraction of its limits tried")
    return found

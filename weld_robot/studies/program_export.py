"""A program's joint trajectory for a controller: its commanded joints, rates and accelerations at
any instants of the cycle, and sampled at a fixed rate (arrays, the joints named as the model
names them; :mod:`weld_robot.reports.program` writes them in the export's trajectory.csv format).

Every motion of the timeline is a law on a plan: q(s(t)) from its path tables (the quintic
Hermite of :func:`weld_robot.along_path.rigid.joint_trajectory`: along an air move's line it is the
line itself), its rates and accelerations the exact time derivatives of the same q(t), plus the
dynamic compensation's joint feed-forward where a weld has one; at rest (the settle waits, the
dwells) the joints hold the last motion's end.  Every motion starts and ends at rest, so q, q' and
q'' are continuous from one to the next.
"""
from __future__ import annotations

import numpy as np

from weld_robot.along_path.feedforward import law_derivatives
from weld_robot.along_path.rigid import joint_trajectory
from weld_robot.evaluation.plan import Plan
from weld_robot.evaluation.program_eval import ProgramResult
from weld_robot.evaluation.program_plan import ProgramPlan

RATES_HZ = (100.0, 1000.0)
LIMIT_ROUNDING = 1e-9    # a limit met to rounding (a law at its limit reaches it)


def joint_names(program: ProgramPlan) -> list[str]:
    """The arm's joint names in the order of q (from the model file)."""
    plant = program.task.dyn.arm.plant
    joints = [plant.get_joint(j) for j in plant.GetJointIndices()]
    moving = sorted((j for j in joints if j.num_positions() == 1), key=lambda j: j.position_start())
    names = [j.name() for j in moving]
    return names if len(names) == program.task.dyn.n else [f"q{k}" for k in range(1, program.task.dyn.n + 1)]


def motions(program: ProgramPlan, air_plans: list[Plan], result: ProgramResult) -> list[tuple[dict, Plan | None, object]]:
    """The timeline's entries with the plan and law each moves along (None, None at rest)."""
    out, k = [], 0
    for entry in result.timeline:
        kind, w = entry["kind"], entry["weld"]
        if kind == "air":
            out.append((entry, air_plans[k], result.air_laws[k]))
            k += 1
        elif kind in ("approach", "weld", "retract"):
            moves = program.welds[w]
            plan, law = {"approach": (moves.approach, moves.approach_law), "weld": (moves.weld, moves.weld_law),
                         "retract": (moves.retract, moves.retract_law)}[kind]
            out.append((entry, plan, law))
        else:
            out.append((entry, None, None))
    return out


def _motion_of(plan: Plan, law, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    d = law_derivatives(law, tau)
    q, qd, qdd = joint_trajectory(plan.tables.rigid, *d[:3])
    if plan.feedforward is not None:
        dq, dqd, dqdd = plan.feedforward.motion(d)
        q, qd, qdd = q + dq, qd + dqd, qdd + dqdd
    return q, qd, qdd


def joint_motion(program: ProgramPlan, air_plans: list[Plan], result: ProgramResult, t
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The commanded q, q', q'' (K, n) rad, rad/s, rad/s^2 at times t (K,) s of the cycle (held
    at home before 0 and after the cycle's end)."""
    t = np.atleast_1d(np.asarray(t, float))
    n = program.task.dyn.n
    q, qd, qdd = (np.zeros((len(t), n)) for _ in range(3))
    q[:] = program.home
    parts = motions(program, air_plans, result)
    last = program.home
    for entry, plan, law in parts:
        start, end = entry["start_s"], entry["start_s"] + entry["duration_s"]
        here = (t >= start) & (t < end) if entry is not parts[-1][0] else (t >= start)
        if plan is None:
            q[here] = last
            continue
        if here.any():
            q[here], qd[here], qdd[here] = _motion_of(plan, law, np.minimum(t[here] - start, law.duration))
        last = _motion_of(plan, law, np.array([law.duration]))[0][0]
    return q, qd, qdd


def program_samples(program: ProgramPlan, air_plans: list[Plan], result: ProgramResult, rate: float) -> dict:
    """The cycle sampled at ``rate`` Hz: t (K,) s at k / rate, k = 0 ... ceil(cycle rate) (the last
    at or after the cycle's end, at home at rest), q, qd, qdd (K, n) and the joints' ``names``.

    Raises:
        ValueError: a rate outside 100 Hz - 1 kHz.
    """
    if not (RATES_HZ[0] <= rate <= RATES_HZ[1]):
        raise ValueError(f"rate = {rate} Hz is outside {RATES_HZ[0]:g}-{RATES_HZ[1]:g} Hz")
    t = np.arange(int(np.ceil(result.cycle_s * rate - 1e-9)) + 1) / rate
    q, qd, qdd = joint_motion(program, air_plans, result, t)
    return {"t": t, "q": q, "qd": qd, "qdd": qdd, "names": joint_names(program), "rate_hz": float(rate)}


def interpolated(samples: dict, kind: str, per_segment: int = 16) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The samples as a controller interpolates them (ROS 2's joint_trajectory_controller): the
    quintic Hermite through q, qd, qdd or the cubic Hermite through q, qd, at the samples and
    ``per_segment`` points inside every interval: (times (K,) s, qd, qdd (K, n))."""
    from pydrake.trajectories import PiecewisePolynomial
    from scipy.interpolate import BPoly
    t, q, qd, qdd = samples["t"], samples["q"], samples["qd"], samples["qdd"]
    inner = t[:-1, None] + np.diff(t)[:, None] * (np.arange(1, per_segment + 1) / (per_segment + 1))
    at = np.sort(np.concatenate([t, inner.ravel()]))
    if kind == "quintic":
        poly = BPoly.from_derivatives(t, np.stack([q, qd, qdd], axis=1))
        return at, poly(at, 1), poly(at, 2)
    pp = PiecewisePolynomial.CubicHermite(t, q.T, qd.T)
    return at, np.asarray(pp.derivative(1).vector_values(list(at))).T, np.asarray(pp.derivative(2).vector_values(list(at))).T


def sample_limits(samples: dict, program: ProgramPlan) -> dict:
    """Eq 58's joint limits on the samples and as a controller interpolates them (quintic and
    cubic Hermite, :func:`interpolated`): the largest normalised excess of each (<= 0 within: the
    position beyond the model's range over the range, the velocity and acceleration over their
    limits minus 1) and whether all hold."""
    lim = program.task.limits
    q, qd, qdd = samples["q"], samples["qd"], samples["qdd"]
    out = {"position": float(np.max(np.maximum(q - lim.upper, lim.lower - q) / (lim.upper - lim.lower))),
           "velocity": float(np.max(np.abs(qd) / lim.velocity) - 1),
           "acceleration": float(np.max(np.abs(qdd) / lim.acceleration) - 1)}
    for kind in ("quintic", "cubic"):
        _, v, a = interpolated(samples, kind)
        out[f"{kind}_velocity"] = float(np.max(np.abs(v) / lim.velocity) - 1)
        out[f"{kind}_acceleration"] = float(np.max(np.abs(a) / lim.acceleration) - 1)
    return out | {"within_limits": bool(max(out.values()) <= LIMIT_ROUNDING)}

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
from weld_robot.evaluation.plan import Plan
from weld_robot.evaluation.program_eval import ProgramResult
from weld_robot.evaluation.program_plan import ProgramPlan
from weld_robot.studies.export import RATES_HZ, TRAJECTORY_COLUMNS, joint_samples, trajectory_header
from weld_robot.trajectory.interpolation import limits_report

FORMAT = {"kind": "weld_robot.program", "version": 1}     # program.json's export says what it is
LIMIT_ROUNDING = 1e-9    # a limit met to rounding (a law at its limit reaches it)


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
    return joint_samples(plan, law_derivatives(law, tau))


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
    return {"t": t, "q": q, "qd": qd, "qdd": qdd, "names": list(program.task.dyn.arm.joint_names), "rate_hz": float(rate)}


def seam_samples(program: ProgramPlan, result: ProgramResult, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Which weld each instant t (K,) s serves and where along its seam the torch is held:
    ``weld`` (K,) the weld's number from 1 (from its air move's start to its retract's end; 0 on
    the move home), ``s`` (K,) m the arc length along that weld's seam (0 until the weld's travel
    starts, the seam's length after it ends) and ``point`` (K, 3) m the seam's point there (NaN on the move
    home)."""
    t = np.atleast_1d(np.asarray(t, float))
    weld, s, point = np.zeros(len(t), int), np.zeros(len(t)), np.full((len(t), 3), np.nan)
    for w, (start, arc_on, end, last) in enumerate(weld_windows(result)):
        moves = program.welds[w]
        here = (t >= start) & (t < last)
        law = moves.weld_law
        weld_start = end - law.duration
        tau = np.clip(t[here] - weld_start, 0.0, law.duration)
        s[here] = np.clip(np.asarray(law.evaluate(tau)[0], float), 0.0, moves.weld.length)
        weld[here] = w + 1
        point[here] = moves.weld.seam.position(s[here])
    return weld, s, point


def weld_windows(result: ProgramResult) -> list[tuple[float, float, float, float]]:
    """(the air move's start, the arc on, the weld's end, its retract's end) s of every weld in the
    cycle's time; the arc strikes when the settle wait ends (the dwell at the start runs with the
    arc on, the torch on the seam's start)."""
    out, air, arc_on, weld_end = [], None, None, None
    for e in result.timeline:
        end = e["start_s"] + e["duration_s"]
        if e["kind"] == "air":
            air = e["start_s"]
        elif e["kind"] == "settle":
            arc_on = end
        elif e["kind"] == "weld":
            weld_end = end
        elif e["kind"] == "retract":
            out.append((air, arc_on, weld_end, end))
    return out


def program_export(program: ProgramPlan, air_plans: list[Plan], result: ProgramResult, rate: float) -> dict:
    """The cycle for a controller at ``rate`` Hz, as ``weld-robot export`` writes a plan:
    ``trajectory`` (trajectory.csv's header, the joints named as the model names them, and rows),
    ``seam`` (seam.csv's: t, the weld served, s and the seam point the torch is held to: what
    ``weld-robot check`` measures the torch against) and ``summary`` (program.json's export
    section: the format, the joints, the rate, every weld's window in the cycle's time, and the
    samples against Eq 58's limits as controllers interpolate them,
    :func:`weld_robot.trajectory.interpolation.limits_report`, with the positions' range).

    Raises:
        ValueError: a rate outside 100 Hz - 1 kHz.
    """
    samples = program_samples(program, air_plans, result, rate)
    t, q, qd, qdd = samples["t"], samples["q"], samples["qd"], samples["qdd"]
    lim = program.task.limits
    interpolation = limits_report(t, q, qd, qdd, lim.velocity, lim.acceleration)
    position = float(np.max(np.maximum(q - lim.upper, lim.lower - q) / (lim.upper - lim.lower)))
    within = bool(interpolation["within_limits"] and position <= LIMIT_ROUNDING)
    weld, s, point = seam_samples(program, result, t)
    windows = [{"weld": w + 1, "air_move_start_s": a, "arc_on_s": b, "weld_end_s": c,
                "seam_length_m": program.welds[w].weld.length, "travel_speed_m_s": program.welds[w].spec.travel_speed,
                "arc_on_tolerance_mm": program.welds[w].spec.arc_on_tolerance_mm}
               for w, (a, b, c, _) in enumerate(weld_windows(result))]
    summary = {"format": FORMAT, "joint_names": samples["names"], "rate_hz": float(rate), "samples": len(t),
               "definitions": {"position_beyond_range": "the largest joint position beyond the model's range, over "
                                                        "the range (<= 0: within it)",
                               "welds": "per weld (from 1) the cycle's times (s) of its air move's start, its arc on "
                                        "(the settle wait's end) and its weld's end",
                               "over_limit": "the *_over_limit values are the peaks as fractions of their limits "
                                             "(1: at the limit)"},
               "cycle_s": result.cycle_s, "welds": windows, "interpolation": interpolation,
               "position_beyond_range": position, "within_limits_as_interpolated": within,
               "files": {"trajectory.csv": TRAJECTORY_COLUMNS,
                         "seam.csv": "t s; weld, the weld served (from 1; 0 on the move home); s m, the arc length "
                                     "along its seam the torch is held to (0 until the weld's travel starts); x, y, "
                                     "z m, that seam point (world frame; nan on the move home)"}}
    return {"trajectory": (trajectory_header(samples["names"]), np.column_stack([t, q, qd, qdd])),
            "seam": (["t", "weld", "s", "x", "y", "z"],
                     [[ti, int(wi), si, *pi] for ti, wi, si, pi in zip(t.tolist(), weld, s.tolist(), point.tolist())]),
            "summary": summary, "samples": samples}

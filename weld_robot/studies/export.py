"""A chosen plan for a controller: the joint positions, rates and accelerations at a fixed rate,
the planned torch pose and the predicted elastic deviation of the torch, and plan.json's summary
(the limits, the objectives, the scenario's hash); :mod:`weld_robot.reports.export` writes
them."""
from __future__ import annotations

import numpy as np
from pydrake.math import RotationMatrix

from weld_robot.along_path.feedforward import law_derivatives
from weld_robot.along_path.rigid import joint_trajectory
from weld_robot.evaluation.fidelity import piece_settings
from weld_robot.evaluation.plan import compensated, compensation_report, law_on, make_plan
from weld_robot.evaluation.simulate import evaluate
from weld_robot.scenario import Scenario
from weld_robot.trajectory.interpolation import breaking, limits_report

RATES_HZ = (100.0, 1000.0)
FORMAT = {"kind": "weld_robot.plan", "version": 2}     # plan.json says what it is (a program's export says its own)


TRAJECTORY_COLUMNS = ("t s; then every joint's position NAME_position rad (in joint_names' order, named as in the "
                      "model file), then every joint's velocity NAME_velocity rad/s, then every joint's "
                      "acceleration NAME_acceleration rad/s^2")


def trajectory_header(names) -> list[str]:
    """trajectory.csv's columns (:data:`TRAJECTORY_COLUMNS`): t, then the joints' positions, their
    velocities and their accelerations, named after the model file's joints."""
    return ["t", *[f"{j}_position" for j in names], *[f"{j}_velocity" for j in names],
            *[f"{j}_acceleration" for j in names]]


def torch_samples(commanded, plain, rec, t: np.ndarray, d: np.ndarray) -> tuple[list[str], np.ndarray]:
    """torch.csv's header and rows at times t (m,) on the law's derivatives d (5, m): s, the
    commanded torch pose, the predicted elastic deviation (interpolated from the record ``rec``)
    and the predicted path error against the seam of the uncompensated plan ``plain``."""
    s = d[0]
    p, R, _, _ = commanded.path.evaluate(*d) if commanded.feedforward is not None else commanded.path.evaluate(*d[:3])
    dev = np.array([np.interp(t, rec.t, rec.torch_total[:, k]) for k in range(3)]).T
    err = p + dev - plain.path.position(s)                   # predicted torch position minus the seam's
    quat = np.array([RotationMatrix(Rk).ToQuaternion().wxyz() for Rk in R])
    flip = np.r_[1.0, np.sign(np.einsum("ij,ij->i", quat[1:], quat[:-1]))]   # one hemisphere, no jumps
    quat *= np.cumprod(np.where(flip == 0, 1.0, flip))[:, None]
    return (["t", "s", "x", "y", "z", "qw", "qx", "qy", "qz", "dx", "dy", "dz", "ex", "ey", "ez"],
            np.column_stack([t, s, p, quat, dev, err]))


def export_plan(scenario: Scenario, law_name: str, limits: tuple, rate: float, duration: float | None = None,
                allow_infeasible: bool = False) -> dict:
    """Evaluate the plan with the structure stepped at 1/rate: the samples of the three files
    (``trajectory``, ``torch``: their header and rows) and plan.json's content (``plan``).

    A plan that breaks a limit of Eq 58 is refused before anything is written, unless
    ``allow_infeasible``; plan.json says whether it is feasible and which constraint binds.  So is
    one whose samples, interpolated as a controller does (quintic from q, qd, qdd; cubic from q,
    qd: :func:`weld_robot.trajectory.interpolation.limits_report`), break Eq 58's velocity or
    acceleration limits between the samples; plan.json reports the interpolants' peaks and the
    samples' agreement with their central differences.

    Samples are at k / rate, k = 0 ... ceil(T rate): the last one, at or just after the duration
    T, holds the end pose at rest (the law's end values).

    The elastic deviation is the torch's total elastic displacement (the static sag of the pose
    and the motion's vibration) that the fast diagram predicts; the joint trajectory is the
    IK of the commanded path (tabulated, cubic Hermite between grid points) timed by the law: the
    seam, or with ``compensate`` "static" the seam minus the predicted sag
    (:func:`weld_robot.evaluation.plan.compensated`, ``plan_stiffness_scale`` as there), and with
    "dynamic" plus the joint feed-forward D(s) u(t) against the deflection under the motion's
    load, following the law averaged over ``compensation.feedforward_window`` where its jerk
    jumps (:func:`weld_robot.evaluation.plan.law_on`), so that the rates do not step.  plan.json gives
    the compensation, the torch path error predicted without and with it and the sag at the seam's
    ends; torch.csv the commanded pose, the predicted deviation and the predicted path error.

    Raises:
        ValueError: a rate outside 100 Hz - 1 kHz, a bad scenario or law, an infeasible plan
            (naming its binding constraint, or the interpolation's broken limit) without
            ``allow_infeasible``.
    """
    if not (RATES_HZ[0] <= rate <= RATES_HZ[1]):
        raise ValueError(f"rate = {rate} Hz is outside {RATES_HZ[0]:g}-{RATES_HZ[1]:g} Hz")
    h = 1.0 / rate
    plain = make_plan(scenario, stepping=piece_settings(scenario.fidelity.stepping, h), compensate=False)  # at k h
    comp = scenario.compensation
    commanded = compensated(plain, comp.mode, comp.plan_stiffness_scale)
    the_law = law_on(commanded, law_name, *limits, duration)
    metrics, rec = evaluate(commanded, [the_law])[0]
    before = metrics if commanded is plain else evaluate(plain, [law_on(plain, law_name, *limits, duration)])[0][0]
    if not metrics.feasible and not allow_infeasible:
        raise ValueError(f"the plan breaks Eq 58's limits: {metrics.binding()}; nothing written "
                         "(slower limits, or --allow-infeasible to write it marked infeasible)")
    T = the_law.duration
    t = np.arange(int(np.ceil(T / h - 1e-9)) + 1) / rate        # a constant rate; the last sample at or
    d = law_derivatives(the_law, t)                          # after T holds the end at rest
    q, qd, qdd = joint_samples(commanded, d)
    names = commanded.dyn.arm.joint_names
    interpolation = limits_report(t, q, qd, qdd, commanded.limits.velocity, commanded.limits.acceleration)
    if not interpolation["within_limits"] and not allow_infeasible:
        raise ValueError(f"the plan as a controller interpolates it breaks Eq 58's limits: {breaking(interpolation)}; "
                         "nothing written (slower limits, or --allow-infeasible to write it marked)")
    trajectory = (trajectory_header(names), np.column_stack([t, q, qd, qdd]))
    torch = torch_samples(commanded, plain, rec, t, d)
    summary = plan_summary(commanded, plain, the_law, law_name, limits, rate, metrics, before, q) | {
        "samples": len(t), "interpolation": interpolation,
        "within_limits_as_interpolated": bool(interpolation["within_limits"])}
    return {"plan": summary, "trajectory": trajectory, "torch": torch}


def joint_samples(commanded, d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, qd, qdd (m, n) of the commanded plan on the law's derivatives d (5, m): the IK of the
    commanded path timed by the law, plus with the dynamic compensation the feed-forward D(s) u(t)."""
    q, qd, qdd = joint_trajectory(commanded.tables.rigid, *d[:3])
    if commanded.feedforward is not None:
        dq, dqd, dqdd = commanded.feedforward.motion(d)
        q, qd, qdd = q + dq, qd + dqd, qdd + dqdd
    return q, qd, qdd


def plan_summary(commanded, plain, the_law, law_name: str, limits, rate: float, metrics, before, q) -> dict:
    """plan.json's content but the samples' count and the interpolation check."""
    task = commanded.task
    T = the_law.duration
    cruise = the_law.cruise()
    return {
        "format": FORMAT, "joint_names": list(commanded.dyn.arm.joint_names),
        "scenario": str(commanded.scenario.source), "scenario_sha256": commanded.scenario.digest(),
        "law": law_name, "duration_s": T, "seam_length_m": commanded.length,
        "limits_along_seam": {k: v for k, v in zip(("v_max_m_s", "a_max_m_s2", "j_max_m_s3"), limits) if v is not None},
        "rate_hz": rate,
        "joint_limits": {"lower_rad": task.limits.lower, "upper_rad": task.limits.upper,
                         "velocity_rad_s": task.limits.velocity, "acceleration_rad_s2": task.limits.acceleration,
                         "torque_motor_Nm": task.limits.torque},
        "objectives": metrics.as_dict(),
        "feasible_under_eq58": bool(metrics.feasible), "binding_constraint": metrics.binding(),
        "weld_window_s": list(cruise) if cruise is not None else [0.0, T],
        "compensation": compensation_report(commanded, the_law),
        "first_sample_from_q_start_rad": float(np.abs(q[0] - plain.q_start).max()),
        "torch_path_error": {"without_compensation": before.path_error, "with_this_plan": metrics.path_error},
        "sag_at_seam_ends_mm": {"start": float(np.linalg.norm(plain.tables.flex.static_full[0, :3]) * 1e3),
                                "end": float(np.linalg.norm(plain.tables.flex.static_full[-1, :3]) * 1e3)},
        "definitions": {"first_sample_from_q_start_rad": "the largest joint difference between the plan's first "
                                                          "sample and the scenario's start pose (a compensated plan "
                                                          "starts on the corrected path; move there before it)"},
        "files": {"trajectory.csv": TRAJECTORY_COLUMNS,
                  "torch.csv": "t s; s m, the arc length along the seam the plan is at; "
                               "commanded torch position x, y, z m and attitude quaternion (w, x, y, z), "
                               "world frame; predicted elastic deviation dx, dy, dz m (static sag and vibration); "
                               "predicted torch path error ex, ey, ez m (predicted position minus the seam's)",
                  "weld_window_s": "the interval the path error is measured over (the constant-speed phase, or "
                                   "the whole motion)"},
    }

"""Export a chosen plan for a controller: trajectory.csv (joint positions, rates and
accelerations at a fixed rate), torch.csv (the planned torch pose and the predicted elastic
deviation of the torch) and plan.json (the limits, the objectives, the scenario's hash)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from pydrake.math import RotationMatrix

from weld_robot.evaluation.evaluator import CandidateEvaluator, EvaluatorSettings
from weld_robot.evaluation.fidelity import piece_settings
from weld_robot.along_path.feedforward import law_derivatives
from weld_robot.along_path.rigid import joint_trajectory
from weld_robot.reports.files import write_csv, write_json

RATES_HZ = (100.0, 1000.0)


def export_plan(scenario, law_name: str, limits: tuple, rate: float, out_dir: str | Path,
                duration: float | None = None, settings: EvaluatorSettings = EvaluatorSettings(),
                allow_infeasible: bool = False, compensate: str = "none", plan_stiffness_scale: float = 1.0) -> dict:
    """Evaluate the plan with the structure stepped at 1/rate, and write the three files.

    A plan that breaks a limit of Eq 58 is refused before anything is written, unless
    ``allow_infeasible``; plan.json says whether it is feasible and which constraint binds.

    Samples are at k / rate, k = 0 ... ceil(T rate): the last one, at or just after the duration
    T, holds the end pose at rest (the law's end values).

    The elastic deviation is the torch's total elastic displacement (the static sag of the pose
    and the motion's vibration) that the fast diagram predicts; the joint trajectory is the
    IK of the commanded path (tabulated, cubic Hermite between grid points) timed by the law: the
    seam, or with ``compensate`` "static" the seam minus the predicted sag
    (:meth:`CandidateEvaluator.compensated`, ``plan_stiffness_scale`` as there), and with
    "dynamic" plus the joint feed-forward D(s) u(t) against the deflection under the motion's
    load (plan.json gives the steps of its rates at the law's jerk switches).  plan.json gives
    the compensation, the torch path error predicted without and with it and the sag at the seam's
    ends; torch.csv the commanded pose, the predicted deviation and the predicted path error.

    Raises:
        ValueError: a rate outside 100 Hz - 1 kHz, a bad scenario or law, an infeasible plan
            (naming its binding constraint) without ``allow_infeasible``.
    """
    if not (RATES_HZ[0] <= rate <= RATES_HZ[1]):
        raise ValueError(f"rate = {rate} Hz is outside {RATES_HZ[0]:g}-{RATES_HZ[1]:g} Hz")
    h = 1.0 / rate
    plain = CandidateEvaluator(scenario, settings=piece_settings(settings, h))      # sampled at k h
    ev = plain.compensated(compensate, plan_stiffness_scale)
    law = ev.law(law_name, *limits, duration)
    metrics, rec = ev.evaluate(law)
    before = metrics if ev is plain else plain.evaluate(plain.law(law_name, *limits, duration))[0]
    if not metrics.feasible and not allow_infeasible:
        raise ValueError(f"the plan breaks Eq 58's limits: {metrics.binding()}; nothing written "
                         "(slower limits, or --allow-infeasible to write it marked infeasible)")
    T = law.duration
    t = np.arange(int(np.ceil(T / h - 1e-9)) + 1) * h         # a constant rate; the last sample at or
    d = law_derivatives(law, t)                              # after T holds the end at rest
    s, sd, sdd = d[:3]
    q, qd, qdd = joint_trajectory(ev.tables.rigid, s, sd, sdd)
    if ev.feedforward is not None:                           # dynamic: the joints' feed-forward D(s) u(t)
        dq, dqd, dqdd = ev.feedforward.motion(d)
        q, qd, qdd = q + dq, qd + dqd, qdd + dqdd
    n = ev.dyn.n
    out_dir = Path(out_dir)
    write_csv(out_dir / "trajectory.csv",
              ["t", *[f"q{i}" for i in range(1, n + 1)], *[f"qd{i}" for i in range(1, n + 1)],
               *[f"qdd{i}" for i in range(1, n + 1)]],
              (np.r_[tk, a, b, c] for tk, a, b, c in zip(t, q, qd, qdd)))
    p, R, _, _ = ev.path.evaluate(*d) if ev.feedforward is not None else ev.path.evaluate(s, sd, sdd)
    dev = np.array([np.interp(t, rec.t, rec.torch_total[:, k]) for k in range(3)]).T
    err = p + dev - plain.path.position(s)                   # predicted torch position minus the seam's
    quat = np.array([RotationMatrix(Rk).ToQuaternion().wxyz() for Rk in R])
    flip = np.r_[1.0, np.sign(np.einsum("ij,ij->i", quat[1:], quat[:-1]))]   # one hemisphere, no jumps
    quat *= np.cumprod(np.where(flip == 0, 1.0, flip))[:, None]
    write_csv(out_dir / "torch.csv", ["t", "x", "y", "z", "qw", "qx", "qy", "qz", "dx", "dy", "dz", "ex", "ey", "ez"],
              (np.r_[tk, pk, qk, dk, ek] for tk, pk, qk, dk, ek in zip(t, p, quat, dev, err)))
    task = ev.task
    plan = {
        "scenario": str(ev.scenario.source), "scenario_sha256": ev.scenario.digest(),
        "law": law_name, "duration_s": T, "seam_length_m": ev.length,
        "limits_along_seam": dict(zip(("v_max_m_s", "a_max_m_s2", "j_max_m_s3"), limits)),
        "rate_hz": rate, "samples": len(t),
        "joint_limits": {"lower_rad": task.limits.lower, "upper_rad": task.limits.upper,
                         "velocity_rad_s": task.limits.velocity, "acceleration_rad_s2": task.limits.acceleration,
                         "torque_motor_Nm": task.limits.torque},
        "objectives": metrics.as_dict(),
        "feasible_under_eq58": bool(metrics.feasible), "binding_constraint": metrics.binding(),
        "compensation": ev.compensation_of(law),
        "first_sample_from_q_start_rad": float(np.abs(q[0] - plain.q_start).max()),
        "torch_path_error": {"without_compensation": before.path_error, "with_this_plan": metrics.path_error},
        "sag_at_seam_ends_mm": {"start": float(np.linalg.norm(plain.tables.flex.static_full[0, :3]) * 1e3),
                                "end": float(np.linalg.norm(plain.tables.flex.static_full[-1, :3]) * 1e3)},
        "definitions": {"first_sample_from_q_start_rad": "the largest joint difference between the plan's first "
                                                          "sample and the scenario's start pose (a compensated plan "
                                                          "starts on the corrected path; move there before it)"},
        "files": {"trajectory.csv": "t s; q rad, qd rad/s, qdd rad/s^2 per joint"
                                    + ("; with the dynamic compensation qd steps at the law's jerk switches and qdd "
                                       "leaves out those impulses (compensation.feedforward_rate_steps)"
                                       if ev.feedforward is not None else ""),
                  "torch.csv": "t s; commanded torch position x, y, z m and attitude quaternion (w, x, y, z), "
                               "world frame; predicted elastic deviation dx, dy, dz m (static sag and vibration); "
                               "predicted torch path error ex, ey, ez m (predicted position minus the seam's)"},
    }
    write_json(plan, out_dir / "plan.json")
    return plan

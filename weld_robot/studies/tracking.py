"""Track the weld arc with the synchronous controller on the simulated plant (paper Sec 2.2, 4);
:mod:`weld_robot.reports.tracking` writes tracking.json, torch_pose.png and joints.png."""
from __future__ import annotations

from pathlib import Path

import numpy as np
from pydrake.math import RollPitchYaw

from weld_robot.robot.kinematics import Arm, rotation_error
from weld_robot.scenario import SimulationConfig
from weld_robot.systems.diagrams import build_tracking_diagram, run_diagram
from weld_robot.trajectory.path import ArcPath
from weld_robot.trajectory.double_s import DoubleS


def track_arc(*, model_file: str | Path, frame: str, q_start: np.ndarray, q_end: np.ndarray,
              radius: float, centre: np.ndarray, v_max: float, a_max: float, j_max: float,
              config: SimulationConfig, gravity: float | None = None) -> tuple[dict, dict]:
    """Track the arc from FK(q_start) to FK(q_end) (radius m, centre hint m) timed by a dual-S of
    (v_max m/s, a_max m/s^2, j_max m/s^3); see :func:`track_path`.

    Raises:
        ValueError: bad limits, no arc of that radius, or joint vectors of the wrong length.
    """
    arm = Arm(model_file, frame, gravity=gravity)
    for name, q in (("q_start", q_start), ("q_end", q_end)):
        if np.shape(q) != (arm.n,):
            raise ValueError(f"{name} has {np.size(q)} values; the arm in {model_file} has {arm.n} joints")
    path = ArcPath(arm.pose(arm.context(q_start)), arm.pose(arm.context(q_end)), radius, centre)
    return track_path(model_file=model_file, frame=frame, path=path, q_start=q_start, v_max=v_max,
                      a_max=a_max, j_max=j_max, config=config, gravity=gravity, q_end=q_end)


def track_path(*, model_file: str | Path, frame: str, path, q_start: np.ndarray, v_max: float,
               a_max: float, j_max: float, config: SimulationConfig, gravity: float | None = None,
               q_end: np.ndarray | None = None) -> tuple[dict, dict]:
    """Simulate the synchronous controller and the plant along any pose path, timed by a dual-S;
    returns the tracking summary (what tracking.json holds) and the time series for its figures
    (t, p, euler, q, v, qdd_cmd)."""
    arm = Arm(model_file, frame, gravity=gravity)
    law = DoubleS(0.0, path.length, v_max, a_max, j_max)
    t, logs = run_diagram(build_tracking_diagram(model_file=model_file, frame=frame, law=law, path=path,
                                              q_start=np.asarray(q_start, float), config=config,
                                              gravity=gravity))
    q, v = logs["q"], logs["v"]
    s = logs["s"][:, 0]
    R_d = path.rotation(s)
    ctx = arm.plant.CreateDefaultContext()
    poses = []
    for qi in q:
        arm.set_state(ctx, qi)
        poses.append(arm.pose(ctx))
    p = np.array([X.translation() for X in poses])
    euler = np.unwrap(np.array([RollPitchYaw(X.rotation()).vector() for X in poses]), axis=0)
    pos_err = np.linalg.norm(p - path.position(s), axis=1)
    rot_err = np.array([np.linalg.norm(rotation_error(Rd, X.rotation())) for Rd, X in zip(R_d, poses)])
    qd_cmd = logs["velocity_command"]
    qdd_cmd = logs["acceleration_command"]
    summary = {
        "duration_s": law.duration,
        "arc_length_m": path.length,
        "max_position_error_m": float(pos_err.max()),
        "max_orientation_error_rad": float(rot_err.max()),
        "max_joint_speed_rad_s": float(np.abs(v).max()),
        "max_joint_acceleration_rad_s2": float(np.abs(qdd_cmd).max()),
        "max_commanded_joint_speed_rad_s": float(np.abs(qd_cmd).max()),
        "end_joint_error_rad": None if q_end is None else float(np.abs(q[-1] - np.asarray(q_end)).max()),
        "limits": {"v_max_m_s": v_max, "a_max_m_s2": a_max, "j_max_m_s3": j_max},
        "phases_s": {"Tj1": law.Tj1, "Ta": law.Ta, "Tv": law.Tv, "Tj2": law.Tj2, "Td": law.Td},
    }
    return summary, {"t": t, "p": p, "euler": euler, "q": q, "v": v, "qdd_cmd": qdd_cmd}

"""Track the weld arc with the synchronous controller on the simulated plant (paper Sec 2.2, 4)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.config import SimulationConfig
from weld_robot.kinematics import Arm, rotation_error
from weld_robot.path import ArcPath
from weld_robot.plotting import plot_joint_curves, plot_torch_motion
from weld_robot.profiles import DoubleS
from weld_robot.report import write_json
from weld_robot.systems.diagram import build_tracking_diagram, simulate


def track_arc(*, model_file: str | Path, frame: str, q_start: np.ndarray, q_end: np.ndarray,
              radius: float, centre: np.ndarray, v_max: float, a_max: float, j_max: float,
              config: SimulationConfig, gravity: float | None = None,
              out_dir: str | Path | None = None) -> dict:
    """Simulate the arc from FK(q_start) to FK(q_end) timed by a dual-S of (v_max m/s,
    a_max m/s^2, j_max m/s^3); returns the tracking summary and writes it (tracking.json and
    figures) under ``out_dir`` when given.

    Raises:
        ValueError: bad limits, no arc of that radius, or joint vectors of the wrong length.
    """
    arm = Arm(model_file, frame, gravity=gravity)
    for name, q in (("q_start", q_start), ("q_end", q_end)):
        if np.shape(q) != (arm.n,):
            raise ValueError(f"{name} has {np.size(q)} values; the arm in {model_file} has {arm.n} joints")
    path = ArcPath(arm.pose(q_start), arm.pose(q_end), radius, centre)
    law = DoubleS(0.0, path.length, v_max, a_max, j_max)
    td = build_tracking_diagram(model_file=model_file, frame=frame, law=law, path=path,
                                q_start=np.asarray(q_start, float), config=config, gravity=gravity)
    logs = simulate(td)
    t = logs["t"]
    q = logs["plant_state"][:, :arm.n]
    s = logs["s"][:, 0]
    _, R_d, _, _ = path.evaluate(s, 0 * s, 0 * s)
    poses = [arm.pose(qi) for qi in q]
    p = np.array([X.translation() for X in poses])
    euler = np.unwrap(np.array([arm.euler(qi) for qi in q]), axis=0)
    pos_err = np.linalg.norm(p - path.position(s), axis=1)
    rot_err = np.array([np.linalg.norm(rotation_error(Rd, X.rotation())) for Rd, X in zip(R_d, poses)])
    qd_cmd = logs["state_command"][:, arm.n:]
    qdd_cmd = logs["acceleration_command"]
    summary = {
        "duration_s": law.duration,
        "arc_length_m": path.length,
        "max_position_error_m": float(pos_err.max()),
        "max_orientation_error_rad": float(rot_err.max()),
        "max_joint_speed_rad_s": float(np.abs(logs["plant_state"][:, arm.n:]).max()),
        "max_joint_acceleration_rad_s2": float(np.abs(qdd_cmd).max()),
        "max_commanded_joint_speed_rad_s": float(np.abs(qd_cmd).max()),
        "end_joint_error_rad": float(np.abs(q[-1] - np.asarray(q_end)).max()),
        "limits": {"v_max_m_s": v_max, "a_max_m_s2": a_max, "j_max_m_s3": j_max},
        "phases_s": {"Tj1": law.Tj1, "Ta": law.Ta, "Tv": law.Tv, "Tj2": law.Tj2, "Td": law.Td},
    }
    if out_dir is not None:
        out_dir = Path(out_dir)
        write_json(summary, out_dir / "tracking.json")
        plot_torch_motion(t, p, euler, out_dir / "torch_pose.png",
                          title=f"torch position and attitude (T = {law.duration:.3f} s)")
        v_plant = logs["plant_state"][:, arm.n:]
        plot_joint_curves(t, {"angle (deg)": np.degrees(q), "speed (rad/s)": v_plant,
                              "acceleration (rad/s$^2$)": qdd_cmd},
                          out_dir / "joints.png", title="joint angle, speed and acceleration (Fig 13-15 style)")
    return summary

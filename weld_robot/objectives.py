"""Objectives and constraints of a candidate (paper Sec 4.3-4.4, Eq 55-58), plain numpy.

* Ob1 = T, the motion's duration (Eq 55).
* Ob2 = sum_i int_0^T |tau_i omega_i| dt over the six drives (Eq 56), with tau the motor-side
  torque (drive inertia and motor damping included) and omega the motor speed, J.
* Ob3 (Eq 57) = sum_j sqrt(1/T int_0^T (eps_j - mean eps_j)^2 dt) over the torch's six elastic
  components; unit convention as the paper's Table 6: translations in mm, rotations in rad (their
  RMS is ~100x smaller, so Ob3 is in effect the translational sum in mm).  All six are kept.
  eps is the motion-induced part of the elastic displacement: the total minus the static gravity
  deflection at the current pose.  (The total's RMS is dominated by how the gravity sag changes
  along the path, the same for every timing; it is reported as ``Ob3_total_mm``.)
* Eq 58 as normalised g <= 0: g_pos = max_i max_t |q_i| / q_max,i - 1, likewise speed,
  acceleration and motor torque (tau_max per motor).
* Residual vibration (beyond the paper): over ``hold`` s after the stop, the RMS and peak of the
  norm of eps's translation (mm), i.e. its deviation from the final static deflection.
"""
from __future__ import annotations

import numpy as np

from weld_robot.params import RobotParams

CONSTRAINTS = ("position", "speed", "acceleration", "torque")
COMPONENTS = ("dx_mm", "dy_mm", "dz_mm", "rx_rad", "ry_rad", "rz_rad")


def _trapz(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    return np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)[:, None], axis=0)


def _rms(eps: np.ndarray, t: np.ndarray, duration: float) -> np.ndarray:
    return np.sqrt(_trapz((eps - _trapz(eps, t) / duration) ** 2, t) / duration)


def score(logs: dict[str, np.ndarray], duration: float, params: RobotParams,
          static_torch: np.ndarray) -> dict:
    """Objectives, constraints and vibration metrics from a candidate's logs.

    Args:
        logs: ``t`` (m,), ``q``, ``v``, ``a``, ``tau_motor``, ``power`` (m, 6), and either
            ``torch`` (m, 6) the total elastic displacement, or ``eps`` (p, 6) its motion-induced
            part at times ``t_eps`` (p,).
        duration: motion time T (s); samples after it form the residual window.
        static_torch: torch static gravity deflection at each sample's pose ((m, 6) on ``t``,
            or (p, 6) on ``t_eps``).
    """
    t = logs["t"]
    during = t <= duration + 1e-9
    td = t[during]
    lim = params.limits
    unit = np.r_[1e3, 1e3, 1e3, 1.0, 1.0, 1.0]                       # mm, rad
    if "eps" in logs:
        te = logs["t_eps"]
        eps, total = logs["eps"] * unit, (logs["eps"] + static_torch) * unit
    else:
        te = t
        eps, total = (logs["torch"] - static_torch) * unit, logs["torch"] * unit
    e_during = (te >= 0) & (te <= duration + 1e-9)
    e_after = te > duration + 1e-9
    rms = _rms(eps[e_during], te[e_during], duration)
    rms_total = _rms(total[e_during], te[e_during], duration)
    energy = _trapz(np.abs(logs["power"][during]), td)
    g = {
        "position": float(np.max(np.abs(logs["q"][during]) / np.radians(lim.position_deg)) - 1),
        "speed": float(np.max(np.abs(logs["v"][during])) / lim.velocity - 1),
        "acceleration": float(np.max(np.abs(logs["a"][during])) / lim.acceleration - 1),
        "torque": float(np.max(np.abs(logs["tau_motor"][during]) / np.array(lim.torque)) - 1),
    }
    out = {
        "Ob1_s": float(duration),
        "Ob2_J": float(energy.sum()),
        "Ob3_mm": float(rms.sum()),
        "Ob3_total_mm": float(rms_total.sum()),
        "energy_per_drive_J": energy,
        "rms_components": dict(zip(COMPONENTS, rms)),
        "rms_translation_mm": float(rms[:3].sum()),
        "rms_rotation_rad": float(rms[3:].sum()),
        "constraints": g,
        "feasible": bool(all(v <= 0 for v in g.values())),
        "peak_motor_torque_Nm": np.max(np.abs(logs["tau_motor"][during]), axis=0),
    }
    if e_after.any():
        dev = np.linalg.norm(eps[e_after, :3], axis=1)
        out["residual_rms_mm"] = float(np.sqrt(np.mean(dev**2)))
        out["residual_peak_mm"] = float(dev.max())
    return out

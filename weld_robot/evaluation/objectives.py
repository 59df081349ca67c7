"""Objectives and constraints of a candidate (paper Sec 4.3-4.4, Eq 55-58), plain numpy.

* Ob1 = T, the motion's duration (Eq 55).
* Ob2 = sum_i int_0^T |tau_i omega_i| dt over the drives (Eq 56), with tau the motor-side
  torque (drive inertia and motor damping included) and omega the motor speed, J.
* Ob3 (Eq 57) = sum_j sqrt(1/T int_0^T (eps_j - mean eps_j)^2 dt) over the torch's six elastic
  components; unit convention as the paper's Table 6: translations in mm, rotations in rad (their
  RMS is far smaller, so Ob3 is in effect the translational sum in mm).  All six are kept.
  eps is the motion-induced part of the elastic displacement: the total minus the static gravity
  deflection at the current pose.  (The total's RMS is dominated by how the gravity sag changes
  along the path, the same for every timing; it is reported as ``Ob3_total_mm``.)
* Eq 58 as normalised g <= 0: g_pos = max_i max_t |q_i| / q_max,i - 1 (for a range
  [lower, upper] around 0: q / upper - 1 above 0, q / lower - 1 below), likewise speed,
  acceleration and motor torque (per joint limits).
* Weld quality (beyond the paper, :mod:`weld_robot.evaluation.weld_quality`): the oscillatory
  deviation through the constant-speed phase, the residual after the stop (RMS and peak of the
  norm of eps's translation, mm: its deviation from the final static deflection) and the
  settling time.

Integrals are trapezoidal over the record's samples, except where the fast diagram integrates
them exactly over its pieces: Eq 57 from ``motion_moments``, the cruise and residual RMS from
``ringing`` (with ``fidelity.stepping.ringing``); the energy and Eq 58 over its drives' dense
samples when it has them (:class:`weld_robot.evaluation.record.DriveSamples`: every 40 ms, 16 times a piece and at
the law's breakpoints, whatever the structure's pieces), else over its samples.
"""
from __future__ import annotations

import numpy as np

from weld_robot.evaluation.metrics import COMPONENTS, CONSTRAINTS, Metrics
from weld_robot.evaluation.path_error import path_error
from weld_robot.evaluation.record import CandidateRecord, DriveSamples
from weld_robot.evaluation.weld_quality import weld_quality
from weld_robot.task import JointLimits

UNIT = np.r_[1e3, 1e3, 1e3, 1.0, 1.0, 1.0]          # torch components to mm, rad


def position_ratios(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Eq 58's normalised position g (m, n) of every sample and joint of q (m, n): q/upper - 1
    (q > 0) and q/lower - 1 (q < 0), |q| / q_max - 1 for a range around 0; a range not around 0
    is scaled by its width instead."""
    around = (lower < 0) & (upper > 0)
    g = np.where(q >= 0, q / np.where(around, upper, 1.0), q / np.where(around, lower, 1.0)) - 1
    g_off = np.maximum(q - upper, lower - q) / (upper - lower)
    return np.where(around, g, g_off)


def position_constraint(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
    """max over samples and joints of :func:`position_ratios`."""
    return float(np.max(position_ratios(q, lower, upper)))


def _nearest(name: str, g: np.ndarray, x: np.ndarray, t: np.ndarray, limits: JointLimits) -> dict:
    """Where constraint ``name``'s normalised g (m, n) is largest: the joint (1-based), the value
    of x (m, n) there, the limit it is held to, its unit and the time."""
    k, j = np.unravel_index(np.argmax(g), g.shape)
    if name == "position":
        around = limits.lower[j] < 0 < limits.upper[j]
        upper = x[k, j] >= (0.0 if around else 0.5 * (limits.lower[j] + limits.upper[j]))
        value, limit = x[k, j], (limits.upper if upper else limits.lower)[j]
    else:
        value, limit = abs(x[k, j]), getattr(limits, LIMIT_OF[name])[j]
    return {"joint": int(j + 1), "value": float(value), "limit": float(limit), "unit": UNIT_OF[name],
            "t_s": float(t[k])}


LIMIT_OF = {"speed": "velocity", "acceleration": "acceleration", "torque": "torque"}   # JointLimits fields
UNIT_OF = {"position": "rad", "speed": "rad/s", "acceleration": "rad/s^2", "torque": "N m"}


def eq57_rms(eps: np.ndarray, t: np.ndarray, duration: float) -> np.ndarray:
    """sqrt(1/T int_0^T (eps - mean eps)^2 dt) per component, eps (m, k) on t (m,) in [0, T]."""
    return np.sqrt(np.trapezoid((eps - np.trapezoid(eps, t, axis=0) / duration) ** 2, t, axis=0) / duration)


def exact_eq57_rms(moments: np.ndarray, duration: float) -> np.ndarray:
    """Eq 57's sqrt(1/T int_0^T (e - mean e)^2 dt) per component (6,) from the moments (2, 6)
    [int e dt, int e^2 dt] over [0, T] (units of e)."""
    mean = moments[0] / duration
    return np.sqrt(np.maximum(moments[1] / duration - mean * mean, 0.0))


def drive_metrics(drives: DriveSamples, limits: JointLimits) -> dict:
    """What the drives alone decide, from their samples: Eq 56's energy (``Ob2_J`` and
    ``energy_per_drive_J``), Eq 58's normalised constraints, where each is nearest its limit,
    whether all hold, and the peak motor torques (the fields of :class:`Metrics` they fill)."""
    energy = np.trapezoid(np.abs(drives.motor_power), drives.t, axis=0)
    x = {"position": drives.q, "speed": drives.v, "acceleration": drives.a, "torque": drives.motor_torque}
    ratios = {"position": position_ratios(x["position"], limits.lower, limits.upper)}
    ratios |= {name: np.abs(x[name]) / getattr(limits, field) - 1 for name, field in LIMIT_OF.items()}
    g = {name: float(np.max(ratios[name])) for name in CONSTRAINTS}
    worst = {name: _nearest(name, ratios[name], x[name], drives.t, limits) for name in CONSTRAINTS}
    return {"Ob2_J": float(energy.sum()), "energy_per_drive_J": energy, "constraints": g, "constraint_worst": worst,
            "feasible": bool(all(v <= 0 for v in g.values())),
            "peak_motor_torque_Nm": np.max(np.abs(drives.motor_torque), axis=0)}


def metrics_of(record: CandidateRecord, limits: JointLimits, correction: np.ndarray | None = None,
          dynamic: np.ndarray | None = None) -> Metrics:
    """Objectives, constraints, vibration metrics and the torch path error of a candidate's
    record; ``correction`` (m, 6) [m; rad]: the deflection the plan compensated at each sample
    as a function of s (None: none), ``dynamic`` (m, 6): what it compensated in proportion to the
    motion (None: none)."""
    T = record.duration
    t = record.t
    during = t <= T + 1e-9
    td = t[during]
    eps = record.torch_vibration * UNIT
    total = record.torch_total * UNIT
    rms = eq57_rms(eps[during], td, T) if record.motion_moments is None else exact_eq57_rms(record.motion_moments, T) * UNIT
    rms_total = eq57_rms(total[during], td, T)
    # the drives: densely sampled where the record has them, else its own samples
    drives = record.drives if record.drives is not None else record.drives_of(during)
    out = {
        "Ob1_s": float(T),
        "Ob3_mm": float(rms.sum()),
        "Ob3_total_mm": float(rms_total.sum()),
        "rms_components": dict(zip(COMPONENTS, rms)),
        "rms_translation_mm": float(rms[:3].sum()),
        "rms_rotation_rad": float(rms[3:].sum()),
    } | drive_metrics(drives, limits)
    out |= weld_quality(t, eps[:, :3], record.torch_quasi_static[:, :3] * 1e3, T, record.cruise, end=record.end,
                        ringing=record.ringing)
    c = np.zeros_like(record.torch_total) if correction is None else correction
    out["path_error"] = path_error(t, record.torch_total, record.torch_vibration, record.torch_quasi_static, c,
                                   T, record.cruise, dynamic)
    return Metrics(**out)

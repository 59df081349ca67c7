"""The typed metrics of one candidate, and the vibration objectives the optimiser can score.

:class:`Metrics` is what :func:`weld_robot.evaluation.simulate.score` returns; its field names
carry their units and are the keys of ``candidate.json`` and the columns of the CSV files
(:meth:`Metrics.as_dict`).  Definitions: :mod:`weld_robot.evaluation.objectives` (Eq 55-58) and
:mod:`weld_robot.evaluation.weld_quality` (cruise, residual, settling).
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

CONSTRAINTS = ("position", "speed", "acceleration", "torque")      # Eq 58, in this order
COMPONENTS = ("dx_mm", "dy_mm", "dz_mm", "rx_rad", "ry_rad", "rz_rad")
_QUANTITY = {"position": "angle", "speed": "speed", "acceleration": "acceleration", "torque": "motor-side torque"}


def describe_constraint(name: str, g: float, worst: dict) -> str:
    """One Eq 58 constraint in words, e.g. "drive 5 motor-side torque 3.27 N m against its limit
    3 N m at t = 0.41 s: 9.0 % over" (``g`` its normalised value, ``worst`` the place nearest it)."""
    where = "over" if g > 0 else "under"
    return (f"{'drive' if name == 'torque' else 'joint'} {worst['joint']} {_QUANTITY[name]} {worst['value']:.4g} {worst['unit']} against its limit "
            f"{worst['limit']:.4g} {worst['unit']} at t = {worst['t_s']:.3g} s: {abs(g):.1%} {where}")


@dc.dataclass(frozen=True)
class Metrics:
    """Objectives, constraints and vibration metrics of one candidate (units in the names)."""
    Ob1_s: float                          # Eq 55: the motion's duration
    Ob2_J: float                          # Eq 56: sum over the drives of int |tau omega| dt
    Ob3_mm: float                         # Eq 57: translations (mm) plus rotations (rad), as Table 6
    Ob3_total_mm: float                   # Eq 57 over the total elastic displacement (gravity sag included)
    rms_translation_mm: float             # Eq 57's three translation terms
    rms_rotation_rad: float               # Eq 57's three rotation terms
    rms_components: dict                  # each of Eq 57's six terms, by COMPONENTS
    energy_per_drive_J: np.ndarray        # (n,)
    peak_motor_torque_Nm: np.ndarray      # (n,) motor side
    constraints: dict                     # Eq 58's normalised g (<= 0 feasible), by CONSTRAINTS
    constraint_worst: dict                # per constraint: the joint, value, limit, unit and time (s) nearest it
    feasible: bool
    cruise_vibration_rms_mm: float
    cruise_vibration_peak_mm: float
    cruise_window: dict                   # start_s, end_s, definition
    residual_rms_mm: float | None = None  # the residual after the stop: None without a simulated hold
    residual_peak_mm: float | None = None
    settling_time_s: float | None = None
    settled_within_hold: bool | None = None
    settling_tolerance_mm: float | None = None
    hold_s: float | None = None
    path_error: dict = dc.field(default_factory=dict)   # the torch path error, weld_robot.evaluation.path_error

    def as_dict(self) -> dict:
        """The metrics by name (the keys of candidate.json; the path error's keys at the top
        level); fields without a value (no hold simulated) are left out."""
        out = {f.name: getattr(self, f.name) for f in dc.fields(self) if f.name != "path_error"} | self.path_error
        if self.hold_s is None:
            for name in RESIDUAL_FIELDS:
                out.pop(name)
        return out

    def binding(self) -> str:
        """The constraint nearest its limit (or furthest over), in words: which joint, which
        quantity, its value against the limit, and how far over or under."""
        name = max(self.constraints, key=self.constraints.get)
        return describe_constraint(name, self.constraints[name], self.constraint_worst[name])

    def constraint_vector(self) -> np.ndarray:
        """Eq 58's g (4,) in CONSTRAINTS' order."""
        return np.array([self.constraints[c] for c in CONSTRAINTS])

    def value(self, name: str) -> float:
        """The metric called ``name`` (a field of this class); ValueError for one this candidate
        does not have (the residual without a hold)."""
        v = self.path_error[name] if name in self.path_error else getattr(self, name)
        if v is None:
            raise ValueError(f"metric {name} needs the hold after the stop, which was not simulated")
        return v


RESIDUAL_FIELDS = ("residual_rms_mm", "residual_peak_mm", "settling_time_s", "settled_within_hold",
                   "settling_tolerance_mm", "hold_s")


@dc.dataclass(frozen=True)
class VibrationObjective:
    """A vibration objective of the optimiser: its name (``--vibration``), the metric it reads,
    whether it needs the hold after the stop simulated, and its label in figures."""
    name: str
    metric: str
    needs_hold: bool
    label: str


VIBRATION: dict[str, VibrationObjective] = {o.name: o for o in (
    VibrationObjective("eq57", "Ob3_mm", False, "Ob3, Eq 57 (mm + rad)"),
    VibrationObjective("cruise", "cruise_vibration_rms_mm", False, "cruise vibration RMS (mm)"),
    VibrationObjective("residual", "residual_rms_mm", True, "residual vibration RMS (mm)"),
    VibrationObjective("path_error", "path_error_max_mm", False, "torch path error, max over the weld (mm)"),
)}


def vibration_objective(name: str) -> VibrationObjective:
    """The objective ``name``; ValueError naming the valid ones."""
    if name not in VIBRATION:
        raise ValueError(f"vibration objective {name!r} does not exist; choose one of {', '.join(VIBRATION)}")
    return VIBRATION[name]


def objective_names(vibration: str = "eq57") -> list[str]:
    """The optimiser's three objectives' metric names: time, energy and the vibration objective."""
    return ["Ob1_s", "Ob2_J", vibration_objective(vibration).metric]

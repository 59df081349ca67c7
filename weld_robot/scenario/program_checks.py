"""What a scenario's ``program:`` must satisfy without the robot (:mod:`weld_robot.scenario.schema`
``ProgramSpec``), each check raising ``ValueError`` with one line naming the field, the value and
what would be valid.  A program (models/paper_program.yaml)::

    limits:
      jerk: [25, 25, 25, 25, 25, 25]     # rad/s^3, the air moves' (with velocity and acceleration)
    compensation: {mode: static}         # a program needs the torch on the seam: static or dynamic
    program:
      home: [0.0, 0.8, 0.0, 0.0, -0.8, 0.0]          # rad
      welds:
        - start: [0.0, 1.047, 0.0, 0.0, -1.047, 0.0]  # rad: the torch's pose here starts the seam
          seam: {segments: [{line: {to: [0.95, 0.0, 0.2934]}}]}   # the seam grammar, from there
          travel_speed: 0.01             # m/s
          approach: 0.02                 # m along the torch's axis onto the start (default 0.02)
          retract: 0.02                  # m along the torch's axis off the end (default 0.02)
          arc_on_tolerance_mm: 0.1       # default 0.1
          dwell_start: 0.0               # s (default 0)
          dwell_end: 0.0                 # s (default 0)
      air: {law: best}                   # best | ruckig | a family timed by v, a, j; scale: [v, a, j] fractions
      lines: {law: synced_double_s, v_max: 0.05, a_max: 0.25, j_max: 2.5}   # approach and retract
      ramp: {law: double_s, a_max: 0.05, j_max: 0.5}                        # the welds' ramp to travel speed
"""
from __future__ import annotations

import math

from weld_robot.scenario.schema import ProgramSpec, Scenario


def limit_laws() -> tuple[str, ...]:
    """The families a program's moves can take: those timed by (v_max, a_max, j_max) (imported
    here, when a program is checked: the scenario itself loads no law)."""
    from weld_robot.trajectory.families import FAMILIES, LIMITS
    return tuple(name for name, f in FAMILIES.items() if f.variables == LIMITS)


def air_laws() -> tuple[str, ...]:
    """What program.air.law takes: the best of them, Ruckig's time-optimal move, or one of them."""
    return ("best", "ruckig") + limit_laws()


def _positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value} must be a finite number > 0")


def _at_least_zero(name: str, value: float) -> None:
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"{name} = {value} must be a finite number >= 0")


def _law(name: str, law: str, valid: tuple[str, ...]) -> None:
    if law not in valid:
        raise ValueError(f"{name} = {law!r} does not exist here; choose one of {', '.join(valid)}")


def validate_program(s: Scenario, validate_seam) -> None:
    """The ``program`` section and ``limits.jerk`` (``validate_seam(prefix, seam)`` checks a seam
    in the segment grammar); nothing without a program but limits.jerk's values."""
    jerk = s.limits.jerk
    for k, v in enumerate(jerk or ()):
        _positive(f"limits.jerk[{k}]", v)
    p: ProgramSpec | None = s.program
    if p is None:
        return
    if not jerk:
        raise ValueError("limits.jerk is missing: a program's air moves need a jerk limit per joint (rad/s^3)")
    if s.compensation.mode == "none":
        raise ValueError("compensation.mode = 'none': a program needs the torch on each seam's start, which its "
                         "gravity sag alone puts millimetres off; choose static or dynamic")
    if not p.home:
        raise ValueError("program.home is missing: the joints the program starts and ends at (rad)")
    if not p.welds:
        raise ValueError("program.welds is empty: at least one weld is needed")
    for k, w in enumerate(p.welds):
        where = f"program.welds[{k}]"
        if not w.start:
            raise ValueError(f"{where}.start is missing: the joints (rad) at which the torch's pose starts the seam")
        validate_seam(f"{where}.seam", w.seam)
        for name in ("travel_speed", "approach", "retract", "arc_on_tolerance_mm"):
            _positive(f"{where}.{name}", getattr(w, name))
        for name in ("dwell_start", "dwell_end"):
            _at_least_zero(f"{where}.{name}", getattr(w, name))
    _law("program.air.law", p.air.law, air_laws())
    if p.air.scale is not None:
        if len(p.air.scale) != 3:
            raise ValueError(f"program.air.scale has {len(p.air.scale)} values; 3 expected (velocity, "
                             "acceleration, jerk fractions of the joint limits)")
        for k, v in enumerate(p.air.scale):
            if not (math.isfinite(v) and 0 < v <= 1):
                raise ValueError(f"program.air.scale[{k}] = {v} must be in (0, 1]")
    _law("program.lines.law", p.lines.law, limit_laws())
    for name in ("v_max", "a_max", "j_max"):
        _positive(f"program.lines.{name}", getattr(p.lines, name))
    _law("program.ramp.law", p.ramp.law, limit_laws())
    for name in ("a_max", "j_max"):
        _positive(f"program.ramp.{name}", getattr(p.ramp, name))
    t = p.tables
    for name, v, least in (("grid", t.grid, 3), ("flex_grid", t.flex_grid, 3), ("modes", t.modes, 1)):
        if v < least:
            raise ValueError(f"program.tables.{name} = {v} must be >= {least}")

"""A scenario's weld program evaluated, and its air moves compared: Ruckig's time-optimal moves
followed by a wait until the torch settles on the seam's start, against the structure-aware
variants at the same joint limits.

Each air move's limits are the fastest fractions of the joint limits at which Ruckig's move holds
Eq 58 (:func:`weld_robot.evaluation.air_laws.torque_scale`; the scenario's ``program.air.scale``
when it gives one); every law is evaluated at them (slowed by a common factor where it breaks a
torque there).  The program's own air moves are ``program.air.law``'s: ``best`` takes, for each
move, the law that reaches a settled torch first (the least move plus wait; for the move home,
which needs no settle, the least move).
"""
from __future__ import annotations

import dataclasses as dc
import time
from typing import Callable

import numpy as np

from weld_robot.evaluation.air_laws import AIR_FAMILIES, air_law, feasible_at, torque_scale
from weld_robot.evaluation.moves import ringing_after
from weld_robot.evaluation.plan import Plan, with_stiffness_scaled
from weld_robot.evaluation.program_eval import (ProgramResult, WeldFixed, air_outcomes, air_result, arc_start,
                                                assemble, fixed_motions)
from weld_robot.evaluation.program_plan import ProgramPlan, make_program_plan
from weld_robot.scenario import Scenario


FREQUENCY_OFF = (0.98, 1.02)     # stiffness factors: the frequencies -1 % and +1 %


@dc.dataclass(frozen=True, eq=False)
class AirChoice:
    """One law on one air move: its name, scale, law, result, ringing (one candidate), and at a
    weld's start its settle wait (s) and arc-on error (mm) (0 and nan for the move home), and both
    with the frequencies off (-1 %, +1 %)."""
    name: str
    scale: tuple
    law: object
    result: object
    ringing: object
    wait_s: float
    arc_on_mm: float
    wait_off_s: tuple = (0.0, 0.0)
    arc_on_off_mm: tuple = (np.nan, np.nan)

    @property
    def reach_s(self) -> float:
        """s, the move and the wait after it: how long until the arc can strike."""
        return self.result.duration_s + self.wait_s

    @property
    def robust_reach_s(self) -> float:
        """s, the move and its longest wait, nominal or with the frequencies off."""
        return self.result.duration_s + max(self.wait_s, *self.wait_off_s)


@dc.dataclass(frozen=True, eq=False)
class ProgramStudy:
    """The program (plans, fixed motions, the air moves' plans), each air move's laws compared,
    the program with its chosen air moves and with Ruckig's (the baseline), and the time it took
    (s)."""
    program: ProgramPlan
    fixed: list[WeldFixed]
    air_plans: list[Plan]
    choices: list[list[AirChoice]]
    chosen: ProgramResult
    baseline: ProgramResult
    seconds: float


def compare_air_move(program: ProgramPlan, plan: Plan, k: int, fixed: list[WeldFixed],
                     families: tuple[str, ...]) -> list[AirChoice]:
    """Every law of ``families`` on air move ``k`` at the move's limits (module docstring)."""
    given = program.spec.air.scale
    scale = tuple(given) if given is not None else torque_scale(plan, program.jerk)
    picked = [feasible_at(plan, name, scale, program.jerk) for name in families]
    drives, ringing = air_outcomes(plan, [law for _, law in picked])
    nan = np.full(len(families), np.nan)
    waits, arc_on, off = np.zeros(len(families)), nan, [(np.zeros(len(families)), nan)] * 2
    if k < len(fixed):
        st = arc_start(fixed[k], ringing)
        waits, arc_on = st.wait, st.arc_on_mm
        laws = [law for _, law in picked]
        off = [(s.wait, s.arc_on_mm) for s in (arc_start(fixed[k], ringing_after(with_stiffness_scaled(plan, f), laws))
                                                for f in FREQUENCY_OFF)]
    label = program.air_labels()[k]
    out = []
    for c, (name, (sc, law)) in enumerate(zip(families, picked)):
        one = dc.replace(ringing, modes=ringing.modes[c:c + 1])
        out.append(AirChoice(name, sc, law, air_result(label, name, sc, drives[c]), one, float(waits[c]),
                             float(arc_on[c]), tuple(float(w[c]) for w, _ in off), tuple(float(a[c]) for _, a in off)))
    return out


def _pick(choices: list[AirChoice], law: str) -> AirChoice:
    if law != "best":
        return next(c for c in choices if c.name == law)
    usable = [c for c in choices if c.result.feasible and np.isfinite(c.robust_reach_s)] or choices
    return min(usable, key=lambda c: (c.robust_reach_s, c.reach_s))


#: the laws compared by default (robust_double_s takes a few linear programmes per law: on request)
DEFAULT_FAMILIES = tuple(f for f in AIR_FAMILIES if f != "robust_double_s")


def program_study(scenario: Scenario, families: tuple[str, ...] = DEFAULT_FAMILIES,
                  log: Callable[[str], None] | None = None) -> ProgramStudy:
    """Plan, simulate and compare the scenario's program (module docstring).

    Raises:
        ValueError: no program, a move the arm cannot make, or a law that breaks Eq 58 at every
            fraction of its limits (one line naming it).
    """
    t0 = time.time()
    say = log or (lambda text: None)
    program = make_program_plan(scenario, log=say)
    fixed = fixed_motions(program)
    say(f"approaches, welds and retracts simulated ({time.time() - t0:.0f} s)")
    law = program.spec.air.law
    families = tuple(families) if law in ("best",) + tuple(families) else tuple(families) + (law,)
    if "ruckig" not in families:
        families = ("ruckig",) + families
    choices, plans = [], []
    for k, label in enumerate(program.air_labels()):
        plans.append(program.air_plan(k))
        choices.append(compare_air_move(program, plans[-1], k, fixed, families))
        best = _pick(choices[-1], law)
        say(f"{label}: {best.name} {best.result.duration_s:.3f} s + wait {best.wait_s:.3f} s "
            f"(ruckig {choices[-1][0].result.duration_s:.3f} s + {choices[-1][0].wait_s:.3f} s) ({time.time() - t0:.0f} s)")

    def build(pick) -> ProgramResult:
        return assemble(program, fixed, [(c.result, c.law, c.ringing) for c in map(pick, choices)])
    chosen = build(lambda cs: _pick(cs, law))
    baseline = build(lambda cs: _pick(cs, "ruckig"))
    return ProgramStudy(program, fixed, plans, choices, chosen, baseline, time.time() - t0)


def comparison(study: ProgramStudy) -> dict:
    """program.json's comparison: per air move and law the move (s), the wait (s), their sum, the
    arc-on error (mm) and Eq 58; the totals of the chosen moves and of Ruckig's, over the moves
    to a weld's start and over all of them, and the cut (-) against Ruckig's."""
    rows = []
    for k, cs in enumerate(study.choices):
        for c in cs:
            rows.append({"move": c.result.label, "law": c.name, "scale": list(c.scale), "move_s": c.result.duration_s,
                         "wait_s": c.wait_s, "move_plus_wait_s": c.reach_s, "arc_on_error_mm": c.arc_on_mm,
                         "wait_frequency_off_s": list(c.wait_off_s), "arc_on_error_frequency_off_mm": list(c.arc_on_off_mm),
                         "energy_J": c.result.energy_J, "feasible_under_eq58": c.result.feasible,
                         "binding_constraint": c.result.binding})

    def total(result: ProgramResult, to_welds: bool) -> float:
        moves = [e["duration_s"] for e in result.timeline if e["kind"] in ("air", "settle")]
        airs = [e for e in result.timeline if e["kind"] == "air"]
        if to_welds:
            last_air = result.timeline.index(airs[-1])
            return float(sum(e["duration_s"] for e in result.timeline[:last_air] if e["kind"] in ("air", "settle")))
        return float(sum(moves))
    out = {"rows": rows}
    for name, to_welds in (("to_weld_starts", True), ("all_air_moves", False)):
        ours, theirs = total(study.chosen, to_welds), total(study.baseline, to_welds)
        out[name] = {"chosen_s": ours, "ruckig_and_wait_s": theirs, "cut": 1 - ours / theirs if theirs > 0 else 0.0}
    out["cycle"] = {"chosen_s": study.chosen.cycle_s, "ruckig_and_wait_s": study.baseline.cycle_s}
    out["definitions"] = {
        "move_plus_wait_s": "the air move's duration plus the settle wait after the approach that follows it (0 for "
                            "the move home): the air move's share of the time to a settled torch",
        "to_weld_starts": "the air moves that end at a weld's approach, with their waits",
        "frequency_off": "with every stiffness of the air move's structure times 0.98 and 1.02 (its frequencies -1 % "
                         "and +1 %), the approach's nominal",
        "cut": "1 - chosen / Ruckig's: the fraction of the air-move-plus-settle time the chosen laws save"}
    return out


def program_with(study: ProgramStudy, choices: list[tuple[str, tuple]]) -> ProgramResult:
    """The study's program with the air moves' laws and scales ``choices`` (one (name, scale)
    per air move, e.g. an optimisation's chosen row), on the study's plans."""
    program, air = study.program, []
    for k, (plan, (name, scale)) in enumerate(zip(study.air_plans, choices)):
        law = air_law(plan, name, scale, program.jerk)
        drives, ringing = air_outcomes(plan, [law])
        air.append((air_result(program.air_labels()[k], name, scale, drives[0]), law, ringing))
    return assemble(program, study.fixed, air)

"""One optimisation problem, fixed once: :class:`ProblemConfig`, built by :func:`prepare_problem`
from the scenario, the simulation settings and the fast diagram's fidelity (the step guard's
choice), and never changed afterwards.  Every experiment, the benchmark and the optimiser's
workers take one.

A problem's variables x are its law family's (:mod:`weld_robot.trajectory.families`): the three
limits along the seam, with the scenario's bounds by default, or a duration, bounded by the
dual-S's durations at the scenario's fastest and slowest corner.
"""
from __future__ import annotations

import copy
import dataclasses as dc
import json
from pathlib import Path
from typing import Callable

import numpy as np

from weld_robot.evaluation.evaluator import COMPENSATION, CandidateEvaluator, EvaluatorSettings
from weld_robot.evaluation.fidelity import choose_settings, corner_laws, nyquist_step
from weld_robot.evaluation.metrics import objective_names, vibration_objective
from weld_robot.evaluation.robustness import frequency_errors
from weld_robot.scenario import PAPER_TASK, Scenario, load_scenario
from weld_robot.systems.config import SimulationConfig, load_simulation_config
from weld_robot.trajectory.families import DURATION, family
from weld_robot.trajectory.double_s import DoubleS


@dc.dataclass(frozen=True)
class ProblemConfig:
    """Everything that defines one optimisation problem and what a worker needs to score rows x
    of it (picklable; nothing in it changes after :func:`prepare_problem` built it).

    ``guard``: what the step guard measured when it chose ``settings`` (empty when they were
    given), and the longest step it could try (the first mode's Nyquist limit)."""
    scenario: Scenario
    simulation: SimulationConfig
    settings: EvaluatorSettings
    law: str
    vibration: str
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    scenario_sha256: str
    guard: dict = dc.field(default_factory=dict, compare=False)
    compensate: str = "none"          # deflection compensation (CandidateEvaluator.compensated)
    plan_stiffness_scale: float = 1.0  # the compensation planned on the structure's stiffness times this
    uncertainty: float = 0.0          # robust objective: the vibration's worst case over +-this frequency error (0: nominal)
    correction: tuple | None = dc.field(default=None, compare=False)   # the compensation's fixed point (k, 6), a start

    @property
    def hold(self) -> float:
        """s simulated after the stop: the simulation settings' when the vibration objective reads
        the residual, else 0."""
        return self.simulation.hold if vibration_objective(self.vibration).needs_hold else 0.0

    @property
    def objectives(self) -> list[str]:
        """The three objectives' metric names (time, energy, vibration)."""
        return objective_names(self.vibration)

    @property
    def variables(self) -> tuple[str, ...]:
        return family(self.law).variables

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of x."""
        return np.array(self.lower), np.array(self.upper)

    @property
    def scoring_settings(self) -> EvaluatorSettings:
        """The settings the optimiser's workers score rows with: ``settings``, without Eq 57's
        exact integrals when no objective is Eq 57 (cruise, residual, path_error: a worker returns
        the objectives, Eq 58's constraints and the path error, none of which reads them; in
        compare_laws' fast regime they are about a quarter of a batch).  The objectives are the
        same either way."""
        if "Ob3_mm" in self.objectives or not self.settings.ringing:
            return self.settings
        return dc.replace(self.settings, eq57_integrals=False)

    def evaluator(self, scoring: bool = False) -> CandidateEvaluator:
        """An evaluator of this problem (its settings, or with ``scoring`` its
        :attr:`scoring_settings`; its hold and compensation); builds the path tables."""
        settings = self.scoring_settings if scoring else self.settings
        ev = CandidateEvaluator(self.scenario, self.simulation, settings, hold=self.hold)
        start = None if self.correction is None else np.array(self.correction)
        return ev.compensated(self.compensate, self.plan_stiffness_scale, start=start)

    def identity(self) -> dict:
        """What makes two problems the same, as plain values: the scenario's digest (its file, its
        overrides and every file it names), the bounds, the law, the vibration objective, the
        fidelity settings and the hold.  ``eq57_integrals`` is recorded only when off: a record
        without it (written before it existed) is the same problem as one with it on."""
        settings = dc.asdict(self.settings)
        if settings["eq57_integrals"]:
            del settings["eq57_integrals"]
        return {"scenario": self.scenario.source, "scenario_sha256": self.scenario_sha256,
                "lower": list(self.lower), "upper": list(self.upper), "law": self.law,
                "vibration": self.vibration, "settings": settings, "hold_s": self.hold,
                "compensate": self.compensate, "plan_stiffness_scale": self.plan_stiffness_scale,
                "uncertainty": self.uncertainty}

    def with_settings(self, settings: EvaluatorSettings) -> "ProblemConfig":
        """The same problem on other fidelity settings (a new config)."""
        return dc.replace(self, settings=settings, guard={})


def _durations_of_corners(scenario: Scenario, lower, upper) -> tuple[float, float]:
    """The dual-S's durations (s) at the upper (fastest) and the lower (slowest) corner of the
    bounds on the scenario's seam."""
    from weld_robot.task import build_task
    L = build_task(scenario).path.length
    return DoubleS(0, L, *upper).duration, DoubleS(0, L, *lower).duration


def _bounds(scenario: Scenario, law: str, lower, upper) -> tuple[tuple, tuple]:
    b = scenario.bounds
    lo = np.array(b.lower if lower is None else lower, float)
    hi = np.array(b.upper if upper is None else upper, float)
    fam = family(law)
    n = len(fam.variables)
    if fam.variables == DURATION and lo.shape == hi.shape == (3,) and np.all(lo > 0) and np.all(lo < hi):
        lo, hi = (np.array([T]) for T in _durations_of_corners(scenario, tuple(lo), tuple(hi)))
    what = ("a duration (s)" if fam.variables == DURATION
            else "three values (v_max m/s, a_max m/s^2, j_max m/s^3)")
    if lo.shape != (n,) or hi.shape != (n,) or np.any(lo <= 0) or np.any(lo >= hi):
        raise ValueError(f"bounds lower {lo.tolist()} and upper {hi.tolist()} of law {law}: "
                         f"each must be {what}, positive, lower < upper")
    return tuple(map(float, lo)), tuple(map(float, hi))


def prepare_problems(scenario: str | Path | Scenario = PAPER_TASK, *, laws=("double_s",),
                     vibration: str = "eq57", lower=None, upper=None, overrides: dict | None = None,
                     simulation: SimulationConfig | None = None, settings: EvaluatorSettings | None = None,
                     log: Callable[[str], None] | None = None, compensate: str = "none",
                     plan_stiffness_scale: float = 1.0, uncertainty: float = 0.0) -> list[ProblemConfig]:
    """The problems of several law families on one scenario, bounds and vibration objective,
    sharing one fidelity setting: the step guard's choice at all their bounds' corners
    (:func:`weld_robot.evaluation.fidelity.choose_settings`, on the compensated plan when
    ``compensate`` is not "none"), or ``settings`` when given.

    Raises:
        ValueError: a bad scenario, law, objective or bounds (one line naming it), before any
            simulation.
    """
    s = scenario if isinstance(scenario, Scenario) else load_scenario(scenario, overrides)
    if isinstance(scenario, Scenario) and overrides:
        raise ValueError("overrides apply to a scenario file, not to a loaded Scenario")
    s = copy.deepcopy(s)
    sim = copy.deepcopy(load_simulation_config() if simulation is None else simulation)
    objective = vibration_objective(vibration)
    for law in laws:
        family(law)
    if compensate not in COMPENSATION:
        raise ValueError(f"compensate = {compensate!r}: choose one of {', '.join(COMPENSATION)}")
    if not (np.isfinite(plan_stiffness_scale) and plan_stiffness_scale > 0):
        raise ValueError(f"plan_stiffness_scale = {plan_stiffness_scale} must be a finite number > 0")
    if uncertainty:
        frequency_errors(uncertainty)                       # ValueError for a bad band
        if vibration == "eq57":
            raise ValueError("uncertainty: the robust objective is the worst case of cruise, residual or path_error; "
                             "give --vibration cruise|residual|path_error")
    bounds = {law: _bounds(s, law, lower, upper) for law in laws}
    guard: dict = {}
    if settings is None:
        hold = sim.hold if objective.needs_hold else 0.0
        ev = CandidateEvaluator(s, sim, EvaluatorSettings(log_every=1), hold=hold).compensated(
            compensate, plan_stiffness_scale)
        corners = [law for name in laws for law in corner_laws(ev, *bounds[name], name)]
        # (the exact integrals over the pieces stay on unless Eq 57 alone is scored and its
        # samples give it: choose_settings)
        settings, measured = choose_settings(ev, corners, keys=tuple(objective_names(vibration)))
        guard = {"measured_worst_change": measured, "nyquist_step_s": nyquist_step(ev)}
        if log is not None:
            log(f"fast diagram: {settings.describe()}; the guard measured " + ", ".join(f"{k}: {v:.2%}" for k, v in measured.items())
                + f" (no piece above {guard['nyquist_step_s'] * 1e3:.1f} ms, the first mode's Nyquist limit)")
    digest = s.digest()
    correction = None
    if compensate != "none":           # the fixed point once here; each worker starts from it
        ev = CandidateEvaluator(s, sim, settings).compensated(compensate, plan_stiffness_scale)
        correction = tuple(map(tuple, getattr(ev.path, "base", ev.path).table))   # the static fixed point
        if ev.feedforward is not None:                  # a law family the feed-forward cannot follow: refused now
            for law in laws:
                ev.feedforward.check_law(ev.law_at(law, np.array(bounds[law][0])))
    return [ProblemConfig(s, sim, settings, law, vibration, *bounds[law], digest, guard, compensate,
                          float(plan_stiffness_scale), float(uncertainty), correction) for law in laws]


def prepare_problem(scenario: str | Path | Scenario = PAPER_TASK, *, law: str = "double_s", **kwargs
                    ) -> ProblemConfig:
    """One problem (see :func:`prepare_problems` for the keyword arguments)."""
    return prepare_problems(scenario, laws=(law,), **kwargs)[0]


def same_problem(a: dict, b: dict) -> list[str]:
    """What differs between two :meth:`ProblemConfig.identity` records (JSON-compared), in words
    (empty when they are the same problem)."""
    a, b = json.loads(json.dumps(a)), json.loads(json.dumps(b))
    out = []
    if a.get("scenario_sha256") != b.get("scenario_sha256"):
        out.append(f"the scenario differs (the file {a.get('scenario')} or a file it names, or its "
                   f"overrides, changed: sha256 {str(a.get('scenario_sha256'))[:12]}... there, "
                   f"{str(b.get('scenario_sha256'))[:12]}... here)")
    for k in sorted(set(a) | set(b)):
        if k not in ("scenario", "scenario_sha256") and a.get(k) != b.get(k):
            out.append(f"{k} ({a.get(k)} there, {b.get(k)} here)")
    return out

"""One optimisation problem, fixed once: :class:`ProblemConfig`, built by :func:`prepare_problem`
from a scenario (its bounds, limits, compensation, simulation and table settings) with the fast
diagram's stepping replaced by the step guard's choice, and never changed afterwards.  Every
experiment, the benchmark and the optimiser's workers take one.

A problem's variables x are its law family's (:mod:`weld_robot.trajectory.families`): the three
limits along the seam, bounded by the scenario's bounds; the jerk limit alone (a family timed
under Eq 58), bounded by the scenario's bounds on j_max; or a duration, bounded by the dual-S's
durations at the scenario's fastest and slowest corner.
"""
from __future__ import annotations

import dataclasses as dc
import json
from pathlib import Path
from typing import Callable

import numpy as np

from weld_robot.evaluation.fidelity import choose_settings, corner_laws, nyquist_step
from weld_robot.evaluation.metrics import objective_names, vibration_objective
from weld_robot.evaluation.plan import Plan, law_at, make_plan
from weld_robot.evaluation.robust import frequency_errors
from weld_robot.scenario import PAPER_TASK, Scenario, SteppingSettings, load_scenario, with_overrides
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.families import DURATION, LIMITS, family


@dc.dataclass(frozen=True)
class ProblemConfig:
    """Everything that defines one optimisation problem and what a worker needs to score rows x
    of it (picklable; nothing in it changes after :func:`prepare_problem` built it).

    ``scenario`` holds every setting (its ``fidelity.stepping`` the step guard's choice);
    ``lower`` and ``upper`` are the bounds of the law family's variables derived from the
    scenario's bounds; ``guard`` what the step guard measured when it chose the stepping (empty
    when it was given), and the longest piece it could try (the first mode's Nyquist limit);
    ``correction`` the compensation's static fixed point (k, 6), where each worker's starts."""
    scenario: Scenario
    law: str
    vibration: str
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    scenario_sha256: str
    guard: dict = dc.field(default_factory=dict, compare=False)
    uncertainty: float = 0.0          # robust objective: the vibration's worst case over +-this frequency error (0: nominal)
    correction: tuple | None = dc.field(default=None, compare=False)

    @property
    def stepping(self) -> SteppingSettings:
        return self.scenario.fidelity.stepping

    @property
    def hold(self) -> float:
        """s simulated after the stop: the scenario's when the vibration objective reads the
        residual, else 0."""
        return self.scenario.simulation.hold if vibration_objective(self.vibration).needs_hold else 0.0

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
    def scoring_stepping(self) -> SteppingSettings:
        """The stepping the optimiser's workers score rows with: ``stepping``, without Eq 57's
        exact integrals when no objective is Eq 57 (cruise, residual, path_error: a worker returns
        the objectives, Eq 58's constraints and the path error, none of which reads them).  The
        objectives are the same either way."""
        if "Ob3_mm" in self.objectives or not self.stepping.ringing:
            return self.stepping
        return dc.replace(self.stepping, eq57_integrals=False)

    def plan(self, scoring: bool = False) -> Plan:
        """A plan of this problem (its stepping, or with ``scoring`` its :attr:`scoring_stepping`;
        its compensation, from the fixed point found once); builds the path tables."""
        start = None if self.correction is None else np.array(self.correction)
        return make_plan(self.scenario, stepping=self.scoring_stepping if scoring else None, start=start)

    def identity(self) -> dict:
        """What makes two problems the same, as plain values: the scenario's digest (its file, its
        overrides and every file it names), its settings (compensation, simulation, fidelity),
        the bounds, the law, the vibration objective, the hold and the uncertainty."""
        s = self.scenario
        return {"scenario": s.source, "scenario_sha256": self.scenario_sha256,
                "lower": list(self.lower), "upper": list(self.upper), "law": self.law,
                "vibration": self.vibration, "fidelity": dc.asdict(s.fidelity), "hold_s": self.hold,
                "simulation": dc.asdict(s.simulation), "compensation": dc.asdict(s.compensation),
                "uncertainty": self.uncertainty}

    def with_stepping(self, stepping: SteppingSettings) -> "ProblemConfig":
        """The same problem on another stepping (a new config)."""
        return dc.replace(self, scenario=_with_stepping(self.scenario, stepping), guard={})


def _with_stepping(s: Scenario, stepping: SteppingSettings) -> Scenario:
    """The scenario with its fast diagram's stepping replaced (a new tree)."""
    return dc.replace(s, fidelity=dc.replace(s.fidelity, stepping=stepping))


def _durations_of_corners(scenario: Scenario, lower, upper) -> tuple[float, float]:
    """The dual-S's durations (s) at the upper (fastest) and the lower (slowest) corner of the
    bounds on the scenario's seam."""
    from weld_robot.task import build_task
    L = build_task(scenario).path.length
    return DoubleS(0, L, *upper).duration, DoubleS(0, L, *lower).duration


def _bounds(scenario: Scenario, law: str) -> tuple[tuple, tuple]:
    """The bounds of the law family's variables: the scenario's (those of the limits the family
    takes), or for a duration the dual-S's at their corners."""
    lo, hi = np.array(scenario.bounds.lower, float), np.array(scenario.bounds.upper, float)
    fam = family(law)
    if fam.variables == DURATION:
        lo, hi = (np.array([T]) for T in _durations_of_corners(scenario, tuple(lo), tuple(hi)))
    else:
        pick = [LIMITS.index(v) for v in fam.variables]
        lo, hi = lo[pick], hi[pick]
    return tuple(map(float, lo)), tuple(map(float, hi))


def bounds_overrides(lower=None, upper=None) -> dict:
    """The scenario overrides for bounds given apart from the file (``--lower``/``--upper``),
    checked like the file (three positive values each, lower < upper)."""
    out = {}
    for name, v in (("lower", lower), ("upper", upper)):
        if v is not None:
            if np.shape(v) != (3,):
                raise ValueError(f"bounds.{name} = {list(np.ravel(v))}: three values (v_max m/s, a_max m/s^2, "
                                 "j_max m/s^3) expected")
            out[f"bounds.{name}"] = [float(x) for x in v]
    return out


def prepare_problems(scenario: str | Path | Scenario = PAPER_TASK, *, laws=("double_s",),
                     vibration: str = "eq57", overrides: dict | None = None,
                     stepping: SteppingSettings | None = None, log: Callable[[str], None] | None = None,
                     uncertainty: float = 0.0) -> list[ProblemConfig]:
    """The problems of several law families on one scenario (``overrides`` applied to it:
    bounds, compensation, anything of the tree), one vibration objective and one stepping: the
    step guard's choice at all their bounds' corners
    (:func:`weld_robot.evaluation.fidelity.choose_settings`, on the compensated plan when the
    scenario compensates), or ``stepping`` when given.

    Raises:
        ValueError: a bad scenario, law, objective or bounds (one line naming it), before any
            simulation.
    """
    if isinstance(scenario, Scenario):
        s = with_overrides(scenario, overrides or {})
    else:
        s = load_scenario(scenario, overrides)
    objective = vibration_objective(vibration)
    for law in laws:
        family(law)
    if uncertainty:
        frequency_errors(uncertainty)                       # ValueError for a bad band
        if vibration == "eq57":
            raise ValueError("uncertainty: the robust objective is the worst case of cruise, residual or path_error; "
                             "give --vibration cruise|residual|path_error")
    bounds = {law: _bounds(s, law) for law in laws}
    guard: dict = {}
    if stepping is None:
        hold = s.simulation.hold if objective.needs_hold else 0.0
        plan = make_plan(s, stepping=dc.replace(s.fidelity.stepping, log_every=1))
        corners = [law for name in laws for law in corner_laws(plan, *bounds[name], name)]
        # (the exact integrals over the pieces stay on unless Eq 57 alone is scored and its
        # samples give it: choose_settings)
        stepping, measured = choose_settings(plan, corners, keys=tuple(objective_names(vibration)), hold=hold)
        guard = {"measured_worst_change": measured, "nyquist_step_s": nyquist_step(plan)}
        if log is not None:
            log(f"fast diagram: {stepping.describe()}; the guard measured " + ", ".join(f"{k}: {v:.2%}" for k, v in measured.items())
                + f" (no piece above {guard['nyquist_step_s'] * 1e3:.1f} ms, the first mode's Nyquist limit)")
    s = _with_stepping(s, stepping)
    correction = None
    if s.compensation.mode != "none":           # the fixed point once here; each worker starts from it
        plan = make_plan(s)
        correction = tuple(map(tuple, getattr(plan.path, "base", plan.path).table))   # the static fixed point
        if plan.feedforward is not None:                  # a law family the feed-forward cannot follow: refused now
            for law in laws:
                plan.feedforward.check_law(law_at(plan, law, np.array(bounds[law][0])))
    digest = s.digest()
    return [ProblemConfig(s, law, vibration, *bounds[law], digest, guard, float(uncertainty), correction)
            for law in laws]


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

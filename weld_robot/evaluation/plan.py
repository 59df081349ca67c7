"""The plan as a value: what is commanded along a scenario's seam, tabulated once.

A :class:`Plan` holds the task (robot, structure, seam, limits), the commanded path (the seam, or
the seam corrected for the torch's deflection), its path tables stepped for one fidelity, the
compensation's record and the joint feed-forward.  It is made by :func:`make_plan` and never
changes: a variant (another stepping, a stiffer structure, a compensation) is a new plan
(:func:`restep`, :func:`with_stiffness_scaled`, :func:`compensated`).  Laws are timed on it
(:func:`law_on`, :func:`law_at`) and simulated and scored by :mod:`weld_robot.evaluation.simulate`.
"""
from __future__ import annotations

import dataclasses as dc
import functools
from pathlib import Path

import numpy as np

from weld_robot.along_path import time_optimal
from weld_robot.along_path.feedforward import Feedforward, jerk_continuous, joint_feedforward
from weld_robot.along_path.grid import lerp
from weld_robot.along_path.modal_response import modal_response
from weld_robot.along_path.reduced import joint_fields
from weld_robot.along_path.stepping import tabulate
from weld_robot.along_path.tables import PathTables, path_tables
from weld_robot.evaluation.compensation import CompensationRecord, FeedforwardSteps, StaticCompensation
from weld_robot.flex.model import FlexModel
from weld_robot.scenario import COMPENSATION, PAPER_TASK, Scenario, SteppingSettings, TableSettings
from weld_robot.task import JointLimits, Task, build_task
from weld_robot.trajectory.corrected import CorrectedPath, FeedforwardPath
from weld_robot.trajectory.families import ModesAlongPath, family, make_law
from weld_robot.trajectory.path_limits import PathLimits
from weld_robot.trajectory.profile import PiecewiseProfile


@dc.dataclass(frozen=True, eq=False)
class Plan:
    """A seam's plan (see the module docstring).

    ``path`` is what is commanded (the seam, a :class:`CorrectedPath` or a
    :class:`FeedforwardPath`), ``q_start`` where the commanded path starts (rad; the scenario's
    start, or the corrected path's), ``tables`` its path tables stepped for ``stepping``,
    ``compensation`` what the plan compensates and ``feedforward`` the dynamic compensation's
    joint feed-forward (None without)."""
    task: Task
    flex_model: FlexModel
    path: object
    q_start: np.ndarray
    tables: PathTables
    table_settings: TableSettings
    stepping: SteppingSettings
    compensation: CompensationRecord = dc.field(default_factory=CompensationRecord)
    feedforward: Feedforward | None = None

    @property
    def scenario(self) -> Scenario:
        return self.task.scenario

    @property
    def seam(self):
        """The seam's pose path (what the torch should follow)."""
        return self.task.path

    @property
    def length(self) -> float:
        """m, the seam's arc length (the laws' travel)."""
        return self.path.length

    @property
    def dyn(self):
        return self.task.dyn

    @property
    def limits(self) -> JointLimits:
        return self.task.limits

    @functools.cached_property
    def modes(self) -> ModesAlongPath:
        """The structure's first two frequencies along the path (the path tables') and the first
        mode's damping at mid-path: what the structure-aware laws are tuned to; with its
        oscillatory modes' response along the path.  Derived from the plan's tables on first use
        (a variant is a new plan, with its own)."""
        flex = self.tables.flex
        return ModesAlongPath(flex.s, flex.frequencies_hz[:, 0], flex.frequencies_hz[:, 1], flex.first_mode_damping,
                              response=modal_response(flex))

    @functools.cached_property
    def path_limits(self) -> PathLimits:
        """Eq 58 along the commanded path as plain arrays (its rigid tables and joint limits), with
        the time-optimal bound's speed profile to start a solver from; derived on first use."""
        r, lim = self.tables.rigid, self.limits
        return PathLimits(r.s, r.q1, r.q2, r.tau_a, r.tau_b, r.tau_d, r.tau_g, lim.velocity, lim.acceleration,
                          lim.torque, warm=time_optimal_bound(self).sdot)


def _tables_on(task: Task, flex_model: FlexModel, path, q_start: np.ndarray, tables: TableSettings,
               stepping: SteppingSettings) -> PathTables:
    return path_tables(task.dyn, path, q_start, flex_model, grid=tables.grid, flex_grid=tables.flex_grid,
                       flex_step=stepping.flex_step, modes=tables.modes, stepped=stepping.stepped)


def make_plan(scenario: str | Path | Scenario | Task = PAPER_TASK, *, tables: TableSettings | None = None,
              stepping: SteppingSettings | None = None, compensate: bool = True,
              start: np.ndarray | None = None) -> Plan:
    """The plan of a scenario: its task, path tables (``tables`` and ``stepping``, default the
    scenario's ``fidelity``) and the compensation the scenario asks for (``compensation``; with
    ``compensate`` False, none).  ``start``: a static correction (k, 6) on the structure tables'
    grid to start the fixed point from (an earlier fixed point of the same problem).

    Raises:
        ValueError: a bad scenario, or a seam the arm cannot follow (one line naming why).
    """
    task = scenario if isinstance(scenario, Task) else build_task(scenario)
    s = task.scenario
    tables = s.fidelity.tables if tables is None else tables
    stepping = s.fidelity.stepping if stepping is None else stepping
    flex_model = FlexModel(task.dyn, task.structure)
    try:
        tabulated = _tables_on(task, flex_model, task.path, task.q_start, tables, stepping)
    except ValueError as err:
        raise s.error(str(err)) from None
    check_followable(task, tabulated)
    plan = Plan(task, flex_model, task.path, task.q_start, tabulated, tables, stepping)
    if not compensate:
        return plan
    return compensated(plan, s.compensation.mode, s.compensation.plan_stiffness_scale, start=start)


def compensated(plan: Plan, mode: str = "static", plan_stiffness_scale: float = 1.0, iterations: int = 8,
                tol: float = 1e-7, start: np.ndarray | None = None) -> Plan:
    """The plan commanding the seam corrected for the torch's predicted static gravity sag
    (``mode`` "static"; "none": the plan as it is), so that the sagging torch lands on the seam;
    "dynamic" also commands the joint feed-forward D(s) u (:func:`with_feedforward`), planned,
    like the sag, on the structure ``plan_stiffness_scale`` times as stiff.

    The sag depends on the pose, which the correction changes: the correction c is iterated to
    the fixed point c = sag(seam - c) / plan_stiffness_scale (every stiffness scaled, the static
    deflection divides by it) until it changes by less than ``tol`` (m or rad).  The new plan's
    rigid tables, limits (Eq 58) and structure are those of the corrected path; its metrics'
    path error is measured against the seam.  ``start``: a correction (k, 6) on the structure
    tables' grid to start from."""
    if mode not in COMPENSATION:
        raise ValueError(f"compensation {mode!r}: choose one of {', '.join(COMPENSATION)}")
    if not (np.isfinite(plan_stiffness_scale) and plan_stiffness_scale > 0):
        raise ValueError(f"plan_stiffness_scale = {plan_stiffness_scale} must be a finite number > 0")
    if mode == "none":
        return plan
    if plan.compensation.mode != "none":
        raise ValueError(f"this plan is already compensated ({plan.compensation.mode})")
    s = plan.tables.flex.s
    c = plan.tables.flex.static_full / plan_stiffness_scale if start is None else np.asarray(start, float)
    changes = []
    for _ in range(iterations):
        path = CorrectedPath(plan.path, s, c)
        try:
            tables = _tables_on(plan.task, plan.flex_model, path, plan.q_start, plan.table_settings, plan.stepping)
        except ValueError as err:
            raise ValueError(f"{plan.scenario.label}: the compensated path: {err}") from None
        sag = tables.flex.static_full
        changes.append(float(np.abs(sag / plan_stiffness_scale - c).max()))
        if changes[-1] < tol:
            break
        c = sag / plan_stiffness_scale
    check_followable(plan.task, tables)
    record = StaticCompensation.of(plan_stiffness_scale, changes, tol, sag, c, len(s))
    static = dc.replace(plan, path=path, tables=tables, q_start=tables.rigid.q[0],   # starts on the corrected path
                        compensation=CompensationRecord("static", record))
    return with_feedforward(static) if mode == "dynamic" else static


def with_feedforward(plan: Plan) -> Plan:
    """This statically compensated plan with the joint feed-forward D = -J^+ Q / K added: the
    dynamic compensation (Q the quasi-static torch map of the nominal structure, K the static
    compensation's plan stiffness scale: a static response divides by it)."""
    if plan.compensation.mode != "static":
        raise ValueError(f"the joint feed-forward goes on the static compensation; this plan's is "
                         f"{plan.compensation.mode!r}")
    scale = plan.compensation.static.plan_stiffness_scale
    flex, rigid = plan.tables.flex, plan.tables.rigid
    red = joint_fields(plan.flex_model, rigid, flex.reduced)
    D = joint_feedforward(red.jacobian, flex.quasi_static / scale)
    path = FeedforwardPath(plan.path, red.s, -red.jacobian @ D)
    feedforward = Feedforward(red.s, D, plan.dyn, lerp(rigid.s, rigid.q, red.s))
    tables = PathTables(path, rigid, tabulate(red.with_feedforward(D), plan.stepping.flex_step, plan.stepping.stepped))
    return dc.replace(plan, path=path, tables=tables, feedforward=feedforward,
                      compensation=dc.replace(plan.compensation, mode="dynamic"))


def _retabulated(plan: Plan, reduced, stepping: SteppingSettings) -> Plan:
    """The plan on structure tables stepped anew from ``reduced`` (a new plan)."""
    flex = tabulate(reduced, stepping.flex_step, stepping.stepped)
    return dc.replace(plan, stepping=stepping, tables=PathTables(plan.path, plan.tables.rigid, flex))


def restep(plan: Plan, stepping: SteppingSettings) -> Plan:
    """The plan stepped with other pieces, logging, stepped coordinates or integrals (the
    structure re-tabulated from its reduced model; the path tables' grids and modes stay)."""
    return _retabulated(plan, plan.tables.flex.reduced, stepping)


def with_stiffness_scaled(plan: Plan, factor: float) -> Plan:
    """The plan on the structure with every stiffness times ``factor`` and every damping matrix
    kept (frequencies times sqrt(factor)); the Ritz basis and the rigid tables are reused
    (:meth:`weld_robot.along_path.reduced.ReducedPath.scaled`)."""
    return _retabulated(plan, plan.tables.flex.reduced.scaled(factor), plan.stepping)


def _followed(plan: Plan, law: PiecewiseProfile) -> PiecewiseProfile:
    """The law as the plan follows it: with a joint feed-forward, jerk-continuous
    (:func:`weld_robot.along_path.feedforward.jerk_continuous`)."""
    if plan.feedforward is None:
        return law
    return jerk_continuous(law, plan.scenario.compensation.feedforward_window)


def law_on(plan: Plan, name: str, v_max=None, a_max=None, j_max=None, duration=None) -> PiecewiseProfile:
    """The law ``name`` on the plan's seam (weld_robot.trajectory.families), tuned to its
    structure's modes where the law needs them, timed under Eq 58 where it is; with the dynamic
    compensation, averaged over the scenario's ``compensation.feedforward_window`` where its jerk
    jumps."""
    fam = family(name)
    return _followed(plan, make_law(name, plan.length, v_max, a_max, j_max, duration, modes=plan.modes,
                                    path=plan.path_limits if fam.needs_path else None))


def law_at(plan: Plan, name: str, x) -> PiecewiseProfile:
    """The law of family ``name`` at its optimisation variables x (v_max, a_max, j_max; j_max
    alone; or a duration), as :func:`law_on` follows it."""
    fam = family(name)
    return _followed(plan, fam.at(x, plan.length, modes=plan.modes, path=plan.path_limits if fam.needs_path else None))


def correction(plan: Plan, s) -> np.ndarray | None:
    """The correction (..., 6) [m; rad] commanded at arc lengths s that depends on s alone
    (None: none)."""
    return plan.path.correction(s) if isinstance(plan.path, (CorrectedPath, FeedforwardPath)) else None


def dynamic_correction(plan: Plan, record) -> np.ndarray | None:
    """The correction (m, 6) [m; rad] commanded in proportion to the motion at a record's samples
    (None: none)."""
    if not isinstance(plan.path, FeedforwardPath):
        return None
    return plan.path.dynamic_correction(record.s, record.sdot, record.sddot)


def commanded_correction(plan: Plan, record) -> np.ndarray:
    """Everything the plan commanded against the deflection at a record's samples (m, 6) [m; rad]:
    the record's elastic torch displacement minus this is its path error."""
    c = correction(plan, record.s)
    d = dynamic_correction(plan, record)
    return (np.zeros_like(record.torch_total) if c is None else c) + (0.0 if d is None else d)


def compensation_report(plan: Plan, law: PiecewiseProfile) -> dict:
    """The compensation's report for one law (candidate.json's ``compensation``): the record and,
    with the dynamic one, the steps of the joint rates at the law's jerk switches."""
    steps = None
    if plan.feedforward is not None:
        jumps = np.abs(plan.feedforward.velocity_steps(law)).max(axis=0)
        steps = FeedforwardSteps(jumps, jumps / np.asarray(plan.limits.velocity, float))
    out = plan.compensation.as_dict(steps)
    if plan.feedforward is not None:
        out["feedforward_window_s"] = plan.scenario.compensation.feedforward_window
    return out


def time_optimal_bound(plan: Plan) -> time_optimal.TimeOptimalBound:
    """The seam's minimum rest-to-rest time under Eq 58's joint speed, acceleration and motor
    torque limits (no jerk limit): the bound every timing law is measured against."""
    r, lim = plan.tables.rigid, plan.limits
    return time_optimal.time_optimal_bound(r.s, r.q1, r.q2, r.tau_a, r.tau_b, r.tau_d, r.tau_g,
                                           *(np.asarray(x, float) for x in (lim.velocity, lim.acceleration, lim.torque)))


def check_followable(task: Task, tables: PathTables) -> None:
    """ValueError when even the slowest candidate (cruising at the lower bound of v_max) would
    need a joint speed or acceleration beyond the limits somewhere along the seam: no timing in
    the bounds could follow it (a weave too fine or too wide, a corner too tight)."""
    v = float(task.scenario.bounds.lower[0])
    r = tables.rigid
    for name, need, limit in (("velocity", np.abs(r.q1) * v, task.limits.velocity),
                              ("acceleration", np.abs(r.q2) * v * v, task.limits.acceleration)):
        ratio = need / limit
        k, j = np.unravel_index(np.argmax(ratio), ratio.shape)
        if ratio[k, j] > 1:
            seam = task.scenario.seam
            what = (f"seam.weave = {{amplitude: {seam.weave.amplitude}, wavelength: {seam.weave.wavelength}}}"
                    if seam.weave is not None else "seam")
            unit = "rad/s" if name == "velocity" else "rad/s^2"
            raise ValueError(f"{task.scenario.label}: {what}: cruising at the slowest v_max (bounds.lower[0] = "
                             f"{v} m/s) joint {j + 1} needs {need[k, j]:.3g} {unit} at s = {r.s[k]:.4g} m "
                             f"(limits.{name}[{j}] = {limit[j]}): the limits cannot follow it")

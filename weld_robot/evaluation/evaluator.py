"""Evaluate candidate timings along a scenario's seam: build their diagram, simulate, score."""
from __future__ import annotations

import copy
import dataclasses as dc
from pathlib import Path

import numpy as np

from weld_robot.evaluation.metrics import Metrics
from weld_robot.evaluation.objectives import score
from weld_robot.along_path.feedforward import Feedforward, joint_feedforward
from weld_robot.along_path.grid import lerp
from weld_robot.along_path.reduced import joint_fields
from weld_robot.along_path.rigid import drive_samples
from weld_robot.along_path.stepping import tabulate
from weld_robot.along_path.tables import PathTables, path_tables
from weld_robot.evaluation.record import CandidateRecord, DriveSamples, records_from_logs
from weld_robot.flex.model import FlexModel
from weld_robot.scenario import PAPER_TASK, Scenario
from weld_robot.systems.config import SimulationConfig, load_simulation_config
from weld_robot.along_path.time_optimal import TimeOptimalBound, time_optimal_bound
from weld_robot.progress import progress_bar
from weld_robot.systems.diagrams import build_candidate_diagram, build_reference_diagram, simulate
from weld_robot.task import Task, build_task
from weld_robot.trajectory.corrected import CorrectedPath, FeedforwardPath
from weld_robot.trajectory.families import ModesAlongPath, family, make_law
from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.profile import PiecewiseProfile


#: deflection compensation modes (CandidateEvaluator.compensated)
COMPENSATION = ("none", "static", "dynamic")


@dc.dataclass(frozen=True)
class EvaluatorSettings:
    """Fidelity of the fast candidate diagram (picklable; workers build their own evaluator)."""
    flex_step: float = 0.32      # s, the fast diagram's Drake step (the structure's update period)
    grid: int = 401              # rigid path-table points
    flex_grid: int = 41          # structure path-table points
    modes: int = 10              # modes per configuration in the Ritz basis
    reference_flex_dt: float = 5e-4  # s, Newmark step of the reference diagram (1 ms: Eq 57 +1.2 % from
                                     # its converged value, 0.5 ms: +0.3 %; measured at scheme B)
    log_every: int = 1           # the fast diagram logs every log_every steps
    samples: int = 64            # pieces of each step: the structure is frozen and reported on each
                                 # (5 ms: within 0.75 % of 1 ms on every metric, 40 random candidates)
    stepped: int | None = None   # Ritz coordinates stepped, the rest condensed statically (None: all)
    drive_step: float = 0.04     # s: the drives (energy, Eq 58's constraints) are evaluated at most this far
                                 # apart, 16 times in each of the law's pieces at least and at its breakpoints,
                                 # not at the structure's pieces (0: at the pieces; see rigid.drive_samples)
    ringing: bool = True         # the structure integrates the cruise and residual RMS and Eq 57 exactly
                                 # over its pieces (False: the trapezoid of the samples; a batch at 80 ms
                                 # pieces runs about 1.8x as fast, for a problem that scores none of them)
    eq57_integrals: bool = True  # with ringing, Eq 57's too (False: Eq 57 from the samples; they are about
                                 # a quarter of a fast-regime batch at 80 ms pieces: for scoring a problem
                                 # whose objectives leave Eq 57 out, ProblemConfig.scoring_settings)

    @property
    def piece(self) -> float:
        """s, the structure's piece: it is frozen, stepped exactly and sampled every piece."""
        return self.flex_step / self.samples

    def describe(self) -> str:
        """One phrase: the pieces, the Drake step, the stepped coordinates and the integrals."""
        return (f"{self.piece * 1e3:g} ms pieces ({self.samples} to a {self.flex_step * 1e3:g} ms step), "
                f"{self.stepped or 'the default'} Ritz coordinates stepped, "
                + ("RMS from the samples" if not self.ringing else "RMS integrated exactly over the pieces"
                   + ("" if self.eq57_integrals else ", Eq 57 from the samples")))


class CandidateEvaluator:
    """Holds the task (robot, structure, seam, limits) and its path tables; evaluates laws by
    simulating their diagram.  Nothing in it changes after construction: another step, another
    stiffness or another hold is another evaluator (:meth:`with_settings`,
    :meth:`with_stiffness_scaled`).

    Args:
        scenario: a scenario file or a loaded Scenario (default: the paper's task).
        simulation: simulation settings (default models/simulation.yaml).
        settings: fidelity of the fast diagram.
        hold: s simulated after the motion ends (default the simulation settings'; 0 when nothing
            scored reads the residual after the stop).

    Raises:
        ValueError: a bad scenario, or a seam the arm cannot follow (one line naming why).
    """

    def __init__(self, scenario: str | Path | Scenario = PAPER_TASK, simulation: SimulationConfig | None = None,
                 settings: EvaluatorSettings = EvaluatorSettings(), hold: float | None = None) -> None:
        self.task: Task = build_task(scenario)
        self.scenario = self.task.scenario
        self.simulation = load_simulation_config() if simulation is None else simulation
        self.hold = float(self.simulation.hold if hold is None else hold)
        if not self.hold >= 0:
            raise ValueError(f"hold = {hold} s must be >= 0")
        self.settings = settings
        self.dyn = self.task.dyn
        self.params = self.dyn.params
        self.path = self.task.path
        self.q_start = self.task.q_start
        self.limits = self.task.limits
        self.flex_model = FlexModel(self.dyn, self.task.structure)
        try:
            self.tables: PathTables = self._tables_on(self.path)
        except ValueError as err:
            raise ValueError(f"{self.scenario.source}: {err}") from None
        check_followable(self.task, self.tables)
        self.compensation: dict = {"mode": "none"}
        self.feedforward: Feedforward | None = None

    def _tables_on(self, path) -> PathTables:
        s = self.settings
        return path_tables(self.dyn, path, self.q_start, self.flex_model, grid=s.grid, flex_grid=s.flex_grid,
                           flex_step=s.flex_step, modes=s.modes, stepped=s.stepped)

    def compensated(self, mode: str = "static", plan_stiffness_scale: float = 1.0, iterations: int = 8,
                    tol: float = 1e-7, start: np.ndarray | None = None) -> "CandidateEvaluator":
        """This evaluator commanding the seam corrected for the torch's predicted static gravity sag
        (``mode`` "static"; "none": this evaluator), so that the sagging torch lands on the seam;
        "dynamic" also commands the joint feed-forward D(s) u that moves the rigid torch against
        its quasi-static deflection under the motion's load (:mod:`weld_robot.along_path.feedforward`),
        planned, like the sag, on the structure ``plan_stiffness_scale`` times as stiff.

        The sag depends on the pose, which the correction changes: the correction c is iterated to
        the fixed point c = sag(seam - c) / plan_stiffness_scale (the sag a structure
        ``plan_stiffness_scale`` times as stiff predicts: every stiffness scaled, the static
        deflection divides by it) until it changes by less than ``tol`` (m or rad).  The new
        evaluator's rigid tables, limits (Eq 58) and structure are those of the corrected path;
        its metrics' path error is measured against the seam.  ``compensation`` reports the mode,
        the iterations, the last change and the static error left (with the nominal model, at the
        structure's grid points: between them the path error's static part adds the interpolation).
        ``start``: a correction (k, 6) on the structure tables' grid to start from (an earlier
        fixed point of the same problem: the optimiser's workers build one table set then)."""
        if mode not in COMPENSATION:
            raise ValueError(f"compensation {mode!r}: choose one of {', '.join(COMPENSATION)}")
        if not (np.isfinite(plan_stiffness_scale) and plan_stiffness_scale > 0):
            raise ValueError(f"plan_stiffness_scale = {plan_stiffness_scale} must be a finite number > 0")
        if mode == "none":
            return self
        if self.compensation["mode"] != "none":
            raise ValueError(f"this evaluator is already compensated ({self.compensation['mode']})")
        seam = self.path
        s = self.tables.flex.s
        c = self.tables.flex.static_full / plan_stiffness_scale if start is None else np.asarray(start, float)
        changes = []
        for _ in range(iterations):
            path = CorrectedPath(seam, s, c)
            try:
                tables = self._tables_on(path)
            except ValueError as err:
                raise ValueError(f"{self.scenario.source}: the compensated path: {err}") from None
            sag = tables.flex.static_full
            change = float(np.abs(sag / plan_stiffness_scale - c).max())
            changes.append(change)
            if change < tol:
                break
            c = sag / plan_stiffness_scale
        left = sag - c                                   # the static error left on the nominal model
        other = copy.copy(self)
        other.path, other.tables = path, tables
        other.q_start = tables.rigid.q[0]             # the reference diagram starts on the corrected path
        check_followable(self.task, tables)
        other.compensation = {
            "mode": "static", "plan_stiffness_scale": plan_stiffness_scale, "iterations": len(changes),
            "last_change": changes[-1], "converged": changes[-1] < tol,
            "static_error_left_max_mm": float(np.linalg.norm(left[:, :3], axis=1).max() * 1e3),   # at the grid points
            "static_error_left_max_mrad": float(np.linalg.norm(left[:, 3:], axis=1).max() * 1e3),
            "corrected_sag_mm": {"start": float(np.linalg.norm(sag[0, :3]) * 1e3), "middle": float(np.linalg.norm(sag[len(s) // 2, :3]) * 1e3),
                       "end": float(np.linalg.norm(sag[-1, :3]) * 1e3)},
            "definition": "the commanded torch path is the seam minus the predicted static gravity sag of the "
                          "torch at the commanded pose (fixed point), the sag computed with the structure's stiffness "
                          "times plan_stiffness_scale; the path error is measured on the nominal model"}
        return other.with_feedforward() if mode == "dynamic" else other

    def with_feedforward(self) -> "CandidateEvaluator":
        """This statically compensated evaluator with the joint feed-forward D = -J^+ Q / K added:
        the dynamic compensation (Q the quasi-static torch map of the nominal structure, K the
        static compensation's plan stiffness scale: a static response divides by it)."""
        if self.compensation["mode"] != "static":
            raise ValueError(f"the joint feed-forward goes on the static compensation; this evaluator's is "
                             f"{self.compensation['mode']!r}")
        plan_stiffness_scale = self.compensation["plan_stiffness_scale"]
        flex, rigid = self.tables.flex, self.tables.rigid
        red = joint_fields(self.flex_model, rigid, flex.reduced)
        D = joint_feedforward(red.jacobian, flex.quasi_static / plan_stiffness_scale)
        other = copy.copy(self)
        other.path = FeedforwardPath(self.path, red.s, -red.jacobian @ D)
        other.feedforward = Feedforward(red.s, D, self.dyn, lerp(rigid.s, rigid.q, red.s))
        other.tables = PathTables(other.path, rigid, tabulate(red.with_feedforward(D), self.settings.flex_step,
                                                             self.settings.stepped))
        other.compensation = dict(self.compensation, mode="dynamic", definition=(
            self.compensation["definition"] + "; and the joints add D(s) u(t), u = [sddot, sdot^2, sdot], "
            "D = -J^+ Q / plan_stiffness_scale, which moves the rigid torch by minus its quasi-static deflection "
            "Q u under the motion's load (the rates step where the law's jerk jumps); Eq 57 (Ob3) and the "
            "vibration metrics measure the structure's deflection relative to the commanded pose, which the "
            "feed-forward leaves: the path error is what it reduces"))
        return other

    def correction(self, s) -> np.ndarray | None:
        """The correction (..., 6) [m; rad] commanded at arc lengths s that depends on s alone
        (None: none)."""
        return self.path.correction(s) if isinstance(self.path, (CorrectedPath, FeedforwardPath)) else None

    def compensation_of(self, law: PiecewiseProfile) -> dict:
        """The compensation's report for one law: ``compensation`` and, with the dynamic one, the
        steps of the joint rates at the law's jerk switches (the feed-forward is proportional to
        sddot, whose rate is the jerk), in rad/s and over Eq 58's velocity limits."""
        if self.feedforward is None:
            return self.compensation
        jumps = np.abs(self.feedforward.velocity_steps(law)).max(axis=0)
        return self.compensation | {"feedforward_rate_steps": {
            "max_rad_s": jumps, "over_velocity_limit": jumps / np.asarray(self.limits.velocity, float),
            "definition": "the steps of the commanded joint rates at the law's jerk switches; the plan's joint "
                          "accelerations leave out their impulses: the drives' servo follows the steps"}}

    def commanded_correction(self, record: CandidateRecord) -> np.ndarray:
        """Everything the plan commanded against the deflection at a record's samples (m, 6)
        [m; rad]: the record's elastic torch displacement minus this is its path error."""
        c = self.correction(record.s)
        d = self.dynamic_correction(record)
        return (np.zeros_like(record.torch_total) if c is None else c) + (0.0 if d is None else d)

    def dynamic_correction(self, record: CandidateRecord) -> np.ndarray | None:
        """The correction (m, 6) [m; rad] commanded in proportion to the motion at a record's
        samples (None: none)."""
        if not isinstance(self.path, FeedforwardPath):
            return None
        return self.path.dynamic_correction(record.s, record.sdot, record.sddot)

    def _variant(self, settings: EvaluatorSettings, reduced, hold: float) -> "CandidateEvaluator":
        """This evaluator's task on re-tabulated structure tables (a new object)."""
        other = copy.copy(self)
        other.settings, other.hold = settings, hold
        other.tables = PathTables(self.path, self.tables.rigid, tabulate(reduced, settings.flex_step, settings.stepped))
        return other

    def with_settings(self, settings: EvaluatorSettings, hold: float | None = None) -> "CandidateEvaluator":
        """This evaluator with another step, logging or stepped coordinates, or another hold (the
        structure is re-tabulated from its reduced model; grids and modes must stay)."""
        if (settings.grid, settings.flex_grid, settings.modes) != (self.settings.grid, self.settings.flex_grid, self.settings.modes):
            raise ValueError("with_settings changes only flex_step, log_every, samples, stepped and reference_flex_dt")
        return self._variant(settings, self.tables.flex.reduced, self.hold if hold is None else float(hold))

    def with_stiffness_scaled(self, factor: float) -> "CandidateEvaluator":
        """This evaluator with every stiffness of the structure times ``factor`` and every damping
        matrix kept (frequencies times sqrt(factor)); the Ritz basis and the rigid tables are
        reused (:meth:`weld_robot.along_path.reduced.ReducedPath.scaled`)."""
        return self._variant(self.settings, self.tables.flex.reduced.scaled(factor), self.hold)

    @property
    def length(self) -> float:
        return self.path.length

    @property
    def modes(self) -> ModesAlongPath:
        """The structure's first two frequencies along the path (the path tables') and the first
        mode's damping at mid-path: what the structure-aware laws are tuned to."""
        flex = self.tables.flex
        return ModesAlongPath(flex.s, flex.frequencies_hz[:, 0], flex.frequencies_hz[:, 1], flex.first_mode_damping)

    def law(self, name: str, v_max=None, a_max=None, j_max=None, duration=None) -> PiecewiseProfile:
        """The law ``name`` on this seam (weld_robot.trajectory.families), tuned to this
        structure's modes where the law needs them."""
        return make_law(name, self.path.length, v_max, a_max, j_max, duration, modes=self.modes)

    def law_at(self, name: str, x) -> PiecewiseProfile:
        """The law of family ``name`` at its optimisation variables x (v_max, a_max, j_max, or
        a duration)."""
        return family(name).at(x, self.path.length, modes=self.modes)

    def fast_diagram(self, laws: list[PiecewiseProfile], export_ports: bool = True):
        """The fast candidate diagram of a batch of laws (``export_ports``: with every logged
        quantity as an output port, for a diagram that embeds it)."""
        return build_candidate_diagram(laws=laws, tables=self.tables, hold=self.hold,
                                       log_every=self.settings.log_every, samples=self.settings.samples,
                                       export_ports=export_ports, ringing=self.settings.ringing,
                                       moments=self.settings.eq57_integrals)

    def reference_diagram(self, law: PiecewiseProfile):
        return build_reference_diagram(law=law, dyn=self.dyn, path=self.path, q_start=self.q_start,
                                       flex_model=self.flex_model, config=self.simulation,
                                       hold=self.hold, flex_dt=self.settings.reference_flex_dt)

    def time_optimal_bound(self) -> TimeOptimalBound:
        """The seam's minimum rest-to-rest time under Eq 58's joint speed, acceleration and motor
        torque limits (no jerk limit): the bound every timing law is measured against."""
        r, lim = self.tables.rigid, self.task.limits
        return time_optimal_bound(r.s, r.q1, r.q2, r.tau_a, r.tau_b, r.tau_d, r.tau_g,
                                  *(np.asarray(x, float) for x in (lim.velocity, lim.acceleration, lim.torque)))

    def simulate(self, laws: list[PiecewiseProfile], reference: bool = False) -> list[CandidateRecord]:
        """Records of the laws over their motion and the hold after it (the reference diagram
        takes one law at a time).  ValueError when a law's acceleration jumps and the dynamic
        compensation would step the commanded joints."""
        if self.feedforward is not None:
            for law in laws:
                self.feedforward.check_law(law)
        if reference:
            out = []
            for law in laws:
                ld = self.reference_diagram(law)
                with progress_bar(round(ld.t_end, 3), "reference diagram", "s") as bar:
                    t, logs = simulate(ld, monitor=lambda now: bar.update(round(now, 3) - bar.n))
                out += records_from_logs(t, logs, [law], [law.duration + self.hold])
            return out
        ld = self.fast_diagram(laws, export_ports=False)      # the loggers are all a batch needs
        t, logs = simulate(ld)
        records = records_from_logs(t, logs, laws, [law.duration + self.hold for law in laws], self.settings.samples)
        if self.settings.drive_step > 0:         # the drives densely, whatever the structure's pieces
            td, motion = drive_samples(self.tables.rigid, LawBatch(laws), self.settings.drive_step)
            records = [dc.replace(rec, drives=DriveSamples(td[c], *np.moveaxis(motion[c], 1, 0)))
                       for c, rec in enumerate(records)]
        if self.feedforward is not None:         # the tables' rigid motion is q(s): add the joints' D u
            records = [dc.replace(self.feedforward.add_to(rec, law),
                                  drives=None if rec.drives is None else self.feedforward.add_to(rec.drives, law))
                       for rec, law in zip(records, laws)]
        return records

    def evaluate_batch(self, laws: list[PiecewiseProfile], reference: bool = False
                       ) -> list[tuple[Metrics, CandidateRecord]]:
        """(metrics, record) of each law; RuntimeError when a simulation gives non-finite values."""
        out = []
        for rec in self.simulate(laws, reference):
            rec.check_finite()
            out.append((self.score(rec), rec))
        return out

    def evaluate(self, law: PiecewiseProfile, reference: bool = False) -> tuple[Metrics, CandidateRecord]:
        """(metrics, record) of one law."""
        return self.evaluate_batch([law], reference)[0]

    def score(self, record: CandidateRecord) -> Metrics:
        """Objectives, constraints and vibration metrics of a record (this task's limits)."""
        return score(record, self.limits, self.correction(record.s), self.dynamic_correction(record))


def check_followable(task: Task, tables: PathTables) -> None:
    """ValueError when even the slowest candidate (cruising at the lower bound of v_max) would
    need a joint speed or acceleration beyond the limits somewhere along the seam: no timing in
    the bounds could follow it (a weave too fine or too wide, a corner too tight)."""
    v = float(task.lower[0])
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
            raise ValueError(f"{task.scenario.source}: {what}: cruising at the slowest v_max (bounds.lower[0] = "
                             f"{v} m/s) joint {j + 1} needs {need[k, j]:.3g} {unit} at s = {r.s[k]:.4g} m "
                             f"(limits.{name}[{j}] = {limit[j]}): the limits cannot follow it")

"""Evaluate candidate timings along the weld path: build their diagram, simulate, score."""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.evaluation.objectives import JointLimits, score
from weld_robot.evaluation.path_tables import PathTables, path_tables
from weld_robot.evaluation.record import CandidateRecord, records_from_logs
from weld_robot.flex.model import FlexModel
from weld_robot.robot.dynamics import weld_robot_dynamics
from weld_robot.robot.params import RobotParams, load_params
from weld_robot.systems.config import SimulationConfig, load_simulation_config
from weld_robot.systems.diagrams import (build_candidate_diagram, build_reference_diagram,
                                         log_end_time, simulate)
from weld_robot.trajectory.profiles import PiecewiseProfile, make_law
from weld_robot.trajectory.task import task_arc


@dc.dataclass(frozen=True)
class EvaluatorSettings:
    """Fidelity of the fast candidate diagram (picklable; workers build their own evaluator)."""
    flex_step: float = 0.005     # s, step of the reduced structure
    grid: int = 401              # rigid path-table points
    flex_grid: int = 41          # structure path-table points
    modes: int = 10              # modes per configuration in the Ritz basis
    reference_flex_dt: float = 1e-3  # s, Newmark step of the reference diagram
    log_every: int = 2           # the fast diagram logs every log_every steps


class CandidateEvaluator:
    """Holds the robot, the path and its tables; evaluates laws by simulating their diagram.

    Args:
        params: robot parameters (default models/params.yaml).
        config: simulation settings (default models/simulation.yaml).
        settings: fidelity of the fast diagram.
    """

    def __init__(self, params: RobotParams | None = None, config: SimulationConfig | None = None,
                 settings: EvaluatorSettings = EvaluatorSettings()) -> None:
        self.params = load_params() if params is None else params
        self.config = load_simulation_config() if config is None else config
        self.settings = settings
        self.dyn = weld_robot_dynamics(self.params)
        self.path = task_arc(self.dyn)
        self.q_start = self.params.task.q_start
        self.flex_model = FlexModel(self.dyn)
        self.tables: PathTables = path_tables(
            self.dyn, self.path, self.q_start, self.flex_model, grid=settings.grid,
            flex_grid=settings.flex_grid, flex_step=settings.flex_step, modes=settings.modes)
        lim = self.params.limits
        n = self.dyn.n
        self.limits = JointLimits(np.radians(lim.position_deg), np.full(n, lim.velocity),
                                  np.full(n, lim.acceleration), np.array(lim.torque))

    @property
    def length(self) -> float:
        return self.path.length

    def law(self, name: str, v_max=None, a_max=None, j_max=None, duration=None) -> PiecewiseProfile:
        return make_law(name, self.path.length, v_max, a_max, j_max, duration)

    def fast_diagram(self, laws: list[PiecewiseProfile]):
        return build_candidate_diagram(laws=laws, tables=self.tables, hold=self.config.hold,
                                       log_every=self.settings.log_every)

    def reference_diagram(self, law: PiecewiseProfile):
        return build_reference_diagram(law=law, dyn=self.dyn, path=self.path, q_start=self.q_start,
                                       flex_model=self.flex_model, config=self.config,
                                       flex_dt=self.settings.reference_flex_dt)

    def simulate(self, laws: list[PiecewiseProfile], reference: bool = False) -> list[CandidateRecord]:
        """Records of the laws over their motion and the hold after it (the reference diagram
        takes one law at a time)."""
        if reference:
            out = []
            for law in laws:
                ld = self.reference_diagram(law)
                t, logs = simulate(ld)
                out += records_from_logs(t, logs, [law.duration], [ld.t_end])
            return out
        ld = self.fast_diagram(laws)
        t, logs = simulate(ld)
        ends = [log_end_time(law.duration, self.config.hold, ld.period) for law in laws]
        return records_from_logs(t, logs, [law.duration for law in laws], ends)

    def evaluate_batch(self, laws: list[PiecewiseProfile], reference: bool = False
                       ) -> list[tuple[dict, CandidateRecord]]:
        """(metrics, record) of each law; RuntimeError when a simulation gives non-finite values."""
        out = []
        for rec in self.simulate(laws, reference):
            rec.check_finite()
            out.append((self.score(rec), rec))
        return out

    def score(self, record: CandidateRecord) -> dict:
        """Objectives, constraints and vibration metrics of a record (this robot's limits)."""
        return score(record, self.limits)

    def evaluate(self, law: PiecewiseProfile, reference: bool = False) -> tuple[dict, CandidateRecord]:
        """(metrics, record) of one law."""
        return self.evaluate_batch([law], reference)[0]

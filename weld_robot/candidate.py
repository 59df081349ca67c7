"""Evaluate one candidate timing along the weld arc: build its diagram, simulate, score."""
from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

from weld_robot.config import SimulationConfig, load_simulation_config
from weld_robot.dynamics import RobotDynamics
from weld_robot.flex.model import FlexModel
from weld_robot.objectives import score
from weld_robot.params import RobotParams, load_params
from weld_robot.path_tables import PathTables
from weld_robot.profiles import PiecewiseProfile, make_law
from weld_robot.report import task_arc
from weld_robot.systems.diagram import build_candidate_diagram, simulate_candidate


@dc.dataclass(frozen=True)
class EvaluatorSettings:
    """Fidelity of the fast candidate diagram (picklable; workers build their own evaluator)."""
    flex_step: float = 0.005     # s, step of the reduced structure (halving it moves Ob3 < 0.2 %)
    grid: int = 401              # rigid path-table points
    flex_grid: int = 41          # structure path-table points
    modes: int = 10              # modes per configuration in the Ritz basis
    reference_flex_dt: float = 1e-3  # s, Newmark step of the reference diagram
    log_every: int = 2           # the fast diagram logs every log_every steps (10 ms)


class CandidateEvaluator:
    """Holds the robot, the arc and its path tables; evaluates laws by simulating their diagram.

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
        self.dyn = RobotDynamics(self.params)
        self.path = task_arc(self.dyn)
        self.tables = PathTables(self.dyn, self.path, self.params.task.q_start, grid=settings.grid,
                                 flex_grid=settings.flex_grid, flex_step=settings.flex_step,
                                 modes=settings.modes)
        self._flex_model = None

    @property
    def length(self) -> float:
        return self.path.length

    def law(self, name: str, v_max=None, a_max=None, j_max=None, duration=None) -> PiecewiseProfile:
        return make_law(name, self.path.length, v_max, a_max, j_max, duration)

    def flex_model(self) -> FlexModel:
        if self._flex_model is None:
            self._flex_model = FlexModel(self.dyn)
        return self._flex_model

    def diagram(self, law: PiecewiseProfile, reference: bool = False):
        return build_candidate_diagram(law=law, dyn=self.dyn, path=self.path, config=self.config,
                                       tables=self.tables, reference=reference,
                                       flex_model=self.flex_model() if reference else None,
                                       flex_dt=self.settings.reference_flex_dt,
                                       log_every=self.settings.log_every)

    def simulate(self, law: PiecewiseProfile, reference: bool = False) -> dict[str, np.ndarray]:
        """Logs of the candidate diagram over the motion and the residual window."""
        cd = self.diagram(law, reference)
        step = (self.settings.reference_flex_dt if reference
                else self.settings.flex_step * self.settings.log_every)
        t_end = step * math.ceil((law.duration + self.config.hold) / step - 1e-9)
        logs = simulate_candidate(cd, t_end)
        x = logs.pop("state")
        logs["q"], logs["v"] = x[:, :6], x[:, 6:]
        logs["a"] = logs.pop("acceleration")
        logs["tau_motor"] = logs.pop("motor_torque")
        logs["power"] = logs.pop("motor_power")
        return logs

    def evaluate(self, law: PiecewiseProfile, reference: bool = False) -> tuple[dict, dict]:
        """(metrics, logs) of one law; raises RuntimeError when the simulation gives non-finite values."""
        logs = self.simulate(law, reference)
        for k, v in logs.items():
            if not np.all(np.isfinite(v)):
                raise RuntimeError(f"simulation produced non-finite {k}")
        if reference:
            static = self.tables.static_torch(logs["s"][:, 0], reduced=False)
        else:
            static = self.tables.static_torch(np.interp(logs["t_eps"], logs["t"], logs["s"][:, 0]))
        return score(logs, law.duration, self.params, static), logs

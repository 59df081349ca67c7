"""The weld program's optimisation problem (a pymoo problem that only evaluates, like
:mod:`weld_robot.optimisation.problem`): NSGA-II over the air moves' laws and limits.

Each row x holds, per air move, a law index (into ``families``, the floor of the variable) and
the fractions (k_v, k_a, k_j) of the joints' velocity, acceleration and jerk limits it moves at;
F = (cycle time s with the settle waits, energy J, worst arc-on error mm) and G = Eq 58's four
normalised constraints, each the worst over the air moves (the welds' approach, seam and retract
do not change with x: they are simulated once, in :func:`prepare_program_problem`, and carried as
plain arrays).  Each worker builds the air moves' plans once; a row whose law cannot be built is
scored F = FAILED_F, G = +1 with its reason, and so is one whose torch never settles.  The first
population holds, besides random rows, each law at every air move's torque-holding limits, and
each with Ruckig's move home (which needs no settle) (``seeds``): the corner of the box where the
fastest moves lie, which random rows rarely reach.
"""
from __future__ import annotations

import dataclasses as dc
from typing import Callable

import numpy as np

from weld_robot.along_path.free_decay import FreeResponse
from weld_robot.evaluation.air_laws import SMALLEST, air_law, torque_scale
from weld_robot.evaluation.metrics import CONSTRAINTS
from weld_robot.evaluation.moves import drive_results, ringing_after
from weld_robot.evaluation.program_eval import fixed_motions
from weld_robot.evaluation.program_plan import ProgramPlan, air_tables, make_program_plan
from weld_robot.evaluation.settle import settle
from weld_robot.flex.model import FlexModel
from weld_robot.optimisation.problem import RowsProblem
from weld_robot.scenario import Scenario, SteppingSettings
from weld_robot.task import build_task

FAILED_F = 1e6
#: the laws the optimiser chooses from (robust_double_s takes seconds to build: left out)
PROGRAM_FAMILIES = ("ruckig", "synced_double_s", "synced2_double_s", "zv_double_s", "zvd_double_s")
#: the workers' fast diagram: 80 ms pieces (tests/evaluation/test_program_accuracy.py holds an air move's
#: ringing at its stop to 5 ms pieces')
WORKER_STEPPING = SteppingSettings(flex_step=1.28, samples=16, ringing=False, eq57_integrals=False)
OBJECTIVES = ("cycle_s", "energy_J", "worst_arc_on_mm")


@dc.dataclass(frozen=True)
class ArcData:
    """What an arc start needs of its weld (plain arrays): the static error (3,) m, the approach's
    ringing and duration (s), the tolerance (mm) and the arc-on window (s)."""
    static: np.ndarray
    approach: FreeResponse
    approach_s: float
    tolerance_mm: float
    window_s: float


@dc.dataclass(frozen=True)
class ProgramProblem:
    """One program optimisation, fixed once (picklable): the scenario, the laws chosen from, the
    smallest fraction of a limit, the workers' stepping, the air moves' ends (rad), the joints'
    jerk limits, each weld's arc data, and the welds' motions' total duration (s), energy (J) and
    whether they hold Eq 58."""
    scenario: Scenario
    families: tuple[str, ...]
    lower: float
    stepping: SteppingSettings
    air_ends: tuple
    jerk: np.ndarray
    arcs: tuple[ArcData, ...]
    fixed_s: float
    fixed_J: float
    fixed_feasible: bool
    seeds: tuple = ()          # rows x to start the population from (each law at each move's torque scale)

    @property
    def moves(self) -> int:
        return len(self.air_ends)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) of x: per air move [law index, k_v, k_a, k_j]."""
        lo = np.tile([0.0, self.lower, self.lower, self.lower], self.moves)
        hi = np.tile([len(self.families) - 1e-9, 1.0, 1.0, 1.0], self.moves)
        return lo, hi

    def decode(self, x) -> list[tuple[str, tuple[float, float, float]]]:
        """(law name, scale) per air move of a row x."""
        x = np.asarray(x, float).reshape(self.moves, 4)
        return [(self.families[min(int(np.floor(r[0])), len(self.families) - 1)], tuple(map(float, r[1:]))) for r in x]

    def identity(self) -> dict:
        """What makes two problems the same (a checkpoint's key)."""
        return {"scenario": self.scenario.source, "scenario_sha256": self.scenario.digest(),
                "families": list(self.families), "lower": self.lower, "stepping": dc.asdict(self.stepping)}


def prepare_program_problem(scenario: Scenario, families: tuple[str, ...] = PROGRAM_FAMILIES,
                            program: ProgramPlan | None = None, air_plans: list | None = None,
                            log: Callable[[str], None] | None = None) -> ProgramProblem:
    """The problem of the scenario's program: its plans (or ``program``'s, and ``air_plans`` when
    built), the welds' fixed motions simulated once, and the rows to start from: each law at every
    air move's torque-holding limits (:func:`weld_robot.evaluation.air_laws.torque_scale`)."""
    program = make_program_plan(scenario, log=log) if program is None else program
    air_plans = [program.air_plan(k) for k in range(len(program.welds) + 1)] if air_plans is None else air_plans
    scales = [torque_scale(plan, program.jerk) for plan in air_plans]
    row = lambda laws: np.concatenate([[i + 0.5, *s] for i, s in zip(laws, scales)])
    home = [families.index("ruckig")] if "ruckig" in families else []
    seeds = [row([i] * len(scales)) for i in range(len(families))]
    seeds += [row([i] * (len(scales) - 1) + home) for i in range(len(families)) if home and i != home[0]]
    fixed = fixed_motions(program)
    arcs = tuple(ArcData(f.static_error, f.approach_ringing, f.approach.duration_s, f.moves.spec.arc_on_tolerance_mm,
                         f.window) for f in fixed)
    moves = [m for f in fixed for m in (f.approach, f.weld, f.retract)]
    dwell = sum(f.moves.spec.dwell_start + f.moves.spec.dwell_end for f in fixed)
    return ProgramProblem(scenario, tuple(families), SMALLEST * 2.5, WORKER_STEPPING,
                          tuple((np.array(a), np.array(b)) for a, b in program.air_ends()), program.jerk, arcs,
                          float(sum(m.duration_s for m in moves) + dwell), float(sum(m.energy_J for m in moves)),
                          all(m.feasible for m in moves), tuple(seeds))


_PLANS: dict = {}         # per process: the problem's identity -> its air moves' plans


def worker_air_plans(problem: ProgramProblem) -> list:
    """This process's plans of the problem's air moves (built once per problem)."""
    from weld_robot.evaluation.moves import joint_move_plan
    key = str(problem.identity())
    if key not in _PLANS:
        task = build_task(problem.scenario)
        model = FlexModel(task.dyn, task.structure)
        tables = air_tables(problem.scenario.fidelity.tables.modes)
        _PLANS.clear()
        _PLANS[key] = [joint_move_plan(task, model, a, b, tables, problem.stepping) for a, b in problem.air_ends]
    return _PLANS[key]


def _failed(reason: str) -> dict:
    return {"F": np.full(3, FAILED_F), "G": np.ones(len(CONSTRAINTS)), "status": f"failed: {reason}"}


def evaluate_program_rows(problem: ProgramProblem, X: np.ndarray) -> list[dict]:
    """Score rows X (m, 4 moves) in one batch per air move: per row ``F`` (3,), ``G`` (4,), ``status``."""
    plans = worker_air_plans(problem)
    X = np.atleast_2d(np.asarray(X, float))
    rows = [problem.decode(x) for x in X]
    m = len(X)
    cycle, energy, worst = np.full(m, problem.fixed_s), np.full(m, problem.fixed_J), np.zeros(m)
    G = np.full((m, len(CONSTRAINTS)), -np.inf)
    status = ["ok" if problem.fixed_feasible else "the welds' own motions break Eq 58"] * m
    for k, plan in enumerate(plans):
        laws, ok = [], []
        for r, row in enumerate(rows):
            try:
                laws.append(air_law(plan, row[k][0], row[k][1], problem.jerk))
                ok.append(r)
            except ValueError as err:
                status[r] = f"failed: {err}"
        if not laws:
            continue
        ok = np.array(ok)
        drives = drive_results(plan, laws)
        cycle[ok] += [d["Ob1_s"] for d in drives]
        energy[ok] += [d["Ob2_J"] for d in drives]
        G[ok] = np.maximum(G[ok], [[d["constraints"][c] for c in CONSTRAINTS] for d in drives])
        if k < len(problem.arcs):
            arc = problem.arcs[k]
            st = settle(arc.static, [(arc.approach, 0.0), (ringing_after(plan, laws), arc.approach_s)],
                        arc.tolerance_mm, arc.window_s)
            cycle[ok] += st.wait
            worst[ok] = np.maximum(worst[ok], st.arc_on_mm)
    out = []
    for r in range(m):
        if status[r] != "ok":
            out.append(_failed(status[r].removeprefix("failed: ")))
        elif not np.isfinite(cycle[r]):
            out.append(_failed("the torch never settles on a weld's start"))
        else:
            out.append({"F": np.array([cycle[r], energy[r], worst[r]]), "G": G[r], "status": "ok"})
    return out


class WeldProgramProblem(RowsProblem):
    """Rows x within the problem's bounds, scored by ``evaluate`` (rows -> one dict per row with
    ``F``, ``G``, ``status``); see the module docstring."""

    def __init__(self, problem: ProgramProblem, evaluate: Callable[[np.ndarray], list[dict]] | None = None,
                 **kwargs) -> None:
        super().__init__(problem, (lambda X: evaluate_program_rows(problem, X)) if evaluate is None else evaluate,
                         len(CONSTRAINTS), **kwargs)

"""A weld program as plans: for each weld the approach along the torch's axis onto the seam's
start, the seam at its travel speed and the retract along the axis off its end, each a plan with
the scenario's compensation (the seam minus the torch's predicted sag: the approach ends, and the
retract starts, where the weld's commanded path does); and the air moves in joint space between
them, from ``home`` and back (:func:`weld_robot.evaluation.moves.joint_move_plan`).

    home -air-> approach 1 start -approach-> seam 1 -weld-> end -retract-> ... -air-> home

The approach and retract are straight lines of the program's ``approach`` / ``retract`` length
(m) along the torch's axis (its z, which points at the work), at the start's and the end's
attitude, commanded minus the weld's correction where they meet it (:func:`held_plan`); their
path tables are coarse (a few centimetres of path).  The welds' tables are the
program's ``tables``; the air moves' :func:`air_tables`.
"""
from __future__ import annotations

import dataclasses as dc
import time
from typing import Callable

import numpy as np

from weld_robot.evaluation.moves import joint_move_plan
from weld_robot.along_path.tables import path_tables
from weld_robot.evaluation.compensation import CompensationRecord, StaticCompensation
from weld_robot.evaluation.plan import Plan, correction, law_on, make_plan
from weld_robot.flex.model import FlexModel
from weld_robot.scenario import Scenario, SteppingSettings, TableSettings
from weld_robot.scenario.schema import BoundsSpec, ProgramSpec, WeldSpec
from weld_robot.task import Task, build_task, seam_path
from weld_robot.trajectory.corrected import CorrectedPath
from weld_robot.trajectory.path import Line, PosePath
from weld_robot.trajectory.profile import PiecewiseProfile

JUNCTION_TOLERANCE = 1e-5     # rad: the commanded joints where two of a weld's moves meet


def line_tables(modes: int) -> TableSettings:
    """The path tables of an approach or retract line (a few centimetres: few points)."""
    return TableSettings(grid=21, flex_grid=5, modes=modes)


def air_tables(modes: int) -> TableSettings:
    """The path tables of an air move: a line in joint space, along which q' is constant and the
    structure changes smoothly with the pose (tests/evaluation/test_program_accuracy.py holds the
    ringing at the stop to 401 and 41 points')."""
    return TableSettings(grid=101, flex_grid=21, modes=modes)


@dc.dataclass(frozen=True, eq=False)
class WeldMoves:
    """One weld's approach, seam and retract: their plans and laws (``index`` from 0)."""
    index: int
    spec: WeldSpec
    approach: Plan
    weld: Plan
    retract: Plan
    approach_law: PiecewiseProfile
    weld_law: PiecewiseProfile
    retract_law: PiecewiseProfile

    @property
    def q_in(self) -> np.ndarray:
        """rad, where the approach starts (an air move ends here)."""
        return self.approach.tables.rigid.q[0]

    @property
    def q_out(self) -> np.ndarray:
        """rad, where the retract ends (an air move starts here)."""
        return self.retract.tables.rigid.q[-1]

    @property
    def seam_start(self) -> np.ndarray:
        """m, the seam's start (where the torch must settle)."""
        return self.weld.seam.position(np.array(0.0))

    def junctions(self) -> float:
        """rad, the largest difference of the commanded joints where approach and seam, and seam
        and retract, meet."""
        return float(max(np.abs(self.approach.tables.rigid.q[-1] - self.weld.tables.rigid.q[0]).max(),
                         np.abs(self.weld.tables.rigid.q[-1] - self.retract.tables.rigid.q[0]).max()))


@dc.dataclass(frozen=True, eq=False)
class ProgramPlan:
    """A scenario's program as plans (module docstring): ``home`` (rad), the welds in order, the
    joints' jerk limits (rad/s^3), and how the air moves are tabulated and stepped."""
    task: Task
    flex_model: FlexModel
    spec: ProgramSpec
    home: np.ndarray
    welds: tuple[WeldMoves, ...]
    jerk: np.ndarray
    air_tables: TableSettings
    stepping: SteppingSettings

    @property
    def scenario(self) -> Scenario:
        return self.task.scenario

    def air_ends(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """(q_a, q_b) rad of each air move: home to the first approach, each retract to the next
        approach, the last retract home."""
        stops = [self.home] + [q for w in self.welds for q in (w.q_in, w.q_out)] + [self.home]
        return [(stops[2 * k], stops[2 * k + 1]) for k in range(len(self.welds) + 1)]

    def air_labels(self) -> list[str]:
        n = len(self.welds)
        return [f"air move to weld {k + 1}" if k < n else "air move home" for k in range(n + 1)]

    def air_plan(self, k: int) -> Plan:
        """The plan of air move ``k`` (0: from home)."""
        q_a, q_b = self.air_ends()[k]
        try:
            return joint_move_plan(self.task, self.flex_model, q_a, q_b, self.air_tables, self.stepping)
        except ValueError as err:
            raise self.scenario.error(f"program: {self.air_labels()[k]}: {err}") from None


def _view(s: Scenario, q_seed, speed: float, seam=None) -> Scenario:
    """The scenario as one move of the program sees it: its start (an IK seed), its seam, and a
    slowest speed ``speed`` (m/s) that the plan's followability check holds the move to."""
    return dc.replace(s, robot=dc.replace(s.robot, q_start=tuple(map(float, q_seed))),
                      seam=s.seam if seam is None else seam,
                      bounds=BoundsSpec(lower=(speed, 1.0, 1.0), upper=(2 * speed, 2.0, 2.0)))


def _plan(base: Task, where: str, view: Scenario, path, q_seed, tables: TableSettings,
          stepping: SteppingSettings) -> Plan:
    task = dc.replace(base, scenario=view, path=path, q_start=np.asarray(q_seed, float))
    try:
        return make_plan(task, tables=tables, stepping=stepping)
    except ValueError as err:
        text = base.scenario.unblamed(str(err))                             # the file, said once
        last = where.rsplit(".", 1)[-1] + ": "                # "...seam: seam: the torch pose" said once
        raise base.scenario.error(f"{where}: {text[len(last):] if text.startswith(last) else text}") from None


def _check_joints(base: Task, name: str, q) -> np.ndarray:
    q = np.asarray(q, float)
    arm = base.dyn.arm
    if q.shape != (arm.n,):
        raise base.scenario.error(f"{name} has {q.size} values; the arm has {arm.n} joints")
    bad = np.flatnonzero((q < arm.q_lower) | (q > arm.q_upper))
    if bad.size:
        k = bad[0]
        raise base.scenario.error(f"{name}[{k}] = {q[k]} rad is outside joint {k + 1}'s limits "
                                  f"[{arm.q_lower[k]:.4g}, {arm.q_upper[k]:.4g}] rad")
    return q


def held_plan(base: Task, where: str, view: Scenario, line: PosePath, q_seed, correction: np.ndarray,
              tables: TableSettings, stepping: SteppingSettings) -> Plan:
    """The plan of an approach or retract ``line`` commanded minus one correction (6,) [m; rad]
    all along it: the weld's at the seam's end the line meets, so that the line's commanded end
    is the weld's commanded start exactly (and the torch's static error there the weld's); along
    the line the sag changes a little, which the arc, off there, does not see."""
    s = np.array([0.0, line.length])
    path = CorrectedPath(line, s, np.tile(np.asarray(correction, float), (2, 1)))
    try:
        tabulated = path_tables(base.dyn, path, np.asarray(q_seed, float), FlexModel(base.dyn, base.structure),
                                grid=tables.grid, flex_grid=tables.flex_grid, flex_step=stepping.flex_step,
                                modes=tables.modes, stepped=stepping.stepped)
    except ValueError as err:
        raise base.scenario.error(f"{where}: {err}") from None
    task = dc.replace(base, scenario=view, path=line, q_start=np.asarray(q_seed, float))
    flex = tabulated.flex
    c = np.tile(np.asarray(correction, float), (len(flex.s), 1))
    record = StaticCompensation.of(view.compensation.plan_stiffness_scale, [0.0], 1.0, flex.static_full, c, len(flex.s))
    return Plan(task, FlexModel(base.dyn, base.structure), path, tabulated.rigid.q[0], tabulated, tables, stepping,
                CompensationRecord("static", record))


def weld_task(base: Task, k: int) -> Task:
    """The task of weld ``k``'s seam (from 0): the scenario as the weld sees it, its seam's path
    from the weld's start pose.

    Raises:
        ValueError: a start outside the joint limits, a seam the arm cannot follow.
    """
    s = base.scenario
    w = s.program.welds[k]
    where = f"program.welds[{k}]"
    start = _check_joints(base, f"{where}.start", w.start)
    view = _view(s, start, w.travel_speed, w.seam)
    try:
        seam = seam_path(view, base.dyn, start)
    except ValueError as err:
        raise s.error(f"{where}.{err}") from None
    return dc.replace(base, scenario=view, path=seam, q_start=start)


def weld_moves(base: Task, k: int, w: WeldSpec, stepping: SteppingSettings) -> WeldMoves:
    """Weld ``k``'s approach, seam and retract planned and timed (module docstring)."""
    s, p = base.scenario, base.scenario.program
    where = f"program.welds[{k}]"
    seam_task = weld_task(base, k)
    start, view, seam = seam_task.q_start, seam_task.scenario, seam_task.path
    weld = _plan(base, f"{where}.seam", view, seam, start, p.tables, stepping)
    lines = line_tables(p.tables.modes)
    line = p.lines
    R0, R1 = seam.rotation(0.0), seam.rotation(seam.length)
    p0, p1 = seam.position(np.array(0.0)), seam.position(np.array(seam.length))
    approach_path = PosePath([Line(p0 - w.approach * R0[:, 2], p0)], R0)
    retract_path = PosePath([Line(p1, p1 - w.retract * R1[:, 2])], R1)
    c0, c1 = correction(weld, np.array([0.0, seam.length]))
    approach = held_plan(base, f"{where}.approach", _view(s, start, line.v_max), approach_path, start, c0,
                         lines, stepping)
    retract = held_plan(base, f"{where}.retract", _view(s, weld.tables.rigid.q[-1], line.v_max), retract_path,
                        weld.tables.rigid.q[-1], c1, lines, stepping)
    laws = []
    for name, plan, law, v, a, j in (("approach", approach, line.law, line.v_max, line.a_max, line.j_max),
                                     ("seam", weld, p.ramp.law, w.travel_speed, p.ramp.a_max, p.ramp.j_max),
                                     ("retract", retract, line.law, line.v_max, line.a_max, line.j_max)):
        try:
            laws.append(law_on(plan, law, v, a, j))
        except ValueError as err:
            raise s.error(f"{where}.{name}: {err}") from None
    moves = WeldMoves(k, w, approach, weld, retract, *laws)
    if moves.junctions() > JUNCTION_TOLERANCE:
        raise s.error(f"{where}: the approach, seam and retract meet {moves.junctions():.3g} rad apart "
                      f"(more than {JUNCTION_TOLERANCE} rad)")
    return moves


def make_program_plan(scenario: Scenario | Task, stepping: SteppingSettings | None = None,
                      log: Callable[[str], None] | None = None) -> ProgramPlan:
    """The plans of the scenario's program (module docstring); ``stepping`` the fast diagram's
    (default the scenario's ``fidelity.stepping``).

    Raises:
        ValueError: no program, or a move the arm cannot make (one line naming the field).
    """
    base = scenario if isinstance(scenario, Task) else build_task(scenario)
    s = base.scenario
    if s.program is None:
        raise s.error("has no program: section (weld_robot/scenario/program_checks.py shows one)")
    p = s.program
    stepping = s.fidelity.stepping if stepping is None else stepping
    home = _check_joints(base, "program.home", p.home)
    jerk = np.asarray(s.limits.jerk, float)
    if jerk.shape != (base.dyn.n,):
        raise s.error(f"limits.jerk has {jerk.size} values; the arm has {base.dyn.n} joints")
    welds = []
    for k, w in enumerate(p.welds):
        t0 = time.time()
        welds.append(weld_moves(base, k, w, stepping))
        if log is not None:
            log(f"weld {k + 1}: approach, seam ({welds[-1].weld.length:.4g} m) and retract planned in {time.time() - t0:.1f} s")
    return ProgramPlan(base, FlexModel(base.dyn, base.structure), p, home, tuple(welds), jerk,
                       air_tables(s.fidelity.tables.modes), stepping)

"""A weld program's moves on the fast diagram: a joint-space move as a plan, what a batch of laws
leaves ringing at its stop, and what the drives do along it.

* :func:`joint_move_plan`: the plan of a straight joint-space move (its path tables from q(s)
  directly, :mod:`weld_robot.along_path.joint_tables`): every law family, the fast and the
  reference diagram apply to it as to a seam.
* :func:`stop_states`: the structure's state of each law at its own stop, from one run of the fast
  diagram with every law delayed to end at one instant (a step boundary); with
  :func:`weld_robot.along_path.free_decay.free_response` the torch's ringing after the stop in
  closed form, for any wait.
* :func:`drive_results`: Eq 56's energy and Eq 58's constraints of each law from the drives'
  dense samples (:func:`weld_robot.along_path.rigid.drive_samples`), which need no structure.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.analysis import Simulator

from weld_robot.along_path.free_decay import FreeResponse, free_response
from weld_robot.along_path.joint_tables import joint_path_tables
from weld_robot.along_path.rigid import drive_samples
from weld_robot.evaluation.objectives import drive_metrics
from weld_robot.evaluation.plan import Plan
from weld_robot.evaluation.record import DriveSamples
from weld_robot.evaluation.simulate import fast_diagram
from weld_robot.flex.model import FlexModel
from weld_robot.scenario import SteppingSettings, TableSettings
from weld_robot.task import Task
from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.joint_path import JointLine
from weld_robot.trajectory.profile import PiecewiseProfile
from weld_robot.trajectory.sequence import delayed

DRIVE_STEP = 0.04        # s: the drives' sampling when the stepping leaves it to the pieces (drive_step 0)


def joint_move_plan(task: Task, flex_model: FlexModel, q_a, q_b, tables: TableSettings,
                    stepping: SteppingSettings) -> Plan:
    """The plan of the straight joint-space move from q_a to q_b (rad) on ``task``'s robot and
    structure (its limits, its scenario's settings): path tables at ``tables``' grids, stepped
    for ``stepping``.  ValueError for a move of no length or off the joints' limits."""
    line = JointLine(task.dyn.arm, q_a, q_b)
    path_tables = joint_path_tables(task.dyn, line, flex_model, grid=tables.grid, flex_grid=tables.flex_grid,
                                    flex_step=stepping.flex_step, modes=tables.modes, stepped=stepping.stepped)
    moved = dc.replace(task, path=line, q_start=line.q_a)
    return Plan(moved, flex_model, line, line.q_a, path_tables, tables, stepping)


def stop_states(plan: Plan, laws: list[PiecewiseProfile]) -> np.ndarray:
    """The structure's state (N, 3m) of each law at its own stop ([d; y'; y_s] of the plan's
    structure tables): the fast diagram run once with every law delayed to end at the first
    step boundary at or after the longest's end, each starting at rest."""
    flex = plan.tables.flex
    step = flex.step
    T = np.array([law.duration for law in laws])
    t_end = step * max(1.0, float(np.ceil(T.max() / step - 1e-9)))
    shifted = [delayed(law, t_end - law.duration) for law in laws]
    quiet = dc.replace(plan, stepping=dc.replace(plan.stepping, ringing=False, log_every=1))
    ld = fast_diagram(quiet, shifted, hold=0.0, export_ports=False)
    sim = Simulator(ld.diagram)
    sim.Initialize()
    sim.AdvanceTo(t_end + 0.5 * step)          # past the update at t_end, wherever its rounding puts it
    system = ld.diagram.GetSubsystemByName("flexible_structure")
    ctx = system.GetMyContextFromRoot(sim.get_context())
    t_last = ctx.get_discrete_state(2).get_value()[0]
    if abs(t_last - t_end) > 1e-6 * step:
        raise RuntimeError(f"the structure's last update was at {t_last} s, not at the laws' common stop {t_end} s")
    return ctx.get_discrete_state(0).get_value().reshape(len(laws), 3 * flex.r).copy()


def ringing_after(plan: Plan, laws: list[PiecewiseProfile]) -> FreeResponse:
    """The torch's ringing after each law's stop at the plan's path end (closed form)."""
    return free_response(plan.tables.flex, stop_states(plan, laws))


def drive_results(plan: Plan, laws: list[PiecewiseProfile]) -> list[dict]:
    """Per law, the drives' energy (Eq 56) and Eq 58's constraints over its motion
    (:func:`weld_robot.evaluation.objectives.drive_metrics`'s fields) and its duration
    ``Ob1_s``."""
    spacing = plan.stepping.drive_step if plan.stepping.drive_step > 0 else DRIVE_STEP
    t, motion = drive_samples(plan.tables.rigid, LawBatch(laws), spacing)
    out = []
    for c, law in enumerate(laws):
        drives = DriveSamples(t[c], *np.moveaxis(motion[c], 1, 0))
        out.append({"Ob1_s": float(law.duration)} | drive_metrics(drives, plan.limits))
    return out

"""Laws on a plan: their diagrams built, simulated into records, and scored.

* :func:`simulate` runs a batch of laws through the fast candidate diagram (in lockstep), or
  each through the reference diagram, into :class:`~weld_robot.evaluation.record.CandidateRecord`\\ s;
* :func:`score` turns a record into typed :class:`~weld_robot.evaluation.metrics.Metrics` against
  the plan's limits and what it compensated;
* :func:`evaluate` does both.

The hold after the stop is the scenario's (``simulation.hold``) unless given.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.along_path.rigid import drive_samples
from weld_robot.evaluation.metrics import Metrics
from weld_robot.evaluation.objectives import metrics_of
from weld_robot.evaluation.plan import Plan, correction, dynamic_correction
from weld_robot.evaluation.record import CandidateRecord, DriveSamples, records_from_logs
from weld_robot.progress import progress_bar
from weld_robot.systems.diagrams import LoggedDiagram, build_candidate_diagram, build_reference_diagram, run_diagram
from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.profile import PiecewiseProfile

def _hold(plan: Plan, hold: float | None) -> float:
    hold = plan.scenario.simulation.hold if hold is None else float(hold)
    if not hold >= 0:
        raise ValueError(f"hold = {hold} s must be >= 0")
    return hold


def fast_diagram(plan: Plan, laws: list[PiecewiseProfile], hold: float | None = None,
                 export_ports: bool = True) -> LoggedDiagram:
    """The fast candidate diagram of a batch of laws on the plan (``export_ports``: with every
    logged quantity as an output port, for a diagram that embeds it)."""
    st = plan.stepping
    return build_candidate_diagram(laws=laws, tables=plan.tables, hold=_hold(plan, hold), log_every=st.log_every,
                                   samples=st.samples, export_ports=export_ports, ringing=st.ringing,
                                   moments=st.eq57_integrals)


def reference_diagram(plan: Plan, law: PiecewiseProfile, hold: float | None = None) -> LoggedDiagram:
    """The reference diagram of one law on the plan: every stage simulated."""
    sim = plan.scenario.simulation
    return build_reference_diagram(law=law, dyn=plan.dyn, path=plan.path, q_start=plan.q_start,
                                   flex_model=plan.flex_model, config=sim, hold=_hold(plan, hold),
                                   flex_dt=sim.reference_flex_dt, velocity_limit=plan.limits.velocity)


def _reference_records(plan: Plan, laws: list[PiecewiseProfile], hold: float) -> list[CandidateRecord]:
    out = []
    for law in laws:
        ld = reference_diagram(plan, law, hold)
        with progress_bar(round(ld.t_end, 3), "reference diagram", "s") as bar:
            t, logs = run_diagram(ld, monitor=lambda now: bar.update(round(now, 3) - bar.n))
        out += records_from_logs(t, logs, [law], [law.duration + hold])
    return out


def simulate(plan: Plan, laws: list[PiecewiseProfile], *, hold: float | None = None,
             reference: bool = False) -> list[CandidateRecord]:
    """Records of the laws over their motion and the hold after it (the reference diagram takes
    one law at a time).  ValueError when a law's acceleration jumps and the dynamic compensation
    would step the commanded joints."""
    hold = _hold(plan, hold)
    if plan.feedforward is not None:
        for law in laws:
            plan.feedforward.check_law(law)
    if reference:
        return _reference_records(plan, laws, hold)
    t, logs = run_diagram(fast_diagram(plan, laws, hold, export_ports=False))   # the loggers are all a batch needs
    records = records_from_logs(t, logs, laws, [law.duration + hold for law in laws], plan.stepping.samples)
    if plan.stepping.drive_step > 0:         # the drives densely, whatever the structure's pieces
        td, motion = drive_samples(plan.tables.rigid, LawBatch(laws), plan.stepping.drive_step)
        records = [dc.replace(rec, drives=DriveSamples(td[c], *np.moveaxis(motion[c], 1, 0)))
                   for c, rec in enumerate(records)]
    if plan.feedforward is not None:         # the tables' rigid motion is q(s): add the joints' D u
        ff = plan.feedforward
        records = [dc.replace(ff.add_to(rec, law), drives=None if rec.drives is None else ff.add_to(rec.drives, law))
                   for rec, law in zip(records, laws)]
    return records


def score(record: CandidateRecord, plan: Plan) -> Metrics:
    """Objectives, constraints, vibration metrics and the torch path error of a record, against
    the plan's limits and what it compensated."""
    return metrics_of(record, plan.limits, correction(plan, record.s), dynamic_correction(plan, record))


def evaluate(plan: Plan, laws: list[PiecewiseProfile], *, hold: float | None = None,
             reference: bool = False) -> list[tuple[Metrics, CandidateRecord]]:
    """(metrics, record) of each law; RuntimeError when a simulation gives non-finite values."""
    out = []
    for rec in simulate(plan, laws, hold=hold, reference=reference):
        rec.check_finite()
        out.append((score(rec, plan), rec))
    return out

"""A weld program evaluated on the fast diagram: its welds' fixed motions once, its air moves for
any choice of laws, the settle wait before every arc, and the timeline they make.

    air move -> approach -> settle wait -> dwell (arc on) -> weld -> dwell -> retract -> air move ...

* :func:`fixed_motions`: each weld's approach, seam and retract (their laws do not change):
  energy and Eq 58 from their records, the torch's path error over the weld, the static error at
  the seam's start and the ringing each leaves at its stop.
* :func:`air_outcomes`: a batch of laws on one air move: the drives (Eq 56, Eq 58) and the ringing
  left at the stop (:mod:`weld_robot.evaluation.moves`).
* :func:`arc_start`: the settle wait and the arc-on error at a weld's start
  (:func:`weld_robot.evaluation.settle.settle`).
* :func:`assemble`: one program's timeline (its cycle time is the sum of its parts), energy,
  feasibility and arc starts.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.along_path.free_decay import FreeResponse
from weld_robot.evaluation.metrics import describe_constraint
from weld_robot.evaluation.moves import drive_results, ringing_after
from weld_robot.evaluation.plan import Plan, commanded_correction, correction
from weld_robot.evaluation.program_plan import ProgramPlan, WeldMoves
from weld_robot.evaluation.settle import HORIZON, Settle, settle
from weld_robot.evaluation.simulate import evaluate
from weld_robot.trajectory.profile import PiecewiseProfile


@dc.dataclass(frozen=True)
class MoveResult:
    """One motion of the program: its kind (air | approach | weld | retract), label, law,
    duration (s), energy (J, Eq 56), Eq 58 (feasible, the binding constraint in words), the
    fractions of the joint limits an air move ran at, and a weld's path error (mm, its own
    record's: Metrics.path_error)."""
    kind: str
    label: str
    law: str
    duration_s: float
    energy_J: float
    feasible: bool
    binding: str
    scale: tuple | None = None
    path_error: dict | None = None


@dc.dataclass(frozen=True, eq=False)
class WeldFixed:
    """What a weld's approach, seam and retract do (simulated once): their results, the ringing
    the approach and the retract leave at their stops, the static error at the seam's start (3,)
    m, the weld's own path error e(t) (m, 3) m at its record's times t (m,) s, and the arc-on
    error's window (s)."""
    moves: WeldMoves
    approach: MoveResult
    weld: MoveResult
    retract: MoveResult
    approach_ringing: FreeResponse
    retract_ringing: FreeResponse
    static_error: np.ndarray
    weld_t: np.ndarray
    weld_error: np.ndarray
    window: float


def _result(kind: str, label: str, law_name: str, metrics: dict, scale=None, path_error=None) -> MoveResult:
    g, worst = metrics["constraints"], metrics["constraint_worst"]
    name = max(g, key=g.get)
    return MoveResult(kind, label, law_name, float(metrics["Ob1_s"]), float(metrics["Ob2_J"]), bool(metrics["feasible"]),
                      describe_constraint(name, g[name], worst[name]), scale, path_error)


def _metrics(plan: Plan, law: PiecewiseProfile):
    m, rec = evaluate(plan, [law], hold=0.0)[0]
    return m, rec, {"Ob1_s": m.Ob1_s, "Ob2_J": m.Ob2_J, "constraints": m.constraints,
                    "constraint_worst": m.constraint_worst, "feasible": m.feasible}


def fixed_motions(program: ProgramPlan) -> list[WeldFixed]:
    """Each weld's approach, seam and retract simulated (module docstring)."""
    out = []
    lines = program.spec.lines.law
    for w in program.welds:
        k = w.index + 1
        _, _, ma = _metrics(w.approach, w.approach_law)
        mw, rec, mw_d = _metrics(w.weld, w.weld_law)
        _, _, mr = _metrics(w.retract, w.retract_law)
        L = w.approach.length
        static = w.approach.tables.flex.torch_static[-1, :3] - correction(w.approach, np.array([L]))[0, :3]
        error = (rec.torch_total - commanded_correction(w.weld, rec))[:, :3]
        during = rec.t <= rec.duration + 1e-9
        f1 = float(w.weld.tables.flex.frequencies_hz[0, 0])
        out.append(WeldFixed(w, _result("approach", f"approach {k}", lines, ma),
                             _result("weld", f"weld {k}", program.spec.ramp.law, mw_d, path_error=mw.path_error),
                             _result("retract", f"retract {k}", lines, mr),
                             ringing_after(w.approach, [w.approach_law]), ringing_after(w.retract, [w.retract_law]),
                             static, rec.t[during], error[during], max(w.spec.dwell_start, 1.0 / f1)))
    return out


def air_outcomes(plan: Plan, laws: list[PiecewiseProfile]) -> tuple[list[dict], FreeResponse]:
    """A batch of laws on one air move: per law the drives' results
    (:func:`weld_robot.evaluation.moves.drive_results`), and the ringing each leaves at its stop."""
    return drive_results(plan, laws), ringing_after(plan, laws)


def arc_start(fixed: WeldFixed, air: FreeResponse) -> Settle:
    """The settle wait and arc-on error at the weld's start after air moves leaving ``air``."""
    spec = fixed.moves.spec
    return settle(fixed.static_error, [(fixed.approach_ringing, 0.0), (air, fixed.approach.duration_s)],
                  spec.arc_on_tolerance_mm, fixed.window)


TRACE = 1.5            # s of the distance kept after the arc-on window (the figure's)
TRACE_STEP = 2e-3      # s


@dc.dataclass(frozen=True)
class ArcStart:
    """A weld's start: the wait (s) from the approach's stop until the torch stays within the
    tolerance, the arc-on error (mm) against the tolerance (mm), its window (s), the torch's path
    error over the weld's whole motion with the ringing left at arc on (mm), and its distance from
    the start (mm) over the settle on the grid ``tau`` (s from the approach's stop); ``own_mm``
    the weld's own path error over the same motion, without that ringing (mm)."""
    weld: int
    wait_s: float
    arc_on_mm: float
    tolerance_mm: float
    window_s: float
    path_error_mm: float
    tau: np.ndarray
    distance_mm: np.ndarray
    own_mm: float = float("nan")

    @property
    def within(self) -> bool:
        return bool(self.arc_on_mm <= self.tolerance_mm * (1 + 1e-9))


def _arc(fixed: WeldFixed, air: FreeResponse, s: Settle) -> ArcStart:
    """Weld ``fixed``'s arc start from one candidate's settle, with the weld's path error plus
    the ringing left then (both responses at the weld's samples)."""
    wait = float(s.wait[0])
    ringing = lambda tau: fixed.approach_ringing.at(tau)[0] + air.at(tau + fixed.approach.duration_s)[0]
    tau = np.arange(0.0, min(max(wait + fixed.window, 0.0) + TRACE, HORIZON), TRACE_STEP)
    trace = np.linalg.norm(fixed.static_error + ringing(tau), axis=1) * 1e3
    if not np.isfinite(wait):
        return ArcStart(fixed.moves.index, wait, np.inf, fixed.moves.spec.arc_on_tolerance_mm, fixed.window, np.inf,
                        tau, trace)
    lag = wait + fixed.moves.spec.dwell_start + fixed.weld_t
    error = float(np.linalg.norm(fixed.weld_error + ringing(lag), axis=1).max() * 1e3)
    own = float(np.linalg.norm(fixed.weld_error, axis=1).max() * 1e3)
    return ArcStart(fixed.moves.index, wait, float(s.arc_on_mm[0]), fixed.moves.spec.arc_on_tolerance_mm,
                    fixed.window, error, tau, trace, own)


@dc.dataclass(frozen=True)
class ProgramResult:
    """One program: its motions in order, the timeline (each entry's label, kind, start and
    duration, s), its arc starts, the cycle time (s: the timeline's sum), the energy (J: the
    motions'; at rest the drives do no work), whether every motion holds Eq 58, the worst arc-on
    error (mm) and whether every arc starts within its tolerance; the air moves' laws."""
    moves: tuple[MoveResult, ...]
    timeline: tuple[dict, ...]
    arc_starts: tuple[ArcStart, ...]
    cycle_s: float
    energy_J: float
    feasible: bool
    worst_arc_on_mm: float
    within_tolerance: bool
    air_laws: tuple[PiecewiseProfile, ...]


def assemble(program: ProgramPlan, fixed: list[WeldFixed], air: list[tuple[MoveResult, PiecewiseProfile, FreeResponse]]
             ) -> ProgramResult:
    """The program's timeline from its welds' fixed motions and one result, law and ringing per
    air move (module docstring)."""
    entries, moves, arcs = [], [], []

    def add(label: str, kind: str, duration: float, weld: int | None = None) -> None:
        start = entries[-1]["start_s"] + entries[-1]["duration_s"] if entries else 0.0
        entries.append({"label": label, "kind": kind, "start_s": start, "duration_s": float(duration), "weld": weld})

    for k, (move, _, ringing) in enumerate(air):
        moves.append(move)
        add(move.label, "air", move.duration_s)
        if k == len(fixed):
            break
        f = fixed[k]
        s = arc_start(f, ringing)
        arcs.append(_arc(f, ringing, s))
        moves += [f.approach, f.weld, f.retract]
        add(f.approach.label, "approach", f.approach.duration_s, k)
        add(f"settle wait {k + 1}", "settle", arcs[-1].wait_s, k)
        add(f"dwell at start {k + 1}", "dwell", f.moves.spec.dwell_start, k)
        add(f.weld.label, "weld", f.weld.duration_s, k)
        add(f"dwell at end {k + 1}", "dwell", f.moves.spec.dwell_end, k)
        add(f.retract.label, "retract", f.retract.duration_s, k)
    cycle = float(sum(e["duration_s"] for e in entries))
    worst = max(a.arc_on_mm for a in arcs)
    return ProgramResult(tuple(moves), tuple(entries), tuple(arcs), cycle, float(sum(m.energy_J for m in moves)),
                         all(m.feasible for m in moves), float(worst), all(a.within for a in arcs),
                         tuple(law for _, law, _ in air))


def air_result(label: str, law_name: str, scale, metrics: dict) -> MoveResult:
    """An air move's :class:`MoveResult` from its drives' results."""
    return _result("air", label, law_name, metrics, tuple(float(x) for x in scale))

"""A program's arc starts confirmed on the reference diagram: for each weld, its air move and its
approach as one motion (the joint-space line, then the approach's commanded line: a
:class:`weld_robot.trajectory.joint_path.JoinedPath` timed by one
:class:`weld_robot.trajectory.sequence.Sequence`), tracked by the synchronous controller (CLIK) on
the plant with its drives, the full structure (Newmark) riding on the plant's motion, and held
past the arc's start.

The torch is where the plant's joints put it plus the full structure's elastic displacement,
FK(q_plant) + u_torch, so the tracking loop's own error counts too (reported apart: the torch where
the plant's joints put it minus where the commanded joints do); its distance from the seam's
start after the approach's stop gives the reference's wait (the same definition as the fast
diagram's, :mod:`weld_robot.evaluation.settle`) and its arc-on error over the fast diagram's window
after the fast diagram's arc-on instant (and after its own).  What this checks of the fast
diagram: the reduced structure, the path tables along both moves, the closed-form ringing and the
superposition of the air move's ringing, frozen at the approach's start, with the approach's.
"""
from __future__ import annotations

import time
from typing import Callable

import numpy as np

from weld_robot.evaluation.record import records_from_logs
from weld_robot.evaluation.program_eval import ProgramResult
from weld_robot.evaluation.weld_quality import settling_time
from weld_robot.progress import progress_bar
from weld_robot.systems.diagrams import build_reference_diagram, run_diagram
from weld_robot.trajectory.joint_path import JoinedPath
from weld_robot.trajectory.sequence import Sequence

MARGIN = 0.3       # s held past the fast diagram's arc-on window


def reference_arc_start(study, result: ProgramResult, k: int) -> dict:
    """Weld ``k``'s arc start on the reference diagram against the fast diagram's (module docstring)."""
    program, plan = study.program, study.air_plans[k]
    moves, fast = program.welds[k], result.arc_starts[k]
    air_law = result.air_laws[k]
    law = Sequence([air_law, moves.approach_law])
    path = JoinedPath([plan.path, moves.approach.path])
    hold = fast.wait_s + fast.window_s + MARGIN
    sim = program.scenario.simulation
    t0 = time.time()
    ld = build_reference_diagram(law=law, dyn=program.task.dyn, path=path, q_start=plan.path.q_a,
                                 flex_model=program.flex_model, config=sim, hold=hold, flex_dt=sim.reference_flex_dt)
    with progress_bar(round(ld.t_end, 3), f"reference diagram, weld {k + 1}", "s") as bar:
        t, logs = run_diagram(ld, monitor=lambda now: bar.update(round(now, 3) - bar.n))
    rec = records_from_logs(t, logs, [law], [law.duration + hold])[0]
    arm = program.task.dyn.arm
    ctx = arm.plant.CreateDefaultContext()
    torch = []
    for q in rec.q:
        arm.set_state(ctx, q)
        torch.append(arm.pose(ctx).translation())
    commanded = moves.approach.path.position(np.array(moves.approach.length))    # where the joints should hold the torch
    tracking = np.array(torch) - commanded                                         # the loop's own error, rigid
    e = tracking + commanded + rec.torch_total[:, :3] - moves.seam_start
    tau = rec.t - law.duration                          # from the approach's stop
    after = tau >= -1e-9
    tau = tau[after]
    d, d_track = (np.linalg.norm(x[after], axis=1) * 1e3 for x in (e, tracking))
    wait = settling_time(tau, d, 0.0, fast.tolerance_mm)

    def peak(start: float, x: np.ndarray = d) -> float:
        inside = (tau >= start - 1e-9) & (tau <= start + fast.window_s + 1e-9)
        return float(x[inside].max()) if inside.any() else float("nan")
    ref_on = peak(fast.wait_s)
    return {"weld": k + 1, "air_law": [m for m in result.moves if m.kind == "air"][k].law,
            "fast": {"wait_s": fast.wait_s, "arc_on_error_mm": fast.arc_on_mm},
            "reference": {"wait_s": wait, "arc_on_error_mm_at_the_fast_arc_on": ref_on,
                          "arc_on_error_mm_at_its_own_arc_on": peak(wait) if wait is not None else None,
                          "distance_at_the_approach_stop_mm": float(d[0]),
                          "tracking_error_in_the_window_mm": peak(fast.wait_s, d_track)},
            "arc_on_error_ratio": ref_on / fast.arc_on_mm if fast.arc_on_mm > 0 else None,
            "within_10_percent": bool(abs(ref_on / fast.arc_on_mm - 1) <= 0.10) if fast.arc_on_mm > 0 else None,
            "tolerance_mm": fast.tolerance_mm, "simulated_s": float(ld.t_end), "seconds": time.time() - t0}


def confirm_on_reference(study, which: tuple[str, ...] = ("chosen", "baseline"),
                         log: Callable[[str], None] | None = None) -> dict:
    """Every weld's arc start on the reference diagram, for the chosen program's air moves and
    Ruckig's (``which``); reference.json's content."""
    out = {"definition": __doc__.split("\n\n", 1)[1].strip() if __doc__ else ""}
    for name in which:
        result = getattr(study, name)
        rows = []
        for k in range(len(study.program.welds)):
            rows.append(reference_arc_start(study, result, k))
            if log is not None:
                r = rows[-1]
                log(f"{name} weld {k + 1}: arc-on error {r['fast']['arc_on_error_mm']:.4f} mm fast, "
                    f"{r['reference']['arc_on_error_mm_at_the_fast_arc_on']:.4f} mm reference; wait "
                    f"{r['fast']['wait_s']:.3f} s fast, {r['reference']['wait_s']} s reference ({r['seconds']:.0f} s)")
        out[name] = rows
    return out

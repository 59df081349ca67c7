"""One candidate (Fig 13-17): its metrics as candidate.json and its joint and torch figures."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.evaluation.metrics import COMPONENTS, Metrics
from weld_robot.evaluation.objectives import UNIT
from weld_robot.evaluation.record import CandidateRecord
from weld_robot.reports.files import write_json
from weld_robot.reports.plotting import plot_joint_curves, plt, save


def plot_candidate(rec: CandidateRecord, out_dir: Path, title: str) -> None:
    """joints.png (Fig 13-16 style) and torch_vibration.png (Fig 17 style)."""
    plot_joint_curves(rec.t, {"angle (deg)": np.degrees(rec.q), "speed (rad/s)": rec.v,
                              "acceleration (rad/s$^2$)": rec.a, "motor torque (N m)": rec.motor_torque},
                      out_dir / "joints.png", title=f"{title}: joints (Fig 13-16 style)")
    fig, axs = plt.subplots(2, 3, figsize=(12, 5.5), sharex=True)
    eps = rec.torch_vibration * UNIT
    for i, name in enumerate(COMPONENTS):
        ax = axs[i // 3, i % 3]
        ax.plot(rec.t, eps[:, i])
        ax.axvline(rec.duration, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel(name.replace("_", " (") + ")"); ax.grid(alpha=0.3)
    for ax in axs[1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(f"{title}: torch elastic displacement, motion-induced (Fig 17 style; dotted: stop)")
    fig.tight_layout()
    save(fig, out_dir / "torch_vibration.png")


def candidate_summary(ev: CandidateEvaluator, law, metrics: Metrics, reference: bool = False,
                      extra: dict | None = None) -> dict:
    """What candidate.json holds: the law, the path, the fidelity, whether Eq 58 holds and which
    constraint binds, the duration against the seam's time-optimal bound, and the metrics."""
    bound = ev.time_optimal_bound()
    return ({"law": type(law).__name__, "duration_s": law.duration, "arc_length_m": ev.length,
             "fidelity": "reference" if reference else "fast",
             "feasible_under_eq58": metrics.feasible, "binding_constraint": metrics.binding(),
             "time_optimal_bound_s": bound.duration_s, "duration_over_time_optimal_bound": law.duration / bound.duration_s,
             "time_optimal_binding": list(bound.binding), "compensation": ev.compensation_of(law)}
            | law_details(law) | (extra or {}) | metrics.as_dict())


def law_details(law) -> dict:
    """What a structure-aware law was tuned to (empty for the others)."""
    base = getattr(law, "base", None)
    out = {}
    if hasattr(law, "periods"):
        out["synchronised_jerk_phases"] = {
            "durations_s": law.phases, "whole_periods": law.periods, "sync_error_periods": law.sync_error,
            "frequencies_hz": law.periods / law.phases, "peak_speed_m_s": law.v_lim, "peak_acceleration_m_s2": law.a_lim}
    if hasattr(law, "width"):
        out["averaged_over_s"] = law.width
        out |= law_details(base)
    if hasattr(law, "amplitudes"):
        out["shaper"] = {"amplitudes": law.amplitudes, "delays_s": law.delays}
    return out


def evaluate_and_report(ev: CandidateEvaluator, law, out_dir: str | Path, title: str,
                        reference: bool = False, extra: dict | None = None) -> tuple[dict, CandidateRecord]:
    """Simulate ``law``; write candidate.json, joints.png and torch_vibration.png under ``out_dir``."""
    metrics, rec = ev.evaluate(law, reference=reference)
    summary = candidate_summary(ev, law, metrics, reference, extra)
    out_dir = Path(out_dir)
    write_json(summary, out_dir / "candidate.json")
    plot_candidate(rec, out_dir, title)
    return summary, rec

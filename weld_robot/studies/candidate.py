"""One candidate (Fig 13-17): a law on a plan, simulated and scored, and what candidate.json
holds about it."""
from __future__ import annotations

from weld_robot.evaluation.metrics import Metrics
from weld_robot.evaluation.plan import Plan, compensation_report, time_optimal_bound
from weld_robot.evaluation.record import CandidateRecord
from weld_robot.evaluation.simulate import evaluate


def candidate_summary(plan: Plan, law, metrics: Metrics, reference: bool = False,
                      extra: dict | None = None) -> dict:
    """What candidate.json holds: the law, the path, the fidelity, whether Eq 58 holds and which
    constraint binds, the duration against the seam's time-optimal bound, and the metrics."""
    bound = time_optimal_bound(plan)
    return ({"law": type(law).__name__, "duration_s": law.duration, "arc_length_m": plan.length,
             "fidelity": "reference" if reference else "fast",
             "feasible_under_eq58": metrics.feasible, "binding_constraint": metrics.binding(),
             "time_optimal_bound_s": bound.duration_s, "duration_over_time_optimal_bound": law.duration / bound.duration_s,
             "time_optimal_binding": list(bound.binding), "compensation": compensation_report(plan, law)}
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
    if hasattr(law, "details"):                  # the laws timed under Eq 58: how they were solved
        out |= law.details()
    return out


def evaluate_candidate(plan: Plan, law, reference: bool = False, extra: dict | None = None
                       ) -> tuple[dict, CandidateRecord]:
    """Simulate ``law`` on the plan: candidate.json's content and the record."""
    metrics, rec = evaluate(plan, [law], reference=reference)[0]
    return candidate_summary(plan, law, metrics, reference, extra), rec

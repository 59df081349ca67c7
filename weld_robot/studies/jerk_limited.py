"""The fastest jerk-limited timing of the seam against what a user has today (beyond the paper):
at each jerk limit the fastest feasible dual-S over the fast regime's (v, a) box (by grid), the
jerk-limited time-optimal law, its robust variant, the time-optimal bound without a jerk limit and
a lower bound with it, with the ringing of each and its worst case over a frequency error; and the
duration against j_max (what :mod:`weld_robot.reports.jerk_limited` writes as jerk_limited.json
and jerk_limited.png).

The lower bound: along a fixed path no timing under Eq 58 is faster at any s than the time-optimal
profile sigma(s) (TOPP-RA's, the largest speed the limits allow there, here on its grid), so
sdot <= max sigma; with |jerk| <= j the fastest rest-to-rest motion under a constant speed limit
is the dual-S (Biagiotti & Melchiorri; Ruckig agrees), here with no acceleration limit: its
duration, or the time-optimal bound where that is larger, bounds the jerk-limited minimum time
from below, whatever the method.
"""
from __future__ import annotations

import time

import numpy as np

from weld_robot.evaluation.plan import Plan, law_on, time_optimal_bound
from weld_robot.evaluation.simulate import evaluate
from weld_robot.studies.robustness import insensitivity
from weld_robot.trajectory.path_limits import QUANTITIES, law_ratios
from weld_robot.trajectory.double_s import DoubleS

JERKS = (8.0, 20.0, 50.0)                     # m/s^3: the comparison's jerk limits
SWEEP = (1.0, 2.0, 4.0, 8.0, 13.0, 20.0, 35.0, 50.0, 100.0, 300.0, 1e3, 1e4)    # m/s^3: the figure's
BOX = ((0.05, 0.1), (0.4, 4.0))               # (v_max m/s, a_max m/s^2) lower, upper: compare_laws' fast regime
STEP = (0.0025, 0.05)                          # the grid's spacing in v_max (m/s) and a_max (m/s^2)
FAMILIES = ("double_s", "jerk_limited", "robust_jerk_limited")
KEPT = ("Ob1_s", "Ob2_J", "feasible", "cruise_vibration_rms_mm", "residual_rms_mm", "settling_time_s")


def _grid(length: float, j_max: float, box, step) -> list[tuple[float, float, float]]:
    """(duration s, v_max, a_max) of the dual-S at every point of the grid over the box, fastest
    first."""
    (v0, a0), (v1, a1) = box
    return sorted((DoubleS(0.0, length, v, a, j_max).duration, float(v), float(a))
                  for v in np.arange(v0, v1 + 1e-12, step[0]) for a in np.arange(a0, a1 + 1e-12, step[1]))


def fastest_double_s(plan: Plan, j_max: float, box=BOX, step=STEP, confirm: bool = True) -> dict | None:
    """The fastest dual-S at ``j_max`` over a grid of the (v_max, a_max) box that meets Eq 58:
    the grid's points in ascending duration checked directly against the plan's tables (64
    samples a piece), the first that holds confirmed by the fast diagram (with ``confirm``; the
    next one tried if the diagram finds it breaks a limit).  {v_max, a_max, j_max, duration_s,
    grid_points, checked}, or None when no point holds.  A dual-S whose peak speed is above the
    time-optimal profile's peak by more than 1 % cannot hold (the module docstring) and is passed
    over unchecked."""
    limits, grid = plan.path_limits, _grid(plan.length, j_max, box, step)
    ceiling = 1.01 * float(np.max(limits.warm))                      # the time-optimal profile's peak
    checked = 0
    for duration, v, a in grid:
        law = DoubleS(0.0, plan.length, v, a, j_max)
        if law.v_lim > ceiling:
            continue
        checked += 1
        r = law_ratios(law, limits, per_piece=64)
        if max(r[q] for q in QUANTITIES) > 1:
            continue
        if confirm and not evaluate(plan, [law])[0][0].feasible:
            continue
        return {"v_max": v, "a_max": a, "j_max": float(j_max), "duration_s": float(duration),
                "grid_points": len(grid), "checked": checked}
    return None


def lower_bound(plan: Plan, j_max: float) -> float:
    """s: the larger of the time-optimal bound (no jerk limit) and the duration of the dual-S at
    the time-optimal profile's peak speed with no acceleration limit and jerk j_max (module
    docstring): no timing under Eq 58 with |jerk| <= j_max is faster."""
    limits = plan.path_limits
    peak = float(np.max(limits.warm))                               # the time-optimal profile's
    return max(DoubleS(0.0, plan.length, peak, 1e6, j_max).duration, time_optimal_bound(plan).duration_s)


def _row(m, law) -> dict:
    d = m.as_dict()
    return {k: d.get(k) for k in KEPT} | {"binding_constraint": m.binding(), "duration_s": law.duration}


def at_jerk(plan: Plan, j_max: float, band: float = 0.1) -> dict:
    """The three laws at one jerk limit: their metrics, the robust worst cases over +-band
    (:func:`weld_robot.studies.robustness.insensitivity`), the ratios the comparison asks for and
    what building each law cost."""
    best = fastest_double_s(plan, j_max)
    if best is None:
        raise RuntimeError(f"no dual-S on the grid meets Eq 58 at j_max = {j_max:g} m/s^3")
    laws, cost = {"double_s": law_on(plan, "double_s", best["v_max"], best["a_max"], j_max)}, {}
    for name in FAMILIES[1:]:
        begin = time.perf_counter()
        laws[name] = law_on(plan, name, j_max=j_max)
        cost[name] = time.perf_counter() - begin
    rows = {name: _row(m, law) for (name, law), (m, _) in zip(laws.items(), evaluate(plan, list(laws.values())))}
    robust = insensitivity(plan, laws, band)["laws"]
    base = rows["double_s"]
    for name, row in rows.items():
        r = robust[name]
        row |= {"worst_cruise_mm": r["robust_cruise_worst_mm"], "worst_residual_mm": r["robust_residual_worst_mm"],
                "faster_than_double_s": 1 - row["duration_s"] / base["duration_s"],
                "worst_cruise_over_double_s_nominal": r["robust_cruise_worst_mm"] / base["cruise_vibration_rms_mm"],
                "worst_residual_over_double_s_nominal": r["robust_residual_worst_mm"] / base["residual_rms_mm"]}
        if name in cost:
            row["built_in_s"] = cost[name]
    plain, rob = laws["jerk_limited"], laws["robust_jerk_limited"]
    rows["jerk_limited"] |= {"solves": plain.solution.solves, "rounds": plain.rounds,
                             "largest_limit_ratio": max(plain.ratios[q] for q in QUANTITIES)}
    rows["robust_jerk_limited"] |= {"time_over_jerk_limited": rob.duration / plain.duration - 1, "slack": rob.slack,
                                    "constant_speed_through_weld": rob.constant_speed, "programmes": rob.iterations,
                                    "largest_limit_ratio": max(rob.ratios[q] for q in QUANTITIES)}
    return {"j_max": j_max, "double_s_grid": best, "laws": rows, "lower_bound_s": lower_bound(plan, j_max),
            "band": band}


def sweep(plan: Plan, jerks=SWEEP) -> list[dict]:
    """Duration against j_max: the jerk-limited law, the fastest dual-S on the grid (checked
    directly against the tables) and the lower bound, per j_max.  A dual-S whose jerk is below
    the limit also meets it, and at a high jerk the torque limit can make one at a lower jerk the
    faster: ``double_s_s`` is the fastest over the sweep's jerks up to j_max, ``double_s_jerk``
    the jerk it runs at (m/s^3), ``double_s_at_j_max_s`` the fastest running at j_max itself."""
    out, best_so_far = [], None
    for j in sorted(jerks):
        law = law_on(plan, "jerk_limited", j_max=j)
        best = fastest_double_s(plan, j, confirm=False)
        if best is not None and (best_so_far is None or best["duration_s"] < best_so_far["duration_s"]):
            best_so_far = best
        out.append({"j_max": float(j), "jerk_limited_s": law.duration,
                    "double_s_s": None if best_so_far is None else best_so_far["duration_s"],
                    "double_s_jerk": None if best_so_far is None else best_so_far["j_max"],
                    "double_s_at_j_max_s": None if best is None else best["duration_s"],
                    "lower_bound_s": lower_bound(plan, j), "computed_in_s": law.computed_in_s})
    return out


def compare_jerk(plan: Plan, jerks=JERKS, band: float = 0.1, sweep_jerks=SWEEP) -> dict:
    """What jerk_limited.json holds: the bound, each jerk limit's comparison (:func:`at_jerk`),
    the sweep (:func:`sweep`) and the verdict in words."""
    bound = time_optimal_bound(plan)
    points = [at_jerk(plan, j, band) for j in jerks]
    out = {"time_optimal_bound": {"duration_s": bound.duration_s, "binding": list(bound.binding),
                                  "peak_speed_m_s": float(np.max(bound.sdot))},
           "box": {"lower": list(BOX[0]), "upper": list(BOX[1]), "step": list(STEP)},
           "points": points, "sweep": sweep(plan, sweep_jerks),
           "definitions": {
               "double_s_grid": "the fastest dual-S over the (v_max, a_max) grid at that j_max that meets Eq 58 "
                                "(checked against the tables, confirmed by the fast diagram), running at j_max",
               "sweep": "per j_max: double_s_s the fastest dual-S over the sweep's jerks up to j_max (one at a "
                        "lower jerk meets the limit too), double_s_jerk its jerk, double_s_at_j_max_s the "
                        "fastest at j_max itself (checked against the tables)",
               "lower_bound_s": "the larger of the time-optimal bound and the dual-S at the time-optimal profile's "
                                "peak speed with no acceleration limit: no timing under Eq 58 with |jerk| <= j_max is "
                                "faster",
               "worst_*": f"the largest over the structure's frequencies scaled by 1 + e, e in [-{band}, {band}] "
                          "(5 points), each law tuned to the nominal model"}}
    out["verdict"] = verdict(out)
    return out


def verdict(result: dict) -> str:
    """The comparison in numbers (a paragraph)."""
    b = result["time_optimal_bound"]["duration_s"]
    parts = [f"Time-optimal bound (no jerk limit) {b:.3f} s."]
    for p in result["points"]:
        d, jl, rj = (p["laws"][n] for n in FAMILIES)
        g = p["double_s_grid"]
        parts.append(
            f"At j_max {p['j_max']:g} m/s^3: the fastest feasible dual-S (v {g['v_max']:.4g}, a {g['a_max']:.3g}) takes "
            f"{d['duration_s']:.3f} s, the jerk-limited law {jl['duration_s']:.3f} s ({jl['faster_than_double_s']:.1%} "
            f"faster; {jl['duration_s'] / b:.3f} x the bound; no jerk-limited timing can beat {p['lower_bound_s']:.3f} s, "
            f"{1 - p['lower_bound_s'] / d['duration_s']:.1%} under the dual-S), its robust variant {rj['duration_s']:.3f} s "
            f"(+{rj['time_over_jerk_limited']:.1%}) with worst cruise x{rj['worst_cruise_over_double_s_nominal']:.3f} "
            f"and worst residual x{rj['worst_residual_over_double_s_nominal']:.3f} of the dual-S's nominal over "
            f"+-{p['band']:.0%}.")
    return " ".join(parts)

"""Sec 5.2 / Fig 18: the dual-S scheme B against a quintic of the same duration, plus the dual-S
shaped by ZV/ZVD input shapers tuned to the first mode and the time-optimal dual-S at the upper
bounds (what :mod:`weld_robot.reports.compare` writes as compare.json and fig18_compare.png)."""
from __future__ import annotations

import numpy as np

from weld_robot import paper
from weld_robot.evaluation.plan import Plan, law_on, time_optimal_bound, with_stiffness_scaled
from weld_robot.evaluation.simulate import evaluate
from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.polynomial import Quintic


SWEEP_HZ = tuple(np.round(np.arange(3.0, 12.01, 0.25), 2))   # first modes of the stiffness sweep: the
# residual's ratio oscillates with a period of ~0.75 Hz here (the dual-S's spectral zeros), so a
# coarser grid would alias it


def first_mode_sweep(plan: Plan, b: DoubleS, targets_hz=SWEEP_HZ) -> list[dict]:
    """Scheme B against the quintic of its duration on the structure with every stiffness scaled
    (damping kept) so that the first mode (mid-path) sits at each target: the ratios
    dual-S / quintic of Eq 57 and of the residual vibration after the stop."""
    f1 = plan.tables.flex.first_mode_hz
    out = []
    for target in targets_hz:
        scale = (target / f1) ** 2
        scaled = with_stiffness_scaled(plan, scale)
        (md, _), (mq, _) = evaluate(scaled, [b, Quintic(0.0, plan.length, b.duration)])
        out.append({"first_mode_hz": scaled.tables.flex.first_mode_hz, "stiffness_scale": scale,
                    "Ob3_ratio": md.Ob3_mm / mq.Ob3_mm,
                    "residual_ratio": md.residual_rms_mm / mq.residual_rms_mm})
    return out


#: the fast regime's quoted point (m/s, m/s^2, m/s^3): the fastest dual-S found feasible there
#: (drive 5's torque binds just above it; (0.2, 1, 10) breaks it: docs/results.md)
FAST_HEADLINE = (0.18, 0.8, 8.0)


def fast_headline(plan: Plan, x=FAST_HEADLINE) -> dict:
    """The dual-S and the mode-synchronised dual-S at a fast-regime point, and the jerk-limited
    time-optimal law and its robust variant at its j_max: duration, cruise and residual RMS (mm),
    whether Eq 58 holds and the constraint nearest its limit, and the duration over the seam's
    time-optimal bound."""
    bound = time_optimal_bound(plan).duration_s
    laws = {"double_s": law_on(plan, "double_s", *x), "synced_double_s": law_on(plan, "synced_double_s", *x),
            "jerk_limited": law_on(plan, "jerk_limited", j_max=x[2]),
            "robust_jerk_limited": law_on(plan, "robust_jerk_limited", j_max=x[2])}
    out = {"limits": list(x), "time_optimal_bound_s": bound}
    for name, (m, _) in zip(laws, evaluate(plan, list(laws.values()))):
        out[name] = {"duration_s": m.Ob1_s, "energy_J": m.Ob2_J, "cruise_vibration_rms_mm": m.cruise_vibration_rms_mm,
                     "residual_rms_mm": m.residual_rms_mm, "feasible": m.feasible, "binding_constraint": m.binding(),
                     "duration_over_time_optimal_bound": m.Ob1_s / bound}
    return out


def compare(plan: Plan, scheme_b: dict, upper: list[float], sweep_hz=SWEEP_HZ) -> tuple[dict, dict]:
    """Evaluate the laws: what compare.json holds (with the verdict on the 43 % claim, on Eq 57 and
    on the residual vibration, and the first-mode sweep), and the records of the dual-S B and the
    quintic (for the figure)."""
    x = [scheme_b["v_max_m_s"], scheme_b["a_max_m_s2"], scheme_b["j_max_m_s3"]]
    L = plan.length
    b = DoubleS(0.0, L, *x)
    flex = plan.tables.flex
    f1, zeta = flex.first_mode_hz, flex.first_mode_damping
    laws = {
        "dual_s_B": b,
        "quintic": Quintic(0.0, L, b.duration),
        "dual_s_B_zv": law_on(plan, "zv_double_s", *x),
        "dual_s_B_zvd": law_on(plan, "zvd_double_s", *x),
        "time_optimal_upper_bounds": DoubleS(0.0, L, *upper),
        "synced_B_limits": law_on(plan, "synced_double_s", *x),
        "synced_at_B_duration": at_duration(lambda k: law_on(plan, "synced_double_s", *(k * np.array(x))), b.duration),
        "zvd_at_B_duration": at_duration(lambda k: law_on(plan, "zvd_double_s", *(k * np.array(x))), b.duration),
    }
    results = dict(zip(laws, evaluate(plan, list(laws.values()))))
    rows = {}
    for name, (m, _) in results.items():
        rows[name] = {"duration_s": laws[name].duration, "energy_J": m.Ob2_J, "Ob3_mm": m.Ob3_mm,
                      "residual_rms_mm": m.residual_rms_mm, "residual_peak_mm": m.residual_peak_mm,
                      "cruise_vibration_rms_mm": m.cruise_vibration_rms_mm,
                      "cruise_vibration_peak_mm": m.cruise_vibration_peak_mm,
                      "settling_time_s": m.settling_time_s,
                      "peak_motor_torque_Nm": m.peak_motor_torque_Nm, "feasible": m.feasible}
    base = rows["dual_s_B"]
    for row in rows.values():
        row["change_vs_dual_s_B"] = {k: row[k] / base[k] - 1 for k in ("duration_s", "energy_J", "Ob3_mm",
                                                                       "residual_rms_mm", "cruise_vibration_rms_mm")}
    q, d = rows["quintic"], rows["dual_s_B"]
    change = d["Ob3_mm"] / q["Ob3_mm"] - 1
    residual_change = d["residual_rms_mm"] / q["residual_rms_mm"] - 1
    tt = np.linspace(0.0, b.duration, 4001)
    rms_acc = {n: float(np.sqrt(np.mean(laws[n].evaluate(tt)[2] ** 2))) for n in ("dual_s_B", "quintic")}
    claim = paper.QUINTIC["Ob3_change"]
    sweep = first_mode_sweep(plan, b, sweep_hz)
    verdict = _verdict(change, residual_change, claim, f1, rms_acc, b, L, sweep)
    out = {"arc_length_m": L, "first_mode_hz": f1, "first_mode_damping": zeta, "scheme_B": x, "laws": rows,
           "energy_change_dual_s_vs_quintic": d["energy_J"] / q["energy_J"] - 1,
           "Ob3_change_dual_s_vs_quintic": change, "residual_change_dual_s_vs_quintic": residual_change,
           "claim_reproduced": bool(change <= claim), "claim_reproduced_on_residual": bool(residual_change <= claim),
           "first_mode_sweep": sweep, "rms_path_acceleration_m_s2": rms_acc, "paper": paper.QUINTIC,
           "verdict": verdict, "structure_aware_verdict": structure_verdict(rows), "fast_headline": fast_headline(plan)}
    return out, {n: results[n][1] for n in ("dual_s_B", "quintic")}


def at_duration(make, duration: float, lo: float = 0.25, hi: float = 8.0):
    """make(k) (a law at the limits scaled by k) with its duration nearest ``duration`` (bisection
    on k: a larger k is faster)."""
    for _ in range(60):
        mid = np.sqrt(lo * hi)
        if make(mid).duration > duration:
            lo = mid
        else:
            hi = mid
    return make(hi)


def structure_verdict(rows: dict) -> str:
    """The synchronised dual-S at scheme B's duration against the dual-S B, ZVD and the quintic."""
    d, s, same = rows["dual_s_B"], rows["synced_at_B_duration"], rows["synced_B_limits"]
    um = lambda r, k: f"{r[k] * 1e3:.3g} µm"
    text = (f"At scheme B's duration ({d['duration_s']:.3f} s; the synchronised law's limits scaled to reach it, "
            f"{s['duration_s']:.3f} s) the synchronised dual-S rings {um(s, 'cruise_vibration_rms_mm')} RMS through "
            f"the cruise and {um(s, 'residual_rms_mm')} RMS after the stop, against the dual-S B's "
            f"{um(d, 'cruise_vibration_rms_mm')} and {um(d, 'residual_rms_mm')}")
    for name, label in (("zvd_at_B_duration", "the ZVD-shaped dual-S of the same duration"),
                        ("quintic", "the quintic")):
        r = rows[name]
        text += f", {label}'s {um(r, 'cruise_vibration_rms_mm')} and {um(r, 'residual_rms_mm')}"
    text += (f"; energy {s['change_vs_dual_s_B']['energy_J']:+.1%} against the dual-S B.  At B's own limits it "
             f"takes {same['change_vs_dual_s_B']['duration_s']:+.1%} longer (each jerk phase rounded up to whole "
             f"periods), for cruise x{same['cruise_vibration_rms_mm'] / d['cruise_vibration_rms_mm']:.3f} and "
             f"residual x{same['residual_rms_mm'] / d['residual_rms_mm']:.3f}.")
    timed = {"dual-S B": d, "synchronised dual-S": s, "ZVD": rows["zvd_at_B_duration"], "quintic": rows["quintic"]}
    for key, what in (("cruise_vibration_rms_mm", "cruise"), ("residual_rms_mm", "residual")):
        best = min(timed, key=lambda n: timed[n][key])
        text += f"  Least {what} vibration at B's duration: {best}."
    if d["Ob3_mm"] < 0.05:
        text += (f"  In this regime the torch stays within about {d['Ob3_mm'] * 1e3:.0f} µm (Eq 57) and the "
                 "oscillatory part is nanometres: no weld would see the difference (compare_laws.py's fast "
                 "regime is where vibration limits the cycle).")
    return text


def _verdict(change: float, residual_change: float, claim: float, f1: float, rms_acc: dict, b, length: float,
             sweep: list[dict]) -> str:
    """The 43 % claim, on Eq 57 and on the residual, said with this model's numbers."""
    shows = lambda r: r <= 1 + claim
    eq57 = [r["Ob3_ratio"] for r in sweep]
    res = [r["residual_ratio"] for r in sweep]
    where = [f"{r['first_mode_hz']:.1f}" for r in sweep if shows(r["residual_ratio"])]
    text = (f"On Eq 57 the dual-S B differs by {change:+.1%} from the quintic of its duration (the paper: "
            f"{claim:+.0%}), so the claim " + ("is reproduced" if change <= claim else "does not appear") + " on it: "
            f"the first mode ({f1:.2f} Hz) lies far above the motion's spectrum (below 1 Hz), the torch "
            "deflects almost quasi-statically with the path acceleration, and Eq 57 follows its RMS "
            f"({rms_acc['dual_s_B']:.4f} m/s^2 for the dual-S, {rms_acc['quintic']:.4f} m/s^2 for the quintic; "
            f"peaks {b.a_lim_a:.4f} and {5.77 * length / b.duration**2:.4f} m/s^2).  Across first modes of "
            f"{sweep[0]['first_mode_hz']:.1f}-{sweep[-1]['first_mode_hz']:.1f} Hz the Eq 57 ratio stays within "
            f"{min(eq57):.2f}-{max(eq57):.2f}.  On the residual vibration after the stop the dual-S B differs by "
            f"{residual_change:+.1%}; across the sweep that ratio swings between {min(res):.2f} and {max(res):.2f}")
    if where:
        text += (f", reaching the paper's -43 % only at {', '.join(where)} Hz: the residual is the one metric "
                 "that could show 43 %, and where it does it rests on a spectral coincidence (the ringing "
                 "each jerk step leaves cancels or adds with the next depending on how the jerk phases' "
                 "durations fit the mode's period), not on the law.")
    else:
        text += ": it never reaches the paper's -43 %, on either metric."
    return text

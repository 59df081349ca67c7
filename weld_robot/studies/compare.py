"""Sec 5.2 / Fig 18: the dual-S scheme B against a quintic of the same duration, plus the dual-S
shaped by ZV/ZVD input shapers tuned to the first mode and the time-optimal dual-S at the upper
bounds; compare.json and fig18_compare.png."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.studies.files import write_json
from weld_robot.studies.plotting import plt, save
from weld_robot.trajectory.profiles import DoubleS, Quintic, Shaped, zv_shaper


def compare(ev: CandidateEvaluator, scheme_b: dict, upper: list[float], out_dir: str | Path) -> dict:
    """Evaluate the laws; write compare.json (with the verdict on the 43 % claim) and the figure."""
    out_dir = Path(out_dir)
    x = [scheme_b["v_max_m_s"], scheme_b["a_max_m_s2"], scheme_b["j_max_m_s3"]]
    b = DoubleS(0.0, ev.length, *x)
    flex = ev.tables.flex
    f1, zeta = flex.first_mode_hz, flex.first_mode_damping
    laws = {
        "dual_s_B": b,
        "quintic": Quintic(0.0, ev.length, b.duration),
        "dual_s_B_zv": Shaped(b, *zv_shaper(f1, zeta)),
        "dual_s_B_zvd": Shaped(b, *zv_shaper(f1, zeta, derivative=True)),
        "time_optimal_upper_bounds": DoubleS(0.0, ev.length, *upper),
    }
    results = dict(zip(laws, ev.evaluate_batch(list(laws.values()))))
    rows = {}
    for name, (m, _) in results.items():
        rows[name] = {"duration_s": laws[name].duration, "energy_J": m["Ob2_J"], "Ob3_mm": m["Ob3_mm"],
                      "residual_rms_mm": m["residual_rms_mm"], "residual_peak_mm": m["residual_peak_mm"],
                      "peak_motor_torque_Nm": m["peak_motor_torque_Nm"], "feasible": m["feasible"]}
    base = rows["dual_s_B"]
    for row in rows.values():
        row["change_vs_dual_s_B"] = {k: row[k] / base[k] - 1 for k in ("energy_J", "Ob3_mm", "residual_rms_mm")}
    q, d = rows["quintic"], rows["dual_s_B"]
    change = d["Ob3_mm"] / q["Ob3_mm"] - 1
    tt = np.linspace(0.0, b.duration, 4001)
    rms_acc = {n: float(np.sqrt(np.mean(laws[n].evaluate(tt)[2] ** 2))) for n in ("dual_s_B", "quintic")}
    claim = paper.QUINTIC["Ob3_change"]
    reproduced = change <= claim
    verdict = (f"In this model the dual-S B's Ob3 differs by {change:+.1%} from the quintic's at the "
               f"same duration (the paper reports {claim:+.0%}), so the claim "
               + ("is reproduced." if reproduced else
                  f"does not appear. The structure's first mode ({f1:.2f} Hz) lies far above the "
                  "motion's spectrum (below 1 Hz), so the torch deflects almost quasi-statically with "
                  "the path acceleration, and Ob3 follows the acceleration history: its RMS is "
                  f"{rms_acc['dual_s_B']:.4f} m/s^2 for the dual-S and {rms_acc['quintic']:.4f} m/s^2 "
                  f"for the quintic (peaks {b.a_lim_a:.4f} and {5.77 * ev.length / b.duration**2:.4f} m/s^2)."))
    out = {"first_mode_hz": f1, "first_mode_damping": zeta, "scheme_B": x, "laws": rows,
           "energy_change_dual_s_vs_quintic": d["energy_J"] / q["energy_J"] - 1,
           "Ob3_change_dual_s_vs_quintic": change, "claim_reproduced": bool(reproduced),
           "rms_path_acceleration_m_s2": rms_acc, "paper": paper.QUINTIC, "verdict": verdict}
    write_json(out, out_dir / "compare.json")
    fig, axs = plt.subplots(1, 3, figsize=(14, 4))
    names = list(rows)
    axs[0].bar(names, [rows[n]["energy_J"] for n in names]); axs[0].set_ylabel("Ob2 energy (J)")
    axs[1].bar(names, [rows[n]["Ob3_mm"] * 1e3 for n in names]); axs[1].set_ylabel("Ob3 (um)")
    for n in ("dual_s_B", "quintic"):
        rec = results[n][1]
        axs[2].plot(rec.t, np.linalg.norm(rec.torch_vibration[:, :3], axis=1) * 1e6, label=n)
    axs[2].set_xlabel("t (s)"); axs[2].set_ylabel("|torch elastic displacement| (um)"); axs[2].legend()
    for a in axs[:2]:
        a.tick_params(axis="x", rotation=30)
    for a in axs:
        a.grid(alpha=0.3)
    fig.suptitle("dual-S scheme B against the quintic and two more baselines (Fig 18 style)")
    fig.tight_layout()
    save(fig, out_dir / "fig18_compare.png")
    return out

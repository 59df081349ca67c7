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


SWEEP_HZ = tuple(np.round(np.arange(3.0, 12.01, 0.25), 2))   # first modes of the stiffness sweep: the
# residual's ratio oscillates with a period of ~0.75 Hz here (the dual-S's spectral zeros), so a
# coarser grid would alias it


def first_mode_sweep(ev: CandidateEvaluator, b: DoubleS, targets_hz=SWEEP_HZ) -> list[dict]:
    """Scheme B against the quintic of its duration on the structure with every stiffness scaled
    (damping kept) so that the first mode (mid-path) sits at each target: the ratios
    dual-S / quintic of Eq 57 and of the residual vibration after the stop."""
    f1 = ev.tables.flex.first_mode_hz
    out = []
    for target in targets_hz:
        scale = (target / f1) ** 2
        e = ev.with_stiffness_scaled(scale)
        (md, _), (mq, _) = e.evaluate_batch([b, Quintic(0.0, ev.length, b.duration)])
        out.append({"first_mode_hz": e.tables.flex.first_mode_hz, "stiffness_scale": scale,
                    "Ob3_ratio": md["Ob3_mm"] / mq["Ob3_mm"],
                    "residual_ratio": md["residual_rms_mm"] / mq["residual_rms_mm"]})
    return out


def compare(ev: CandidateEvaluator, scheme_b: dict, upper: list[float], out_dir: str | Path,
            sweep_hz=SWEEP_HZ) -> dict:
    """Evaluate the laws; write compare.json (with the verdict on the 43 % claim, on Eq 57 and on
    the residual vibration, and the first-mode sweep) and the figure."""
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
    residual_change = d["residual_rms_mm"] / q["residual_rms_mm"] - 1
    tt = np.linspace(0.0, b.duration, 4001)
    rms_acc = {n: float(np.sqrt(np.mean(laws[n].evaluate(tt)[2] ** 2))) for n in ("dual_s_B", "quintic")}
    claim = paper.QUINTIC["Ob3_change"]
    sweep = first_mode_sweep(ev, b, sweep_hz)
    verdict = _verdict(change, residual_change, claim, f1, rms_acc, b, ev.length, sweep)
    out = {"first_mode_hz": f1, "first_mode_damping": zeta, "scheme_B": x, "laws": rows,
           "energy_change_dual_s_vs_quintic": d["energy_J"] / q["energy_J"] - 1,
           "Ob3_change_dual_s_vs_quintic": change, "residual_change_dual_s_vs_quintic": residual_change,
           "claim_reproduced": bool(change <= claim), "claim_reproduced_on_residual": bool(residual_change <= claim),
           "first_mode_sweep": sweep, "rms_path_acceleration_m_s2": rms_acc, "paper": paper.QUINTIC,
           "verdict": verdict}
    write_json(out, out_dir / "compare.json")
    fig, axs = plt.subplots(1, 4, figsize=(18, 4))
    names = list(rows)
    axs[0].bar(names, [rows[n]["energy_J"] for n in names]); axs[0].set_ylabel("Ob2 energy (J)")
    axs[1].bar(names, [rows[n]["Ob3_mm"] * 1e3 for n in names]); axs[1].set_ylabel("Ob3 (um)")
    for n in ("dual_s_B", "quintic"):
        rec = results[n][1]
        axs[2].plot(rec.t, np.linalg.norm(rec.torch_vibration[:, :3], axis=1) * 1e6, label=n)
    axs[2].set_xlabel("t (s)"); axs[2].set_ylabel("|torch elastic displacement| (um)"); axs[2].legend()
    fs = [r["first_mode_hz"] for r in sweep]
    axs[3].plot(fs, [r["Ob3_ratio"] for r in sweep], marker="o", label="Eq 57")
    axs[3].plot(fs, [r["residual_ratio"] for r in sweep], marker="s", label="residual after the stop")
    axs[3].axhline(1 + claim, color="k", ls=":", lw=0.8, label="the paper's -43 %")
    axs[3].axvline(f1, color="0.5", ls="--", lw=0.8)
    axs[3].set_xlabel("first natural frequency (Hz)"); axs[3].set_ylabel("dual-S B / quintic"); axs[3].legend(fontsize=8)
    for a in axs[:2]:
        a.tick_params(axis="x", rotation=30)
    for a in axs:
        a.grid(alpha=0.3)
    fig.suptitle("dual-S scheme B against the quintic and two more baselines (Fig 18 style)")
    fig.tight_layout()
    save(fig, out_dir / "fig18_compare.png")
    return out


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

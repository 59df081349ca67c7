"""The paper's studies as library functions (experiments/ only parse arguments and call these):
one candidate (Fig 13-17), the Pareto front and schemes (Fig 11, Table 6), the quintic comparison
(Fig 18) and the summary."""
from __future__ import annotations

import argparse
import csv
import io
import sys
from pathlib import Path

import numpy as np

from weld_robot.candidate import CandidateEvaluator
from weld_robot.objectives import COMPONENTS, CONSTRAINTS
from weld_robot.plotting import plot_joint_curves, plt, save
from weld_robot.profiles import DoubleS, Quintic, Shaped, zv_shaper
from weld_robot.report import write_json

PAPER_TABLE6 = {
    "A": {"v_max": 0.044, "a_max": 0.037, "j_max": 0.045, "Ob1_s": 8.629, "Ob2_J": 147, "Ob3_mm": 0.001143},
    "B": {"v_max": 0.035, "a_max": 0.036, "j_max": 0.016, "Ob1_s": 11.281, "Ob2_J": 113, "Ob3_mm": 0.000631},
    "C": {"v_max": 0.029, "a_max": 0.016, "j_max": 0.014, "Ob1_s": 13.065, "Ob2_J": 98, "Ob3_mm": 0.000754},
}
PAPER_QUINTIC = {"energy_J": 113.06, "Ob3_mm": 0.001109, "energy_change": -0.0005, "Ob3_change": -0.43}


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports bad input as one line naming the value, exit status 2."""

    def error(self, message: str) -> None:  # noqa: D102
        print(f"{self.prog}: {message}", file=sys.stderr)
        raise SystemExit(2)


def positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (np.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"{text} must be a finite number > 0")
    return v


# -- one candidate -----------------------------------------------------------------------------
def plot_candidate(logs: dict, duration: float, path: Path, title: str) -> None:
    t, te = logs["t"], logs["t_eps"]
    plot_joint_curves(t, {"angle (deg)": np.degrees(logs["q"]), "speed (rad/s)": logs["v"],
                          "acceleration (rad/s$^2$)": logs["a"], "motor torque (N m)": logs["tau_motor"]},
                      path / "joints.png", title=f"{title}: joints (Fig 13-16 style)")
    fig, axs = plt.subplots(2, 3, figsize=(12, 5.5), sharex=True)
    eps = logs["eps"]
    for i, name in enumerate(COMPONENTS):
        ax = axs[i // 3, i % 3]
        ax.plot(te, eps[:, i] * (1e3 if i < 3 else 1.0))
        ax.axvline(duration, color="0.5", ls=":", lw=0.8)
        ax.set_ylabel(name.replace("_", " (") + ")"); ax.grid(alpha=0.3)
    for ax in axs[1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(f"{title}: torch elastic displacement, motion-induced (Fig 17 style; dotted: stop)")
    fig.tight_layout()
    save(fig, path / "torch_vibration.png")


def evaluate_and_report(ev: CandidateEvaluator, law, out_dir: str | Path | None, title: str,
                        reference: bool = False, extra: dict | None = None) -> dict:
    """Simulate ``law``; write candidate.json and figures under ``out_dir`` (when given)."""
    metrics, logs = ev.evaluate(law, reference=reference)
    if "eps" not in logs:                       # the reference logs the total displacement
        logs["eps"] = logs["torch"] - ev.tables.static_torch(logs["s"][:, 0], reduced=False)
        logs["t_eps"] = logs["t"]
    result = {"law": type(law).__name__, "duration_s": law.duration, "arc_length_m": ev.length,
              "fidelity": "reference" if reference else "fast"} | (extra or {}) | metrics
    if out_dir is not None:
        out_dir = Path(out_dir)
        write_json(result, out_dir / "candidate.json")
        plot_candidate(logs, law.duration, out_dir, title)
    result["_logs"] = logs
    return result


def public(result: dict) -> dict:
    return {k: v for k, v in result.items() if not k.startswith("_")}


# -- the optimisation's files -------------------------------------------------------------------
def write_pareto(res: dict, path: Path) -> None:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(["v_max_m_s", "a_max_m_s2", "j_max_m_s3", "Ob1_s", "Ob2_J", "Ob3_mm",
                *[f"g_{c}" for c in CONSTRAINTS], "feasible", "status"])
    for x, f, g, s in zip(res["X"], res["F"], res["G"], res["status"]):
        w.writerow([*x, *f, *g, bool(np.all(g <= 0)), s])
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(buf.getvalue())
    tmp.replace(path)


def pick_schemes(res: dict) -> dict[str, int]:
    """Sec 5.2: A least time, B least vibration, C least energy, among the feasible front."""
    feas = np.flatnonzero(np.all(res["G"] <= 0, axis=1))
    if feas.size == 0:
        raise RuntimeError("no feasible candidate on the front")
    F = res["F"][feas]
    return {"A": int(feas[np.argmin(F[:, 0])]), "B": int(feas[np.argmin(F[:, 2])]),
            "C": int(feas[np.argmin(F[:, 1])])}


def plot_front(res: dict, schemes: dict[str, int], path: Path) -> None:
    F = res["F"]
    feas = np.all(res["G"] <= 0, axis=1)
    F = F[feas]
    fig = plt.figure(figsize=(13, 4.2))
    ax = fig.add_subplot(1, 4, 1, projection="3d")
    ax.scatter(F[:, 0], F[:, 1], F[:, 2] * 1e3, s=12)
    ax.set_xlabel("Ob1 (s)"); ax.set_ylabel("Ob2 (J)"); ax.set_zlabel("Ob3 (um)")
    pairs = [(0, 1, "Ob1 (s)", "Ob2 (J)"), (0, 2, "Ob1 (s)", "Ob3 (mm)"), (1, 2, "Ob2 (J)", "Ob3 (mm)")]
    for k, (i, j, xl, yl) in enumerate(pairs):
        a = fig.add_subplot(1, 4, k + 2)
        a.scatter(F[:, i], F[:, j], s=12)
        for name, idx in schemes.items():
            a.scatter(res["F"][idx, i], res["F"][idx, j], s=60, marker="*", label=name)
            a.annotate(name, (res["F"][idx, i], res["F"][idx, j]))
        a.set_xlabel(xl); a.set_ylabel(yl); a.grid(alpha=0.3)
    fig.suptitle("Pareto front (Fig 11 style): 3D and 2D projections; stars: schemes A, B, C")
    fig.tight_layout()
    save(fig, path)


def plot_history(history: list[dict], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot([h["generation"] for h in history], [h["hypervolume"] for h in history], marker=".")
    ax.set_xlabel("generation"); ax.set_ylabel("hypervolume (normalised)"); ax.grid(alpha=0.3)
    save(fig, path)


def optimization_outputs(res: dict, ev: CandidateEvaluator, out_dir: Path) -> dict:
    """pareto.csv, schemes.json (with every metric of A, B, C) and fig11_pareto.png."""
    out_dir = Path(out_dir)
    write_pareto(res, out_dir / "pareto.csv")
    idx = pick_schemes(res)
    schemes = {}
    for name, i in idx.items():
        x = res["X"][i]
        m = public(evaluate_and_report(ev, DoubleS(0.0, ev.length, *x), None, name))
        schemes[name] = {"v_max_m_s": x[0], "a_max_m_s2": x[1], "j_max_m_s3": x[2]} | m | {
            "paper": PAPER_TABLE6[name]}
    write_json(schemes, out_dir / "schemes.json")
    plot_front(res, idx, out_dir / "fig11_pareto.png")
    plot_history(res["history"], out_dir / "hypervolume.png")
    return schemes


# -- the quintic comparison ---------------------------------------------------------------------
def compare(ev: CandidateEvaluator, scheme_b: dict, upper: list[float], out_dir: str | Path) -> dict:
    """Sec 5.2 / Fig 18 plus two baselines: the quintic of scheme B's duration, the dual-S shaped
    by ZV and ZVD shapers tuned to the first mode, and the time-optimal dual-S at the upper bounds."""
    out_dir = Path(out_dir)
    x = [scheme_b["v_max_m_s"], scheme_b["a_max_m_s2"], scheme_b["j_max_m_s3"]]
    b = DoubleS(0.0, ev.length, *x)
    f1, zeta = ev.tables.flex.first_mode_hz, ev.tables.flex.first_mode_damping
    laws = {
        "dual_s_B": b,
        "quintic": Quintic(0.0, ev.length, b.duration),
        "dual_s_B_zv": Shaped(b, *zv_shaper(f1, zeta)),
        "dual_s_B_zvd": Shaped(b, *zv_shaper(f1, zeta, derivative=True)),
        "time_optimal_upper_bounds": DoubleS(0.0, ev.length, *upper),
    }
    rows = {}
    for name, law in laws.items():
        r = evaluate_and_report(ev, law, None, name)
        rows[name] = {"duration_s": law.duration, "energy_J": r["Ob2_J"], "Ob3_mm": r["Ob3_mm"],
                      "residual_rms_mm": r["residual_rms_mm"], "residual_peak_mm": r["residual_peak_mm"],
                      "peak_motor_torque_Nm": r["peak_motor_torque_Nm"], "feasible": r["feasible"],
                      "_logs": r["_logs"]}
    base = rows["dual_s_B"]
    for name, row in rows.items():
        row["change_vs_dual_s_B"] = {k: row[k] / base[k] - 1 for k in ("energy_J", "Ob3_mm", "residual_rms_mm")}
    q, d = rows["quintic"], rows["dual_s_B"]
    reduction = 1 - d["Ob3_mm"] / q["Ob3_mm"]
    tt = np.linspace(0.0, b.duration, 4001)
    rms_acc = {n: float(np.sqrt(np.mean(laws[n].evaluate(tt)[2] ** 2))) for n in ("dual_s_B", "quintic")}
    verdict = (f"In this model the dual-S B's Ob3 differs by {-reduction:+.1%} from the quintic's at the "
               f"same duration (the paper reports -43 %), so the claim "
               + ("is reproduced." if reduction >= 0.43 else
                  f"does not appear. The structure's first mode ({f1:.2f} Hz) lies far above the "
                  "motion's spectrum (below 1 Hz), so the torch deflects almost quasi-statically with "
                  "the path acceleration, and Ob3 follows the acceleration history: its RMS is "
                  f"{rms_acc['dual_s_B']:.4f} m/s^2 for the dual-S and {rms_acc['quintic']:.4f} m/s^2 "
                  f"for the quintic (peaks {b.a_lim_a:.4f} and {5.77 * ev.length / b.duration**2:.4f} m/s^2)."))
    out = {"first_mode_hz": f1, "first_mode_damping": zeta, "scheme_B": x,
           "laws": {k: {kk: vv for kk, vv in v.items() if not kk.startswith("_")} for k, v in rows.items()},
           "energy_change_dual_s_vs_quintic": d["energy_J"] / q["energy_J"] - 1,
           "Ob3_change_dual_s_vs_quintic": d["Ob3_mm"] / q["Ob3_mm"] - 1,
           "rms_path_acceleration_m_s2": rms_acc, "paper": PAPER_QUINTIC, "verdict": verdict}
    write_json(out, out_dir / "compare.json")
    fig, axs = plt.subplots(1, 3, figsize=(14, 4))
    names = list(rows)
    axs[0].bar(names, [rows[n]["energy_J"] for n in names]); axs[0].set_ylabel("Ob2 energy (J)")
    axs[1].bar(names, [rows[n]["Ob3_mm"] * 1e3 for n in names]); axs[1].set_ylabel("Ob3 (um)")
    for n in ("dual_s_B", "quintic"):
        lg = rows[n]["_logs"]
        axs[2].plot(lg["t_eps"], np.linalg.norm(lg["eps"][:, :3], axis=1) * 1e6, label=n)
    axs[2].set_xlabel("t (s)"); axs[2].set_ylabel("|torch elastic displacement| (um)"); axs[2].legend()
    for a in axs[:2]:
        a.tick_params(axis="x", rotation=30)
    for a in axs:
        a.grid(alpha=0.3)
    fig.suptitle("dual-S scheme B against the quintic and two more baselines (Fig 18 style)")
    fig.tight_layout()
    save(fig, out_dir / "fig18_compare.png")
    return out

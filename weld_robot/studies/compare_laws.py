"""Which family of timing laws wins (beyond the paper): NSGA-II per family and per weld-quality
objective, in two regimes, on one fixed frame per problem; laws.json, laws.png and the verdict.

For each regime (the scenario's bounds; a fast one reaching the arm's limits, where the motor
torque constraint is active) and each vibration objective (the cruise oscillation, the residual
after the stop), every family's NSGA-II front is scored on the same frame (each objective's range
over all the families' corners, so that their hypervolumes compare), in 3-D (time, energy,
vibration), in 2-D (time, vibration) and in 2-D on a log vibration axis (time, log10 vibration,
floored at 1 pm): the vibrations span decades, and on a linear axis whose range the dual-S's
millimetres set, every micrometre front sits at the bottom and the hypervolume ranks time alone.  Scheme B of each regime is the least-Eq 57 feasible
point of the dual-S's own Eq 57 front (the paper's rule); at its duration +- 1 % every family's
best vibration among its feasible evaluations is reported, and the families are evaluated
directly at B (the same limits; the quintic at B's duration) for the verdict.

All the families of one regime and objective share one fast-diagram setting: the step-halving
guard's choice at all their corners (:func:`weld_robot.evaluation.fidelity.choose_settings`).
"""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path

import numpy as np

from weld_robot.evaluation.evaluator import CandidateEvaluator
from weld_robot.evaluation.fidelity import settings_for
from weld_robot.optimisation.problem import DURATION_FAMILIES, ProblemSpec, family_law
from weld_robot.optimisation.run import ObjectiveFrame, RunSettings
from weld_robot.studies.files import write_json
from weld_robot.studies.optimisation_report import objective_names, optimise, pick_schemes
from weld_robot.studies.plotting import plt, save

FAMILIES = ("double_s", "synced_double_s", "zv_double_s", "zvd_double_s", "quintic")
METRICS = ("cruise", "residual")
FAST = ((0.05, 0.1, 1.0), (0.4, 4.0, 40.0))          # m/s, m/s^2, m/s^3: reaches the arm's limits
WINDOW = 0.01                                        # +- 1 % of scheme B's duration
REPORTED = ("Ob1_s", "Ob2_J", "Ob3_mm", "cruise_vibration_rms_mm", "cruise_vibration_peak_mm",
            "residual_rms_mm", "residual_peak_mm", "settling_time_s", "feasible")


@dc.dataclass(frozen=True)
class CompareSettings:
    """What compare_laws runs."""
    scenario: str
    pop: int = 20                  # NSGA-II population per family and objective
    gen: int = 10                  # generations
    seed: int = 1
    workers: int = 2
    families: tuple = FAMILIES
    regimes: tuple = ("paper", "fast")

    def __post_init__(self) -> None:
        bad = [f for f in self.families if f not in FAMILIES]
        if bad or "double_s" not in self.families:
            raise ValueError(f"families {list(self.families)}: each must be one of {', '.join(FAMILIES)}, "
                             "and double_s is needed (scheme B and the verdict's baseline)")
        bad = [r for r in self.regimes if r not in ("paper", "fast")]
        if bad or not self.regimes:
            raise ValueError(f"regimes {list(self.regimes)}: choose among paper, fast")

    def bounds(self, regime: str) -> dict:
        return {} if regime == "paper" else {"lower": FAST[0], "upper": FAST[1]}


def regime_settings(cs: CompareSettings, regime: str, vibration: str, log=print):
    """The fast diagram's settings for every family of a regime and vibration objective: the
    guard at all their corners; returns (settings, what it measured)."""
    chosen, measured = settings_for(*(ProblemSpec(scenario=cs.scenario, law=fam, vibration=vibration,
                                                  **cs.bounds(regime)) for fam in cs.families))
    log(f"{regime} / {vibration}: {chosen.flex_step * 1e3:g} ms step, {chosen.stepped or 'all'} coordinates stepped")
    return chosen, measured


FLOOR_MM = 1e-9          # 1 pm: the log axis's floor (a synchronised or shaped law can reach ~0)


def _log(v):
    """log10 of a vibration (mm), floored at FLOOR_MM."""
    return np.log10(np.maximum(v, FLOOR_MM))


def _front(res: dict) -> tuple[np.ndarray, np.ndarray]:
    feas = np.all(res["G"] <= 0, axis=1)
    return res["X"][feas], res["F"][feas]


def _best_in_window(res: dict, T_B: float) -> dict | None:
    """The least vibration among a run's feasible evaluations with |T - T_B| <= 1 % T_B."""
    rows = [e for e in res["evaluations"] if e["status"] == "ok" and np.all(e["G"] <= 0)
            and abs(e["F"][0] - T_B) <= WINDOW * T_B]
    if not rows:
        return None
    e = min(rows, key=lambda r: r["F"][2])
    return {"x": np.asarray(e["X"]).tolist(), "Ob1_s": float(e["F"][0]), "Ob2_J": float(e["F"][1]),
            "vibration_mm": float(e["F"][2]), "candidates_in_window": len(rows)}


def common_frame(frames: list[ObjectiveFrame]) -> ObjectiveFrame:
    """One frame holding every family's: the smallest ideal and the largest nadir."""
    return ObjectiveFrame(tuple(np.min([f.ideal for f in frames], axis=0)),
                          tuple(np.max([f.nadir for f in frames], axis=0)))


def at_scheme_b(ev: CandidateEvaluator, families, x_B) -> dict:
    """Every family at scheme B's limits (the quintic at B's duration): their metrics."""
    b = family_law(ev, "double_s", x_B)
    laws = {f: (family_law(ev, f, [b.duration]) if f in DURATION_FAMILIES else family_law(ev, f, x_B))
            for f in families}
    out = {}
    for f, (m, _) in zip(laws, ev.evaluate_batch(list(laws.values()))):
        out[f] = {k: m.get(k) for k in REPORTED}
    base = out["double_s"]
    for row in out.values():
        row["vs_double_s"] = {k: row[k] / base[k] for k in ("Ob1_s", "Ob2_J", "cruise_vibration_rms_mm",
                                                            "residual_rms_mm") if base[k]}
    return out


def compare_laws(cs: CompareSettings, out_dir: str | Path, log=print) -> dict:
    """Run everything (each run resumes from its own checkpoint under OUT/runs); write laws.json
    and laws.png; return laws.json's content."""
    out_dir = Path(out_dir)
    result = {"settings": dc.asdict(cs), "window": WINDOW, "regimes": {}}
    base = CandidateEvaluator(cs.scenario)           # the path tables, once; each setting re-tabulates
    for regime in cs.regimes:
        bounds = cs.bounds(regime)
        # scheme B: the paper's rule on the dual-S's Eq 57 front
        spec = ProblemSpec(scenario=cs.scenario, **bounds)
        spec = dc.replace(spec, settings=settings_for(spec)[0])
        runs = out_dir / "runs" / regime
        log(f"{regime}: the dual-S on Eq 57 (scheme B)")
        res = optimise(RunSettings(pop=cs.pop, gen=cs.gen, seed=cs.seed, workers=cs.workers, spec=spec),
                       runs / "double_s-eq57", log=log)
        x_B = res["X"][pick_schemes(res)["B"]].tolist()
        T_B = family_law(base, "double_s", x_B).duration
        reg = {"bounds": [b.tolist() for b in spec.bounds()], "scheme_B": {"x": x_B, "duration_s": T_B},
               "objectives": {}}
        for vib in METRICS:
            settings, measured = regime_settings(cs, regime, vib, log)
            runs_v, frames = {}, []
            for fam in cs.families:
                fspec = ProblemSpec(scenario=cs.scenario, law=fam, vibration=vib, settings=settings, **bounds)
                log(f"{regime} / {vib}: {fam}")
                runs_v[fam] = optimise(RunSettings(pop=cs.pop, gen=cs.gen, seed=cs.seed, workers=cs.workers,
                                                   spec=fspec), runs / f"{fam}-{vib}", log=log)
                frames.append(runs_v[fam]["frame"])
            frame = common_frame(frames)
            frame2 = ObjectiveFrame((frame.ideal[0], frame.ideal[2]), (frame.nadir[0], frame.nadir[2]))
            frame_log = ObjectiveFrame((frame.ideal[0], _log(frame.ideal[2])), (frame.nadir[0], _log(frame.nadir[2])))
            fams = {}
            for fam, r in runs_v.items():
                X, F = _front(r)
                fams[fam] = {"front": {"x": X.tolist(), "F": F.tolist()}, "evaluations": r["n_eval"],
                             "hypervolume": frame.hypervolume(F),
                             "hypervolume_time_vibration": frame2.hypervolume(F[:, [0, 2]]) if len(F) else 0.0,
                             "hypervolume_time_log_vibration": (frame_log.hypervolume(np.c_[F[:, 0], _log(F[:, 2])])
                                                                if len(F) else 0.0),
                             "best_at_scheme_B_duration": _best_in_window(r, T_B)}
            reg["objectives"][vib] = {"objectives": objective_names(vib), "evaluator": dc.asdict(settings),
                                      "guard_measured": measured,
                                      "frame": {"ideal": frame.ideal, "nadir": frame.nadir},
                                      "families": fams}
        # every family at B, on the last objective's evaluator (the residual's: it simulates the hold)
        reg["scheme_B"]["evaluator"] = dc.asdict(settings)
        reg["at_scheme_B"] = at_scheme_b(base.with_settings(settings), cs.families, x_B)
        reg["verdict"] = verdict(regime, reg)
        result["regimes"][regime] = reg
        log(reg["verdict"])
    write_json(result, out_dir / "laws.json")
    plot_laws(result, out_dir / "laws.png")
    return result


def verdict(regime: str, reg: dict) -> str:
    """The synchronised dual-S against the dual-S, ZVD and the quintic at scheme B, in numbers."""
    at = reg["at_scheme_B"]
    d = at["double_s"]
    x = reg["scheme_B"]["x"]
    text = [f"{regime} regime, scheme B (v {x[0]:.4g} m/s, a {x[1]:.4g} m/s^2, j {x[2]:.4g} m/s^3; "
            f"T {d['Ob1_s']:.3f} s): dual-S cruise {d['cruise_vibration_rms_mm'] * 1e3:.3g} um RMS, residual "
            f"{d['residual_rms_mm'] * 1e3:.3g} um RMS."]
    for fam, name in (("synced_double_s", "synchronised dual-S"), ("zvd_double_s", "ZVD-shaped dual-S"),
                      ("zv_double_s", "ZV-shaped dual-S"), ("quintic", "quintic of B's duration")):
        if fam not in at:
            continue
        r = at[fam]["vs_double_s"]
        text.append(f"{name} at the same limits: cruise x{r['cruise_vibration_rms_mm']:.3f}, residual "
                    f"x{r['residual_rms_mm']:.3f}, time {r['Ob1_s'] - 1:+.1%}, energy {r['Ob2_J'] - 1:+.1%}"
                    + ("" if at[fam]["feasible"] else " (infeasible)") + ".")
    for vib in reg["objectives"]:
        fams = reg["objectives"][vib]["families"]
        best = {f: v["best_at_scheme_B_duration"] for f, v in fams.items()}
        ranked = sorted((v["vibration_mm"], f) for f, v in best.items() if v is not None)
        if ranked:
            text.append(f"On the {vib} objective, within +-1 % of B's duration the best found is "
                        + ", ".join(f"{f} {v * 1e3:.3g} um" for v, f in ranked)
                        + "; hypervolume (one frame) of (time, energy, vibration) "
                        + ", ".join(f"{f} {fams[f]['hypervolume']:.3f}" for f in fams)
                        + ", of (time, log vibration) "
                        + ", ".join(f"{f} {fams[f]['hypervolume_time_log_vibration']:.3f}" for f in fams) + ".")
    return " ".join(text)


COLOURS = {"double_s": "C0", "synced_double_s": "C3", "zv_double_s": "C2", "zvd_double_s": "C1", "quintic": "C4"}


def plot_laws(result: dict, path: Path) -> None:
    """Time against cruise vibration and against residual vibration, every family, each regime."""
    regimes = list(result["regimes"])
    fig, axs = plt.subplots(len(regimes), 2, figsize=(11, 4 * len(regimes)), squeeze=False)
    for i, regime in enumerate(regimes):
        reg = result["regimes"][regime]
        for j, vib in enumerate(METRICS):
            ax = axs[i, j]
            for fam, v in reg["objectives"][vib]["families"].items():
                F = np.array(v["front"]["F"]).reshape(-1, 3)
                order = np.argsort(F[:, 0])
                ax.plot(F[order, 0], F[order, 2] * 1e3, marker=".", ls="", color=COLOURS.get(fam), label=fam)
            ax.axvline(reg["scheme_B"]["duration_s"], color="0.5", ls="--", lw=0.8, label="scheme B's duration")
            ax.set_yscale("log")
            ax.set_xlabel("Ob1 time (s)"); ax.set_ylabel(f"{vib} vibration RMS (um)")
            ax.set_title(f"{regime} regime: time against {vib} vibration (feasible fronts)", fontsize=9)
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, path)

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
guard's choice at all their corners (:func:`weld_robot.optimisation.config.prepare_problems`).
The runs' result files are the caller's: ``optimise`` runs one (default
:func:`weld_robot.optimisation.run.run_optimisation`, which writes only its checkpoint).
"""
from __future__ import annotations

import dataclasses as dc
from pathlib import Path
from typing import Callable

import numpy as np

from weld_robot.evaluation.metrics import VIBRATION, objective_names
from weld_robot.evaluation.plan import Plan, law_at, make_plan, restep, time_optimal_bound
from weld_robot.evaluation.simulate import evaluate
from weld_robot.optimisation.config import bounds_overrides, prepare_problem, prepare_problems
from weld_robot.optimisation.frame import ObjectiveFrame
from weld_robot.optimisation.run import RunSettings, run_optimisation
from weld_robot.optimisation.runner import shared_pool
from weld_robot.optimisation.schemes import pick_schemes
from weld_robot.progress import progress_bar
from weld_robot.scenario import Scenario
from weld_robot.trajectory.families import DURATION, FAMILIES

COMPARED = ("double_s", "synced_double_s", "zv_double_s", "zvd_double_s", "quintic")
#: also allowed (--families): the laws built by optimisation each time (the robust synchronised law's
#: linear programmes, the jerk-limited laws' convex programmes), so not compared by default
ALLOWED = COMPARED + ("synced2_double_s", "robust_double_s", "jerk_limited", "robust_jerk_limited")
METRICS = ("cruise", "residual")
FAST = ((0.05, 0.1, 1.0), (0.4, 4.0, 40.0))          # m/s, m/s^2, m/s^3: reaches the arm's limits
WINDOW = 0.01                                        # +- 1 % of scheme B's duration
REPORTED = ("Ob1_s", "Ob2_J", "Ob3_mm", "cruise_vibration_rms_mm", "cruise_vibration_peak_mm",
            "residual_rms_mm", "residual_peak_mm", "settling_time_s", "feasible")


@dc.dataclass(frozen=True)
class CompareSettings:
    """What compare_laws runs."""
    scenario: Scenario
    pop: int = 20                  # NSGA-II population per family and objective
    gen: int = 10                  # generations
    seed: int = 1
    workers: int = 2
    families: tuple = COMPARED
    regimes: tuple = ("paper", "fast")
    uncertainty: float = 0.0       # > 0: also each family's robust front (worst case over +-this frequency error)

    def __post_init__(self) -> None:
        bad = [f for f in self.families if f not in ALLOWED]
        if bad:
            raise ValueError(f"families {list(self.families)}: {bad[0]!r} is not one; choose from {', '.join(ALLOWED)}")
        if "double_s" not in self.families:
            raise ValueError(f"families {list(self.families)}: double_s is needed among them (scheme B and the "
                             "verdict's baseline)")
        bad = [r for r in self.regimes if r not in ("paper", "fast")]
        if bad or not self.regimes:
            raise ValueError(f"regimes {list(self.regimes)}: choose among paper, fast")

    def overrides(self, regime: str) -> dict:
        """The scenario overrides of a regime: none for the paper's, the fast bounds."""
        return {} if regime == "paper" else bounds_overrides(*FAST)


FLOOR_MM = 1e-9          # 1 pm: the log axis's floor (a synchronised or shaped law can reach ~0)


def _log(v):
    """log10 of a vibration (mm), floored at FLOOR_MM."""
    return np.log10(np.maximum(v, FLOOR_MM))


def _front(res: dict) -> tuple[np.ndarray, np.ndarray]:
    feas = np.all(res["G"] <= 0, axis=1)
    return res["X"][feas], res["F"][feas]


def _near_b(T: float, T_B: float) -> bool:
    """Whether a duration T (s) is within +-WINDOW of scheme B's T_B (s)."""
    return abs(T - T_B) <= WINDOW * T_B


def _best_in_window(res: dict, T_B: float) -> dict | None:
    """The least vibration among a run's feasible evaluations with |T - T_B| <= 1 % T_B."""
    rows = [e for e in res["evaluations"] if e["status"] == "ok" and np.all(e["G"] <= 0) and _near_b(e["F"][0], T_B)]
    if not rows:
        return None
    e = min(rows, key=lambda r: r["F"][2])
    return {"x": np.asarray(e["X"]).tolist(), "Ob1_s": float(e["F"][0]), "Ob2_J": float(e["F"][1]),
            "vibration_mm": float(e["F"][2]), "candidates_in_window": len(rows)}


def _ranked_near_b(fams: dict, at: dict, vib: str, T_B: float) -> list[tuple[float, str, bool]]:
    """(vibration mm, family, from B's limits) per family, least first: the least of its search's
    feasible evaluations within +-1 % of B's duration and of its own evaluation at B's limits
    when that is feasible and within the window too (a search need not sample B's limits)."""
    metric = VIBRATION[vib].metric
    out = []
    for f, v in fams.items():
        found = None if v["best_at_scheme_B_duration"] is None else (v["best_at_scheme_B_duration"]["vibration_mm"], False)
        b = at.get(f)
        if b is not None and b.get("feasible") and b.get(metric) is not None and _near_b(b["Ob1_s"], T_B) \
                and (found is None or b[metric] < found[0]):
            found = (float(b[metric]), True)
        if found is not None:
            out.append((found[0], f, found[1]))
    return sorted(out)


def common_frame(frames: list[ObjectiveFrame]) -> ObjectiveFrame:
    """One frame holding every family's: the smallest ideal and the largest nadir."""
    return ObjectiveFrame(tuple(np.min([f.ideal for f in frames], axis=0)),
                          tuple(np.max([f.nadir for f in frames], axis=0)))


def at_scheme_b(plan: Plan, families, x_B) -> dict:
    """Every family at scheme B's limits (the quintic at B's duration, the jerk-limited laws at its
    j_max): their metrics."""
    b = law_at(plan, "double_s", x_B)
    laws = {f: law_at(plan, f, FAMILIES[f].x_like(x_B, b.duration)) for f in families}
    out = {}
    for f, (m, _) in zip(laws, evaluate(plan, list(laws.values()))):
        d = m.as_dict()
        out[f] = {k: d.get(k) for k in REPORTED}
    base = out["double_s"]
    for row in out.values():
        row["vs_double_s"] = {k: row[k] / base[k] for k in ("Ob1_s", "Ob2_J", "cruise_vibration_rms_mm",
                                                            "residual_rms_mm") if base[k]}
    return out


def compare_laws(cs: CompareSettings, out_dir: str | Path, log=print,
                 optimise: Callable[[RunSettings, Path], dict] | None = None) -> dict:
    """Run everything (each run resumes from its own checkpoint under OUT/runs; ``optimise``
    runs one, by default :func:`run_optimisation`; all on one pool of ``cs.workers`` processes,
    :func:`weld_robot.optimisation.runner.shared_pool`); return what laws.json holds."""
    with shared_pool(cs.workers):
        return _compare_laws(cs, out_dir, log, optimise)


def _compare_laws(cs: CompareSettings, out_dir, log, optimise) -> dict:
    out_dir = Path(out_dir)
    run_one = optimise or (lambda run, where: run_optimisation(run, where, log=log))
    total = len(cs.regimes) * (1 + len(METRICS) * len(cs.families) * (2 if cs.uncertainty else 1))
    bar = progress_bar(total, "compare_laws runs", "run")

    def optimise(run: RunSettings, where: Path) -> dict:
        res = run_one(run, where)
        bar.update(1)
        return res

    settings = {f.name: getattr(cs, f.name) for f in dc.fields(cs)} | {"scenario": cs.scenario.source,
                                                                        "scenario_overrides": cs.scenario.overrides}
    base = make_plan(cs.scenario)                    # the path tables, once; each stepping re-tabulates
    bound = time_optimal_bound(base)                 # the same seam and limits in every regime
    result = {"settings": settings, "window": WINDOW, "regimes": {},
              "time_optimal_bound": {"duration_s": bound.duration_s, "binding": list(bound.binding),
                                     "definition": "the seam's minimum rest-to-rest time under Eq 58's joint speed, "
                                                   "acceleration and motor torque limits, no jerk limit (TOPP-RA)"}}
    for regime in cs.regimes:
        overrides = cs.overrides(regime)
        # scheme B: the paper's rule on the dual-S's Eq 57 front
        problem = prepare_problem(cs.scenario, overrides=overrides)
        runs = out_dir / "runs" / regime
        log(f"{regime}: the dual-S on Eq 57 (scheme B)")
        res = optimise(RunSettings(problem, pop=cs.pop, gen=cs.gen, seed=cs.seed, workers=cs.workers),
                       runs / "double_s-eq57")
        x_B = res["X"][pick_schemes(res)["B"]].tolist()
        T_B = law_at(base, "double_s", x_B).duration
        reg = {"bounds": [b.tolist() for b in problem.bounds()], "scheme_B": {"x": x_B, "duration_s": T_B},
               "objectives": {}}
        for vib in METRICS:
            problems = prepare_problems(cs.scenario, laws=cs.families, vibration=vib, overrides=overrides)
            settings, measured = problems[0].stepping, problems[0].guard["measured_worst_change"]
            log(f"{regime} / {vib}: {settings.describe()}")
            runs_v = _run_families(cs, problems, runs, vib, optimise, lambda fam: log(f"{regime} / {vib}: {fam}"))
            frame = common_frame([r["frame"] for r in runs_v.values()])
            frame2 = ObjectiveFrame((frame.ideal[0], frame.ideal[2]), (frame.nadir[0], frame.nadir[2]))
            frame_log = _log_frame(frame)
            fams = {}
            for fam, r in runs_v.items():
                X, F = _front(r)
                fams[fam] = {"front": {"x": X.tolist(), "F": F.tolist()}, "evaluations": r["n_eval"],
                             "hypervolume": frame.hypervolume(F),
                             "hypervolume_time_vibration": frame2.hypervolume(F[:, [0, 2]]) if len(F) else 0.0,
                             "hypervolume_time_log_vibration": _hypervolume_time_log(frame_log, F),
                             "best_at_scheme_B_duration": _best_in_window(r, T_B)}
            reg["objectives"][vib] = {"objectives": objective_names(vib), "evaluator": dc.asdict(settings),
                                      "guard_measured": measured,
                                      "frame": {"ideal": frame.ideal, "nadir": frame.nadir},
                                      "families": fams}
            if cs.uncertainty:
                reg["objectives"][vib]["robust"] = _robust_fronts(cs, vib, overrides, settings, runs, T_B, optimise, log)
        # every family at B, on the last objective's stepping (the residual's: it simulates the hold)
        reg["scheme_B"]["evaluator"] = dc.asdict(settings)
        reg["at_scheme_B"] = at_scheme_b(restep(base, settings), cs.families, x_B)
        reg["verdict"] = verdict(regime, reg)
        result["regimes"][regime] = reg
        log(reg["verdict"])
    bar.close()
    return result


def _robust_fronts(cs: CompareSettings, vib: str, overrides: dict, settings, runs: Path, T_B: float,
                   optimise, log) -> dict:
    """Each family's robust front: NSGA-II on the worst case of ``vib`` over +-cs.uncertainty
    frequency error (the nominal run's fidelity), on one frame of (time, log10 worst vibration)."""
    problems = prepare_problems(cs.scenario, laws=cs.families, vibration=vib, stepping=settings,
                                uncertainty=cs.uncertainty, overrides=overrides)
    results = _run_families(cs, problems, runs, f"{vib}-robust", optimise,
                            lambda fam: log(f"{vib}, robust over +-{cs.uncertainty:.0%}: {fam}"))
    frame_log = _log_frame(common_frame([r["frame"] for r in results.values()]))
    out = {"band": cs.uncertainty, "families": {}}
    for fam, r in results.items():
        X, F = _front(r)
        out["families"][fam] = {"front": {"x": X.tolist(), "F": F.tolist()},
                                "hypervolume_time_log_vibration": _hypervolume_time_log(frame_log, F),
                                "best_at_scheme_B_duration": _best_in_window(r, T_B)}
    return out


def _run_families(cs: CompareSettings, problems: list, runs: Path, suffix: str, optimise, announce) -> dict:
    """Each family's run of its problem (checkpointed under runs/FAMILY-SUFFIX): {family: result}."""
    out = {}
    for fam, p in zip(cs.families, problems):
        announce(fam)
        out[fam] = optimise(RunSettings(p, pop=cs.pop, gen=cs.gen, seed=cs.seed, workers=cs.workers),
                            runs / f"{fam}-{suffix}")
    return out


def _log_frame(frame: ObjectiveFrame) -> ObjectiveFrame:
    """A frame of (time, log10 vibration) from a frame of (time, energy, vibration)."""
    return ObjectiveFrame((frame.ideal[0], _log(frame.ideal[2])), (frame.nadir[0], _log(frame.nadir[2])))


def _hypervolume_time_log(frame_log: ObjectiveFrame, F: np.ndarray) -> float:
    """The hypervolume of a front F (m, 3) on (time, log10 vibration) in ``frame_log`` (0 if empty)."""
    return frame_log.hypervolume(np.c_[F[:, 0], _log(F[:, 2])]) if len(F) else 0.0


def verdict(regime: str, reg: dict) -> str:
    """The synchronised dual-S against the dual-S, ZVD and the quintic at scheme B, in numbers."""
    at = reg["at_scheme_B"]
    d = at["double_s"]
    x = reg["scheme_B"]["x"]
    text = [f"{regime} regime, scheme B (v {x[0]:.4g} m/s, a {x[1]:.4g} m/s^2, j {x[2]:.4g} m/s^3; "
            f"T {d['Ob1_s']:.3f} s): dual-S cruise {d['cruise_vibration_rms_mm'] * 1e3:.3g} µm RMS, residual "
            f"{d['residual_rms_mm'] * 1e3:.3g} µm RMS."]
    for fam in ("synced_double_s", "zvd_double_s", "zv_double_s", "quintic"):
        if fam not in at:
            continue
        name = FAMILIES[fam].title + (" of B's duration" if FAMILIES[fam].variables == DURATION else "")
        r = at[fam]["vs_double_s"]
        text.append(f"{name} at the same limits: cruise x{r['cruise_vibration_rms_mm']:.3f}, residual "
                    f"x{r['residual_rms_mm']:.3f}, time {r['Ob1_s'] - 1:+.1%}, energy {r['Ob2_J'] - 1:+.1%}"
                    + ("" if at[fam]["feasible"] else " (infeasible)") + ".")
    for vib in reg["objectives"]:
        fams = reg["objectives"][vib]["families"]
        ranked = _ranked_near_b(fams, at, vib, d["Ob1_s"])
        if ranked:
            text.append(f"On the {vib} objective, within +-1 % of B's duration the best found is "
                        + ", ".join(f"{f} {v * 1e3:.3g} µm" + (" (at B's limits)" if where else "")
                                    for v, f, where in ranked)
                        + f": {ranked[0][1]} the least"
                        + "; hypervolume (one frame) of (time, energy, vibration) "
                        + ", ".join(f"{f} {fams[f]['hypervolume']:.3f}" for f in fams)
                        + ", of (time, log vibration) "
                        + ", ".join(f"{f} {fams[f]['hypervolume_time_log_vibration']:.3f}" for f in fams) + ".")
        robust = reg["objectives"][vib].get("robust")
        if robust:
            rb = {f: v["best_at_scheme_B_duration"] for f, v in robust["families"].items()}
            ranked = sorted((v["vibration_mm"], f) for f, v in rb.items() if v is not None)
            if ranked:
                text.append(f"With the model's frequencies off by up to +-{robust['band']:.0%}, the least worst-case "
                            f"{vib} within +-1 % of B's duration: " + ", ".join(f"{f} {v * 1e3:.3g} µm" for v, f in ranked)
                            + f" ({ranked[0][1]} wins when the model is off).")
    return " ".join(text)

"""results/paper/summary.md: our numbers beside the paper's Table 4, Table 6 and the 43 % claim."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from weld_robot import paper
from weld_robot.atomic import write_atomic
from weld_robot.reports.program import program_lines

TASK_TITLES = {"reconstructed": "our reconstructed arc", "paper-length": "the paper's arc length"}


def _table4(modal: dict) -> list[str]:
    lines = ["## Table 4: natural frequencies at θ = [0, 90°, 0, 0, 0, 0]", "",
             "Modes are paired the way a hammer test at the torch would see them: the modes whose torch "
             "displacement is at least 5 % of the largest, in ascending frequency (a rotor ringing on its servo "
             "stiffness is listed in modal.json, flagged, never paired).", "",
             "| | f1 (Hz) | f2 (Hz) | f3 (Hz) |", "|---|---|---|---|",
             "| experiment (paper) | " + " | ".join(f"{x:.3f}" for x in paper.TABLE4_EXPERIMENT_HZ) + " |",
             "| paper's model | " + " | ".join(f"{x:.3f}" for x in paper.TABLE4_MODEL_HZ) + " |",
             "| **ours** (mode) | " + " | ".join(f"{p['model_hz']:.3f} ({p['mode_index'] + 1})" for p in modal["paired_modes"]) + " |",
             "| our error vs experiment | " + " | ".join(f"{p['relative_error']:+.1%}" for p in modal["paired_modes"]) + " |",
             "| our virtual hammer test peaks | " + " | ".join(f"{x:.3f}" for x in modal["hammer_peaks_matched_to_first3_hz"]) + " |",
             ""]
    for k, p in enumerate(modal["paired_modes"], 1):
        lines.append(f"- f{k}: {p['dominant']}.")
    fit = modal["fitted_parameters"]
    lines += ["", "Fitted (f1 and f2; f3 is a prediction): " + ", ".join(
        f"{k} = {v['value']:.4g} N/m (bounds {v['lower']:.0e}-{v['upper']:.0e}{', AT A BOUND' if v['at_bound'] else ''})"
        for k, v in fit.items()) + ".  Implied densities of the beams: " + ", ".join(
        f"{k} {v:.0f}" for k, v in modal["implied_density_kg_m3"].items()) + " kg/m³ (models/README.md).", ""]
    em = modal["effective_mass"]
    x, y, z = em["first3_per_direction_over_total"]
    lines += [f"Modal effective mass of the first three modes (textbook: Γ² over the total mass, per direction): "
              f"**x {x:.1%}, y {y:.2%}, z {z:.1%}** (total {', '.join(f'{m:.2f}' for m in em['total_per_direction_kg'])} kg).  "
              f"The paper's {paper.EFFECTIVE_MASS_FIRST3:.2%} is not defined there and cannot be compared with these.  "
              f"Summing the three directions over the links' moving mass ({em['moving_mass_kg']:.2f} kg) gives "
              f"{em['first3_translations_over_moving_mass']:.1%}, close to it, but that ratio is not a standard "
              f"quantity: over all modes it reaches {em['all_modes_translations_over_moving_mass']:.0%}.  Definition: "
              + em["definition"], "",
              "![modes](modal/mode_shapes.png)", "", "![hammer](modal/hammer_frf.png)", "",
              "![along path](modal/frequencies_along_path.png)", ""]
    return lines


def _feasible(s: dict) -> str:
    return "feasible under Eq 58" if s["feasible"] else f"INFEASIBLE under Eq 58 ({s['binding_constraint']})"


def _conclusions(modal: dict, tasks: dict, compare: dict, on_seam: dict | None = None,
                 robust: dict | None = None) -> list[str]:
    """What a welding engineer reads first: the schemes, how fast against the bound, the fast
    regime's quoted point, and at which poses the frequencies hold."""
    first = next(iter(tasks.values()))
    sch = first["schemes"]
    a, b, c = sch["A"], sch["B"], sch["C"]
    bound = a["time_optimal_bound_s"]
    lines = ["## Conclusions", "",
             "- **Schemes** (paper Sec 5.2), among the front's feasible points: **A** the least time, **B** the least "
             "vibration (Eq 57), **C** the least energy.  " + (
                 f"Here B and C are the same candidate (T = {b['Ob1_s']:.3f} s): on this front the least Eq 57 and the "
                 "least energy fall on the same slow motion (both shrink as the accelerations do), so the paper's two "
                 "distinct schemes do not appear." if (b["v_max_m_s"], b["a_max_m_s2"], b["j_max_m_s3"]) ==
                 (c["v_max_m_s"], c["a_max_m_s2"], c["j_max_m_s3"]) else
                 f"B takes {b['Ob1_s']:.3f} s and C {c['Ob1_s']:.3f} s."),
             f"- **How fast.** The paper's scheme A takes {paper.TABLE6['A']['Ob1_s']} s; ours {a['Ob1_s']:.3f} s "
             f"({_feasible(a)}).  The seam's time-optimal bound under Eq 58's joint speed, acceleration and motor "
             f"torque limits (TOPP-RA, no jerk limit) is **{bound:.3f} s**: scheme A takes "
             f"{a['duration_over_time_optimal_bound']:.2f} times it (the paper's bounds on v_max, a_max, j_max, "
             "not the arm, keep it slow).  Binding at the bound: " + "; ".join(a["time_optimal_binding"]) + "."]
    fast = compare.get("fast_headline")
    if fast is not None:
        d, s_ = fast["double_s"], fast["synced_double_s"]
        x = fast["limits"]
        lines.append(f"- **Fast regime** (beyond the paper), at v_max {x[0]} m/s, a_max {x[1]} m/s², j_max {x[2]} m/s³: "
                     f"the dual-S takes {d['duration_s']:.3f} s ({d['duration_over_time_optimal_bound']:.2f} × the bound), "
                     f"cruise RMS {d['cruise_vibration_rms_mm'] * 1e3:.3g} µm, residual RMS {d['residual_rms_mm'] * 1e3:.3g} µm, "
                     f"{_feasible(d)}; the mode-synchronised dual-S at the same limits takes {s_['duration_s']:.3f} s, "
                     f"cruise {s_['cruise_vibration_rms_mm'] * 1e3:.3g} µm, residual {s_['residual_rms_mm'] * 1e3:.3g} µm, "
                     f"{_feasible(s_)}.  Nearest limit of the dual-S: {d['binding_constraint']}.")
        lines += _jerk_limited(fast)
    if on_seam is not None and "scheme B" in on_seam["errors"]:
        rows = on_seam["errors"]["scheme B"]
        lines.append(f"- **Is the torch on the seam?** Uncompensated, the torch hangs {rows['none']['path_error_max_mm']:.2f} mm "
                     f"off the seam at scheme B (the structure's gravity sag, first mode ≈ 6 Hz: g/ω² ≈ 5–7 mm), while Eq 57 "
                     f"counts micrometres.  Commanding the seam minus the predicted sag leaves "
                     f"{rows['static']['path_error_max_mm'] * 1e3:.3g} µm; planned with a 20 % stiffness error it leaves "
                     + " and ".join(f"{rows[m]['max_over_uncompensated']:.0%}" for m in rows if m.startswith("static, plan"))
                     + " of the sag."
                     + _fast_on_seam(on_seam["errors"]))
    if robust is not None:
        w = robust["laws"][robust["winner"]]
        lines.append(f"- **When the model is {robust['band']:.0%} off**, at the fast point: {robust['winner']} "
                     f"({w['time_vs_double_s']:+.1%} time) keeps its worst cruise ×{w['worst_cruise_vs_double_s_nominal']:.3f} "
                     f"and worst residual ×{w['worst_residual_vs_double_s_nominal']:.3f} of the nominal dual-S's.")
    f_path = np.asarray(modal["frequencies_along_path"]["frequencies_hz"])[:, 0]
    lines += [f"- **Frequencies and poses.** Table 4's {modal['paired_modes'][0]['model_hz']:.3f} Hz first mode holds at "
              f"Table 4's test pose θ = [0, 90°, 0, 0, 0, 0]; along the welding arc the arm is posed differently and its "
              f"first mode runs {f_path.max():.2f} → {f_path.min():.2f} Hz, which is what the timing sees.",
              "- **Eq 57** adds millimetres and radians (Table 6 does); below it is split into translation (mm) and "
              "rotation (mrad) as well.", ""]
    return lines


def _jerk_limited(fast: dict) -> list[str]:
    """The fastest jerk-limited timing at the fast point's j_max (a bullet; none when not run)."""
    if "jerk_limited" not in fast:
        return []
    d, jl, rj = fast["double_s"], fast["jerk_limited"], fast["robust_jerk_limited"]
    j = fast["limits"][2]
    return [f"- **The fastest jerk-limited timing** at j_max {j} m/s³ (the least duration under Eq 58 at every s and "
            f"that path jerk limit, `jerk_limited`): {jl['duration_s']:.3f} s ({jl['duration_over_time_optimal_bound']:.2f} × "
            f"the bound, {1 - jl['duration_s'] / d['duration_s']:.1%} faster than the dual-S above), {_feasible(jl)}, "
            f"cruise RMS {jl['cruise_vibration_rms_mm'] * 1e3:.3g} µm, residual RMS {jl['residual_rms_mm'] * 1e3:.3g} µm.  "
            f"Its robust variant (`robust_jerk_limited`, re-timed for the structure's modes over ±10 % of their "
            f"frequencies) takes {rj['duration_s']:.3f} s, cruise {rj['cruise_vibration_rms_mm'] * 1e3:.3g} µm, residual "
            f"{rj['residual_rms_mm'] * 1e3:.3g} µm, {_feasible(rj)}.  `weld-robot jerk` compares them with the fastest "
            "feasible dual-S at each jerk limit, and their worst cases over the frequency error."]


def _fast_on_seam(errors: dict) -> str:
    """The fast point's path error with the static and the dynamic compensation (a sentence)."""
    fast = next((rows for name, rows in errors.items() if name.startswith("fast")), None)
    if fast is None or "dynamic" not in fast:
        return ""
    return (f"  At the fast point the ringing is what the static correction leaves ({fast['static']['path_error_max_mm']:.3g} mm); "
            f"the dynamic feed-forward leaves {fast['dynamic']['path_error_max_mm']:.3g} mm "
            f"({_percent(fast['dynamic']['max_over_uncompensated'])} of the uncompensated), "
            f"{'feasible' if fast['dynamic']['feasible'] else 'INFEASIBLE'} under Eq 58.")


def _percent(x: float) -> str:
    """A fraction as a percentage with two significant digits, never in e-notation."""
    p = 100 * x
    return f"{p:.0f} %" if p >= 10 else f"{p:.2g} %"


def _on_seam(on_seam: dict | None) -> list[str]:
    """Is the torch on the seam: the path error table, without and with compensation."""
    if on_seam is None:
        return []
    modes = list(next(iter(on_seam["errors"].values())))
    lines = ["## Is the torch on the seam? Path error and deflection compensation (beyond the paper)", "",
             "The torch path error is the torch's pose minus the seam's at the same arc length (the static gravity "
             "sag, the quasi-static response to the accelerations and the ringing), its position part's maximum over "
             "the weld (the constant-speed phase) in mm; `static` commands the seam minus the predicted sag "
             "(iterated to a fixed point at the commanded pose); `dynamic` also adds to the joints the feed-forward "
             "D(s) u(t) that moves the rigid torch against its quasi-static deflection under the motion's load "
             "(`weld_robot/along_path/feedforward.py`), which cancels most of the ringing as well; `plan stiffness ×K` "
             "plans the correction on a structure K times as stiff and evaluates it on the nominal one (a 20 % model "
             "error).  Definitions: `weld_robot/evaluation/path_error.py`.", "",
             "| point | " + " | ".join(modes) + " | Eq 58 |", "|---|" + "---|" * (len(modes) + 1)]
    for name, rows in on_seam["errors"].items():
        cells = [f"{rows[m]['path_error_max_mm']:.3g} mm ({_percent(rows[m]['max_over_uncompensated'])})" for m in modes]
        broken = [m for m in modes if not rows[m]["feasible"]]
        verdict = "feasible" if not broken else "INFEASIBLE: " + ", ".join(broken)
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {verdict} |")
    comp = on_seam["compensation"]["static"]
    lines += ["", f"The static compensation converged in {comp['iterations']} iterations (last change "
              f"{comp['last_change']:.1e} m); the sag at the commanded poses, which it removes, is {comp['corrected_sag_mm']['start']:.2f} mm at the seam's start, "
              f"{comp['corrected_sag_mm']['middle']:.2f} mm mid-way and {comp['corrected_sag_mm']['end']:.2f} mm at its end.  What the static correction leaves "
              "where the arm moves fast is the ringing; the dynamic feed-forward removes most of it, and so, without "
              "touching the path, does a structure-aware law (below).  The dynamic one relies on the model's "
              "frequencies (its `plan stiffness` columns); it follows the law averaged over "
              "`compensation.feedforward_window` (so that the commanded joint rates and accelerations do not jump "
              "at the law's jerk switches; the motion is longer by that window).", "", "![path error](path_error/path_error.png)", ""]
    return lines


def _table6(tasks: dict) -> list[str]:
    """Table 6 on every task: each task's NSGA-II schemes beside the paper's."""
    names = list(tasks)
    head = "| scheme | quantity | paper | " + " | ".join(TASK_TITLES.get(n, n) for n in names) + " |"
    lines = ["## Table 6: Pareto schemes, on both tasks", "",
             "Arc length: " + ", ".join(f"{TASK_TITLES.get(n, n)} {t['model']['arc_length_m']:.4f} m" for n, t in tasks.items())
             + f" (Table 6 implies {paper.IMPLIED_ARC_LENGTH_M} m).", "",
             head, "|---|---|---|" + "---|" * len(names)]
    for k, p in paper.TABLE6.items():
        for key, label, fmt in (("v_max", "v_max (m/s)", ".4f"), ("a_max", "a_max (m/s²)", ".4f"),
                                ("j_max", "j_max (m/s³)", ".4f"), ("Ob1_s", "Ob1 (s)", ".3f"), ("Ob2_J", "Ob2 (J)", ".2f"),
                                ("Ob3_mm", "Eq 57 Ob3 (mm + rad)", ".3g"), ("rms_translation_mm", "  translation (mm)", ".3g"),
                                ("rms_rotation_mrad", "  rotation (mrad)", ".3g"), ("feasible", "feasible (Eq 58)", "")):
            ours = []
            for n in names:
                s = tasks[n]["schemes"][k]
                if key == "rms_rotation_mrad":
                    value = s["rms_rotation_rad"] * 1e3
                else:
                    value = s[{"v_max": "v_max_m_s", "a_max": "a_max_m_s2", "j_max": "j_max_m_s3"}.get(key, key)]
                ours.append("yes" if value is True else "NO" if value is False else f"{value:{fmt}}")
            lines.append(f"| {k} | {label} | {p.get(key, '—')} | " + " | ".join(ours) + " |")
    lines += ["", "Table 6's own limits on each task (the profile and the whole pipeline): durations " + "; ".join(
        f"{TASK_TITLES.get(n, n)}: " + ", ".join(f"{k} {v['Ob1_s']:.3f} s" for k, v in t["table6_limits"].items())
        for n, t in tasks.items()) + " (paper: " + ", ".join(f"{k} {p['Ob1_s']}" for k, p in paper.TABLE6.items()) + " s).", ""]
    for n, t in tasks.items():
        lines += [f"![front, {TASK_TITLES.get(n, n)}]({t['dir']}/optimize/fig11_pareto.png)", ""]
    return lines


def _exhaustive(ex: dict | None, run: dict) -> list[str]:
    if ex is None:
        return []
    fin, every = ex["final_front"], ex["every_evaluation"]
    return ["## The NSGA-II front against the exhaustive grid", "",
            f"An exhaustive {ex['grid_per_variable']}^3 grid over the bounds ({ex['points']} candidates, "
            f"{ex['seconds']:.0f} s) has a front of {ex['front_size']} points, hypervolume "
            f"{ex['hypervolume_exhaustive']:.4f} in the frame of the bounds' corners.  The run's final front "
            f"({fin['points']} points, population {run['pop']}) reaches {fin['fraction']:.3f} of it; the "
            f"non-dominated points of all its {ex['evaluations']} evaluations "
            f"({every['points']} points) reach {every['fraction']:.3f}."
            + (f"  A front of {ex['grid_subset_of_final_size']['points']} points cannot cover a dense "
               f"three-objective front: as many points of the grid front, chosen greedily for hypervolume, reach "
               f"{ex['grid_subset_of_final_size']['fraction']:.3f} of it."
               if "grid_subset_of_final_size" in ex else "")
            + (f"  Beyond the paper, SMS-EMOA with the same operators and budget (it keeps the points that "
               f"add the most hypervolume in this frame, not NSGA-II's crowding distance; "
               f"`optimize_sms_emoa/`) reaches {ex['sms_emoa']['final_front']['fraction']:.3f} with its final front, "
               f"{ex['sms_emoa']['every_evaluation']['fraction']:.3f} with all its evaluations."
               if "sms_emoa" in ex else ""), "",
            "![fronts](optimize/fig11_pareto.png)", ""]


def _structure_aware(compare: dict, laws: dict | None) -> list[str]:
    """Timing that knows the structure: the laws at scheme B, and compare_laws' verdicts."""
    lines = ["## Timing that knows the structure (beyond the paper)", "",
             "Weld-quality metrics: the oscillation through the constant-speed phase (motion-induced torch "
             "displacement minus its quasi-static part) and the residual after the stop, RMS.", "",
             "| law | T (s) | energy (J) | cruise RMS (µm) | residual RMS (µm) | Eq 57 (mm + rad) | Eq 58 |", "|---|---|---|---|---|---|---|"]
    for k in ("dual_s_B", "synced_B_limits", "synced_at_B_duration", "zvd_at_B_duration", "dual_s_B_zvd", "quintic"):
        r = compare["laws"][k]
        lines.append(f"| {k} | {r['duration_s']:.3f} | {r['energy_J']:.3f} | {r['cruise_vibration_rms_mm'] * 1e3:.3g} | "
                     f"{r['residual_rms_mm'] * 1e3:.3g} | {r['Ob3_mm']:.4g} | {'feasible' if r['feasible'] else 'INFEASIBLE'} |")
    lines += ["", compare["structure_aware_verdict"], ""]
    if laws is not None:
        lines += [f"`compare_laws` (population {laws['settings']['pop']}, {laws['settings']['gen']} generations per "
                  "family and objective):", ""]
        lines += [f"- {reg['verdict']}" for reg in laws["regimes"].values()]
        lines += ["", "![laws](laws/laws.png)", ""]
    return lines


def _robust(robust: dict | None) -> list[str]:
    """When the model is off: every family's worst case over the band at the fast point."""
    if robust is None:
        return []
    band, x = robust["band"], robust["limits"]
    lines = [f"## When the model is {band:.0%} off (beyond the paper)", "",
             f"At v_max {x[0]} m/s, a_max {x[1]} m/s², j_max {x[2]} m/s³ every law is tuned to the nominal model and "
             f"evaluated with every natural frequency scaled over ±{band:.0%} (5 points): the worst case against the "
             "dual-S's nominal value.", "",
             "| law | time vs dual-S | worst cruise | worst residual |", "|---|---|---|---|"]
    for f, r in robust["laws"].items():
        lines.append(f"| {f} | {r['time_vs_double_s']:+.1%} | {r['robust_cruise_worst_mm'] * 1e3:.3g} µm "
                     f"(×{r['worst_cruise_vs_double_s_nominal']:.3f}) | {r['robust_residual_worst_mm'] * 1e3:.3g} µm "
                     f"(×{r['worst_residual_vs_double_s_nominal']:.3f}) |")
    lines += ["", f"Within +8 % of the dual-S's time, **{robust['winner']}** keeps the least worst-case residual.", "",
              "![insensitivity](robustness/insensitivity.png)", ""]
    return lines


def write_summary(out_dir: Path, modal: dict, tasks: dict, compare: dict, tracking: dict, run: dict,
                  exhaustive: dict | None = None, laws: dict | None = None, on_seam: dict | None = None,
                  robust: dict | None = None, program: dict | None = None) -> Path:
    """summary.md; ``tasks`` maps a task name to its model summary, schemes and Table 6 limits;
    ``exhaustive`` the grid's summary and the run held to it (None: no grid); ``laws`` the
    families' comparison (None: not run); ``program`` the weld program's program.json (None: not
    run)."""
    lines = ["# Reproduction of Ban et al. (MSSP 2024): summary", "",
             f"Generated by `experiments/reproduce_paper.py` (population {run['pop']}, "
             f"{run['gen']} generations, seed {run['seed']}, {run['workers']} workers; {run['evaluations']} "
             f"evaluations on both tasks in {run['seconds']:.0f} s).", ""]
    lines += _conclusions(modal, tasks, compare, on_seam, robust)
    lines += ["![arm](arm_poses.png)", ""]
    lines += _on_seam(on_seam)
    lines += _table4(modal)
    lines += _table6(tasks)
    lines += _exhaustive(exhaustive, run)
    first = next(iter(tasks.values()))
    lines += ["Ob3 is Eq 57 over the motion-induced elastic displacement (translations mm + rotations rad); "
              "the total including the gravity sag's change along the path is "
              + ", ".join(f"{k} {s['Ob3_total_mm']:.3f} mm" for k, s in first["schemes"].items()) + ".", "",
              f"Scheme B tracked by the synchronous controller on the plant: max torch error "
              f"{tracking['max_position_error_m']:.2g} m, {tracking['max_orientation_error_rad']:.2g} rad.", "",
              "![torch](track_B/torch_pose.png)", "", "![joints](scheme_B/joints.png)", "",
              "![vibration](scheme_B/torch_vibration.png)", "",
              "## The quintic comparison (Fig 18) and the 43 % claim", "",
              "| law | T (s) | energy (J) | Ob3 (mm + rad) | residual RMS (mm) | its Ob3 vs dual-S B | its residual vs dual-S B |",
              "|---|---|---|---|---|---|---|"]
    for k, r in compare["laws"].items():
        c = r["change_vs_dual_s_B"]
        lines.append(f"| {k} | {r['duration_s']:.3f} | {r['energy_J']:.3f} | {r['Ob3_mm']:.4g} | "
                     f"{r['residual_rms_mm']:.3g} | {c['Ob3_mm']:+.1%} | {c['residual_rms_mm']:+.1%} |")
    lines += ["", f"Paper: energy {paper.QUINTIC['energy_change']:+.2%}, vibration {paper.QUINTIC['Ob3_change']:+.0%} "
              f"for the dual-S against the quintic.  Ours: energy {compare['energy_change_dual_s_vs_quintic']:+.2%}, "
              f"Eq 57 {compare['Ob3_change_dual_s_vs_quintic']:+.1%}, residual "
              f"{compare['residual_change_dual_s_vs_quintic']:+.1%}.", "", compare["verdict"], "",
              "![compare](compare/fig18_compare.png)", ""]
    lines += _structure_aware(compare, laws)
    lines += _robust(robust)
    lines += program_lines(program, "program")
    return write_atomic(Path(out_dir) / "summary.md", "\n".join(lines))

"""results/paper/summary.md: our numbers beside the paper's Table 4, Table 6 and the 43 % claim."""
from __future__ import annotations

from pathlib import Path

from weld_robot import paper
from weld_robot.atomic import write_atomic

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
    lines += [f"Modal effective mass of the first three modes over the three translations: "
              f"**{em['first3_translations_over_moving_mass']:.1%}** of the links' moving mass "
              f"({em['moving_mass_kg']:.2f} kg; paper: {paper.EFFECTIVE_MASS_FIRST3:.2%}).  Definition: "
              + em["definition"], "",
              "![modes](modal/mode_shapes.png)", "", "![hammer](modal/hammer_frf.png)", "",
              "![along path](modal/frequencies_along_path.png)", ""]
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
                                ("Ob3_mm", "Ob3 (mm)", ".3g")):
            ours = []
            for n in names:
                s = tasks[n]["schemes"][k]
                value = s[{"v_max": "v_max_m_s", "a_max": "a_max_m_s2", "j_max": "j_max_m_s3"}.get(key, key)]
                ours.append(f"{value:{fmt}}")
            lines.append(f"| {k} | {label} | {p[key]} | " + " | ".join(ours) + " |")
    lines += ["", "Table 6's own limits on each task (the profile and the whole pipeline): durations " + "; ".join(
        f"{TASK_TITLES.get(n, n)}: " + ", ".join(f"{k} {v['Ob1_s']:.3f} s" for k, v in t["table6_limits"].items())
        for n, t in tasks.items()) + f" (paper: " + ", ".join(f"{k} {p['Ob1_s']}" for k, p in paper.TABLE6.items()) + " s).", ""]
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
             "| law | T (s) | energy (J) | cruise RMS (um) | residual RMS (um) | Eq 57 (mm) |", "|---|---|---|---|---|---|"]
    for k in ("dual_s_B", "synced_B_limits", "synced_at_B_duration", "zvd_at_B_duration", "dual_s_B_zvd", "quintic"):
        r = compare["laws"][k]
        lines.append(f"| {k} | {r['duration_s']:.3f} | {r['energy_J']:.3f} | {r['cruise_vibration_rms_mm'] * 1e3:.3g} | "
                     f"{r['residual_rms_mm'] * 1e3:.3g} | {r['Ob3_mm']:.4g} |")
    lines += ["", compare["structure_aware_verdict"], ""]
    if laws is not None:
        lines += [f"`compare_laws` (population {laws['settings']['pop']}, {laws['settings']['gen']} generations per "
                  "family and objective):", ""]
        lines += [f"- {reg['verdict']}" for reg in laws["regimes"].values()]
        lines += ["", "![laws](laws/laws.png)", ""]
    return lines


def write_summary(out_dir: Path, modal: dict, tasks: dict, compare: dict, tracking: dict, run: dict,
                  exhaustive: dict | None = None, laws: dict | None = None) -> Path:
    """summary.md; ``tasks`` maps a task name to its model summary, schemes and Table 6 limits;
    ``exhaustive`` the grid's summary and the run held to it (None: no grid); ``laws`` the
    families' comparison (None: not run)."""
    lines = ["# Reproduction of Ban et al. (MSSP 2024): summary", "",
             f"Generated by `experiments/reproduce_paper.py` (population {run['pop']}, "
             f"{run['gen']} generations, seed {run['seed']}, {run['workers']} workers; {run['evaluations']} "
             f"evaluations on both tasks in {run['seconds']:.0f} s).", "", "![arm](arm_poses.png)", ""]
    lines += _table4(modal)
    lines += _table6(tasks)
    lines += _exhaustive(exhaustive, run)
    first = next(iter(tasks.values()))
    lines += [f"Ob3 is Eq 57 over the motion-induced elastic displacement (translations mm + rotations rad); "
              "the total including the gravity sag's change along the path is "
              + ", ".join(f"{k} {s['Ob3_total_mm']:.3f} mm" for k, s in first["schemes"].items()) + ".", "",
              f"Scheme B tracked by the synchronous controller on the plant: max torch error "
              f"{tracking['max_position_error_m']:.2g} m, {tracking['max_orientation_error_rad']:.2g} rad.", "",
              "![torch](track_B/torch_pose.png)", "", "![joints](scheme_B/joints.png)", "",
              "![vibration](scheme_B/torch_vibration.png)", "",
              "## The quintic comparison (Fig 18) and the 43 % claim", "",
              "| law | T (s) | energy (J) | Ob3 (mm) | residual RMS (mm) | Ob3 vs dual-S B | residual vs dual-S B |",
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
    return write_atomic(Path(out_dir) / "summary.md", "\n".join(lines))

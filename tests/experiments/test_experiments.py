"""Smoke tests: every experiment script runs in a temporary folder with shrunken settings."""
import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypervolume import frame_hypervolume
from weld_robot.trajectory.families import LAWS

ROOT = Path(__file__).resolve().parents[2]


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "experiments" / script), *args],
                          cwd=cwd, capture_output=True, text=True, timeout=600)


def test_track_arc_default_robot(tmp_path):
    r = run("track_arc.py", "--vmax", "0.2", "--amax", "0.5", "--jmax", "2", "--out", "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "out" / "tracking.json").read_text())
    assert s["arc_length_m"] == pytest.approx(0.2076, abs=1e-4)
    assert s["max_position_error_m"] < 1e-4
    for f in ("torch_pose.png", "joints.png"):
        assert (tmp_path / "out" / f).stat().st_size > 10_000


def test_track_arc_any_six_joint_arm(tmp_path):
    urdf = ROOT / "tests" / "data" / "six_r_arm.urdf"
    r = run("track_arc.py", "--model", str(urdf), "--frame", "tool0",
            "--q-start", "0", "-0.8", "1.2", "-0.4", "0.3", "0.2",
            "--q-end", "0.4", "-0.7", "1.0", "-0.3", "0.5", "0.1",
            "--radius", "0.5", "--centre", "0.3", "0.3", "0.6",
            "--vmax", "0.2", "--amax", "0.5", "--jmax", "2", "--gravity", "9.81", "--out", "o", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "o" / "tracking.json").read_text())
    assert s["max_position_error_m"] < 1e-4 and s["end_joint_error_rad"] < 1e-6


def test_track_arc_bad_input_is_one_clear_line(tmp_path):
    r = run("track_arc.py", "--radius", "0.05", "--out", "o", cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip() == ("track_arc: no arc of radius 0.05 m joins points 0.2066 m apart "
                                "(the chord must be at most 2R = 0.1 m)")
    r = run("track_arc.py", "--vmax", "-1", "--out", "o", cwd=tmp_path)
    assert r.returncode == 2 and "v_max = -1.0 must be a finite number > 0" in r.stderr


def test_modal_validation_meets_the_target(tmp_path):
    r = run("modal_validation.py", "--out", "m", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "m" / "modal.json").read_text())
    assert len(m["frequencies_hz"]) == 10
    paired = m["paired_modes"]
    assert [p["experiment_hz"] for p in paired] == [6.836, 15.625, 23.438]
    assert all(abs(p["relative_error"]) < 0.03 for p in paired)
    for p in paired:                      # a hammer at the torch sees them; each says what dominates
        assert p["torch_participation"] >= m["visible_threshold"] and "strain:" in p["dominant"]
        assert m["frequencies_hz"][p["mode_index"]] == p["model_hz"]
    rotor = [x for x in m["modes"] if not x["seen_at_torch"]]
    assert rotor and all(x["mode_index"] not in {p["mode_index"] for p in paired} for x in rotor)
    assert all(abs(d) < 0.02 for d in m["hammer_vs_eigen_relative_difference"])
    assert all(1500 <= rho <= 9000 for rho in m["implied_density_kg_m3"].values())
    assert set(m["fitted_parameters"]) == {"pins.right", "pins.left"}
    assert not any(v["at_bound"] for v in m["fitted_parameters"].values())
    em = m["effective_mass"]
    assert "Table 1" in em["definition"] and len(em["per_mode_per_direction"]) == 10
    np.testing.assert_allclose(np.square(em["participation_factors_per_mode_per_direction"]),
                               em["per_mode_per_direction"], rtol=1e-12)
    # per direction, the first three modes move a share of the total mass; the paper-like ratio
    # over the moving mass exceeds 1 over all modes (README: why it is not the textbook quantity)
    assert all(0 <= x <= 1 for x in em["first3_per_direction_over_total"])
    assert em["all_modes_translations_over_moving_mass"] > 1
    for f in ("mode_shapes.png", "frequencies_along_path.png", "hammer_frf.png"):
        assert (tmp_path / "m" / f).stat().st_size > 10_000


def test_modal_calibration_writes_back(tmp_path):
    params = tmp_path / "params.yaml"
    text = (ROOT / "models" / "params.yaml").read_text()
    assert "  right: 569490.0" in text
    params.write_text(text.replace("  right: 569490.0", "  right: 2.0e+06"))
    r = run("modal_validation.py", "--calibrate", "--params", str(params), "--out", "m", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "right: 2.0e+06" not in params.read_text()
    assert "# Radial and axial stiffness of the parallelograms' pins" in params.read_text()   # comments kept
    m = json.loads((tmp_path / "m" / "modal.json").read_text())
    assert m["fitted_parameters"]["pins.right"]["value"] == pytest.approx(569490.0, rel=1e-3)
    assert max(abs(p["relative_error"]) for p in m["paired_modes"]) < 0.03


def test_modal_validation_of_any_arm(tmp_path):
    r = run("modal_validation.py", "--scenario", str(ROOT / "tests" / "data" / "six_r_seam.yaml"), "--out", "m",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    m = json.loads((tmp_path / "m" / "modal.json").read_text())
    assert "paired_modes" not in m and len(m["frequencies_along_path"]["s_m"]) > 5
    assert m["modes"][0]["seen_at_torch"]


@pytest.mark.parametrize("limits, paper_T", [(("0.044", "0.037", "0.045"), 8.629), (("0.035", "0.036", "0.016"), 11.281),
                                             (("0.029", "0.016", "0.014"), 13.065)])
def test_the_paper_length_task_gives_table6_durations(tmp_path, limits, paper_T):
    v, a, j = limits
    r = run("simulate_candidate.py", "--task", "paper-length", "--vmax", v, "--amax", a, "--jmax", j, "--out", "c",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "c" / "candidate.json").read_text())
    assert c["arc_length_m"] == pytest.approx(0.2913, abs=1e-4)
    assert c["Ob1_s"] == pytest.approx(paper_T, rel=0.006)


def test_simulate_candidate(tmp_path):
    r = run("simulate_candidate.py", "--vmax", "0.044", "--amax", "0.037", "--jmax", "0.045", "--out", "c", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "c" / "candidate.json").read_text())
    for key in ("Ob1_s", "Ob2_J", "Ob3_mm", "rms_components", "constraints", "residual_rms_mm",
                "residual_peak_mm", "peak_motor_torque_Nm", "feasible"):
        assert key in c
    assert set(c["constraints"]) == {"position", "speed", "acceleration", "torque"}
    assert c["Ob1_s"] == pytest.approx(6.729, abs=1e-3)     # Table 6's A limits on our arc
    for f in ("joints.png", "torch_vibration.png"):
        assert (tmp_path / "c" / f).stat().st_size > 10_000


def test_quintic_vibration_scales_as_the_inverse_square_of_its_duration(tmp_path):
    """--duration reaches the law: in this quasi-static regime Eq 57 follows the path
    acceleration, which for a quintic scales as 1/T^2 (9 s against 11 s: (11/9)^2 = 1.49)."""
    ob3 = {}
    for T in ("9", "11"):
        q = run("simulate_candidate.py", "--law", "quintic", "--duration", T, "--out", T, cwd=tmp_path)
        assert q.returncode == 0, q.stderr
        ob3[T] = json.loads((tmp_path / T / "candidate.json").read_text())["Ob3_mm"]
    assert ob3["9"] / ob3["11"] == pytest.approx((11 / 9) ** 2, rel=0.05)


@pytest.mark.parametrize("args, message", [
    (["--vmax", "fast"], "simulate_candidate: argument --vmax: 'fast' is not a number"),
    (["--amax", "0"], "simulate_candidate: argument --amax: 0 must be a finite number > 0"),
    (["--law", "cubic"], "simulate_candidate: argument --law: 'cubic' does not exist; choose one of " + ", ".join(LAWS)),
])
def test_simulate_candidate_bad_input(tmp_path, args, message):
    r = run("simulate_candidate.py", *args, "--out", "c", cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip() == message
    assert "Traceback" not in r.stderr


@pytest.mark.parametrize("algorithm", ["nsga2", "sms-emoa"])
def test_optimize_trajectory_small(tmp_path, algorithm):
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--seed", "3", "--workers", "1",
            "--algorithm", algorithm, "--out", "o", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    o = tmp_path / "o"
    header = (o / "pareto.csv").read_text().splitlines()[0]
    assert header.startswith("v_max_m_s,a_max_m_s2,j_max_m_s3,Ob1_s,Ob2_J,Ob3_mm,g_position")
    # each scheme, re-evaluated at the experiments' fidelity (5 ms, every Ritz coordinate) for
    # schemes.json, is a point of the front the optimiser scored at its own step: the two
    # diagrams agree within the step guard's 1 %
    schemes = json.loads((o / "schemes.json").read_text())
    assert set(schemes) == {"A", "B", "C"}
    rows = list(csv.DictReader(open(o / "pareto.csv")))
    for s in schemes.values():
        row = next(r for r in rows if float(r["v_max_m_s"]) == pytest.approx(s["v_max_m_s"], rel=1e-12)
                   and float(r["j_max_m_s3"]) == pytest.approx(s["j_max_m_s3"], rel=1e-12))
        assert float(row["Ob1_s"]) == pytest.approx(s["Ob1_s"], rel=1e-12)
        for key in ("Ob2_J", "Ob3_mm"):
            assert float(row[key]) == pytest.approx(s[key], rel=0.01), key
    assert len((o / "history.csv").read_text().splitlines()) == 3
    assert (o / "fig11_pareto.png").stat().st_size > 10_000
    assert "gen   2/2" in r.stdout
    # the guard's step (80 ms on the paper's task) within the first mode's Nyquist limit (f1 up to 6.1 Hz)
    fid = json.loads((o / "fidelity.json").read_text())
    piece = fid["stepping"]["flex_step"] / fid["stepping"]["samples"]
    assert piece <= fid["nyquist_step_s"] < 1 / (2 * 5.5)
    assert f"no piece above {fid['nyquist_step_s'] * 1e3:.1f} ms, the first mode's Nyquist limit" in r.stdout


@pytest.mark.slow
def test_optimize_trajectory_other_families_and_objectives(tmp_path):
    """--law and --vibration: the synchronised dual-S on the cruise vibration, the quintic (one
    variable, its duration) on the residual; the guard's settings in fidelity.json.  Slow: the
    guard chooses the step for these families on their own."""
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--workers", "1", "--law", "synced_double_s",
            "--vibration", "cruise", "--lower", "0.05", "0.1", "1", "--upper", "0.4", "4", "40", "--out", "s", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "s" / "pareto.csv").read_text().splitlines()[0]
    assert header.startswith("v_max_m_s,a_max_m_s2,j_max_m_s3,Ob1_s,Ob2_J,cruise_vibration_rms_mm,g_position")
    fid = json.loads((tmp_path / "s" / "fidelity.json").read_text())
    assert fid["objectives"][2] == "cruise_vibration_rms_mm"
    s = fid["stepping"]
    assert f"{s['flex_step'] / s['samples'] * 1e3:g} ms pieces ({s['samples']} to a {s['flex_step'] * 1e3:g} ms step)" in r.stdout
    B = json.loads((tmp_path / "s" / "schemes.json").read_text())["B"]
    assert B["synchronised_jerk_phases"]["whole_periods"] and B["cruise_window"]["definition"] == "the constant-speed phase"
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--workers", "1", "--law", "quintic",
            "--vibration", "residual", "--lower", "0.05", "0.1", "1", "--upper", "0.4", "4", "40", "--out", "q",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    header = (tmp_path / "q" / "pareto.csv").read_text().splitlines()[0]
    assert header.startswith("duration_s,Ob1_s,Ob2_J,residual_rms_mm,g_position")
    r = run("optimize_trajectory.py", "--vibration", "loud", "--out", "x", cwd=tmp_path)
    assert r.returncode == 2 and "argument --vibration: invalid choice: 'loud'" in r.stderr
    assert not (tmp_path / "x").exists()


def test_compare_laws_small(tmp_path):
    r = run("compare_laws.py", "--pop", "6", "--gen", "2", "--workers", "1", "--regimes", "fast",
            "--families", "double_s", "synced_double_s", "quintic", "--out", "l", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    laws = json.loads((tmp_path / "l" / "laws.json").read_text())
    reg = laws["regimes"]["fast"]
    assert reg["bounds"] == [[0.05, 0.1, 1.0], [0.4, 4.0, 40.0]]
    for vib in ("cruise", "residual"):
        o = reg["objectives"][vib]
        assert set(o["families"]) == {"double_s", "synced_double_s", "quintic"}
        ideal, nadir = np.array(o["frame"]["ideal"]), np.array(o["frame"]["nadir"])
        for fam in o["families"].values():
            F = np.array(fam["front"]["F"]).reshape(-1, 3)
            # one frame for every family: the hypervolume of the front in it, by brute force
            assert fam["hypervolume"] == pytest.approx(frame_hypervolume(F, ideal, nadir), rel=1e-9)
            log = lambda v: np.log10(np.maximum(v, 1e-9))
            assert fam["hypervolume_time_log_vibration"] == pytest.approx(frame_hypervolume(
                np.c_[F[:, 0], log(F[:, 2])], (ideal[0], log(ideal[2])), (nadir[0], log(nadir[2]))), rel=1e-9)
            best = fam["best_at_scheme_B_duration"]
            if best is not None:
                assert abs(best["Ob1_s"] / reg["scheme_B"]["duration_s"] - 1) <= 0.01
    # the seam's time-optimal bound beside every front, inside tests/along_path/test_time_optimal.py's
    # bracket (Toppra without torques 0.643 s; the torque-scaled profile 1.398 s)
    assert 0.643 < laws["time_optimal_bound"]["duration_s"] < 1.398
    at = reg["at_scheme_B"]
    assert at["synced_double_s"]["Ob1_s"] >= at["double_s"]["Ob1_s"]
    assert at["quintic"]["Ob1_s"] == pytest.approx(at["double_s"]["Ob1_s"])
    assert f"x{at['synced_double_s']['vs_double_s']['residual_rms_mm']:.3f}" in reg["verdict"]
    assert (tmp_path / "l" / "laws.png").stat().st_size > 10_000
    r = run("compare_laws.py", "--families", "synced_double_s", "--out", "bad", cwd=tmp_path)
    assert r.returncode == 2 and "double_s is needed" in r.stderr


@pytest.mark.slow
def test_compare_laws_robust_fronts(tmp_path):
    """--uncertainty adds each family's robust front (NSGA-II on the worst case over the band) and
    the verdict names the family that wins when the model is off."""
    r = run("compare_laws.py", "--pop", "6", "--gen", "2", "--workers", "1", "--regimes", "fast",
            "--families", "double_s", "zvd_double_s", "--uncertainty", "0.1", "--out", "l", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    reg = json.loads((tmp_path / "l" / "laws.json").read_text())["regimes"]["fast"]
    o = reg["objectives"]["residual"]
    assert o["robust"]["band"] == 0.1 and set(o["robust"]["families"]) == {"double_s", "zvd_double_s"}
    for fam, v in o["robust"]["families"].items():
        assert len(v["front"]["F"]) > 0
    assert "wins when the model is off" in reg["verdict"]


def test_compare_quintic(tmp_path):
    r = run("compare_quintic.py", "--sweep", "3", "12", "7", "--out", "q", cwd=tmp_path)   # a coarse sweep
    assert r.returncode == 0, r.stderr
    c = json.loads((tmp_path / "q" / "compare.json").read_text())
    assert set(c["laws"]) == {"dual_s_B", "quintic", "dual_s_B_zv", "dual_s_B_zvd", "time_optimal_upper_bounds",
                              "synced_B_limits", "synced_at_B_duration", "zvd_at_B_duration"}
    d, q = c["laws"]["dual_s_B"], c["laws"]["quintic"]
    # the structure-aware laws: at B's duration to 1e-6, never faster at B's limits, their numbers in the verdict
    for k in ("synced_at_B_duration", "zvd_at_B_duration"):
        assert c["laws"][k]["duration_s"] == pytest.approx(d["duration_s"], rel=1e-6)
    s = c["laws"]["synced_B_limits"]
    assert s["duration_s"] >= d["duration_s"]
    assert f"x{s['residual_rms_mm'] / d['residual_rms_mm']:.3f}" in c["structure_aware_verdict"]
    assert f"{c['laws']['synced_at_B_duration']['cruise_vibration_rms_mm'] * 1e3:.3g} µm" in c["structure_aware_verdict"]
    assert q["duration_s"] == pytest.approx(d["duration_s"])
    # quasi-static: Eq 57's ratio follows the ratio of the two laws' RMS path accelerations, here
    # computed on their own (the quintic's in closed form, sqrt(120/7) L / T^2)
    from weld_robot.trajectory.double_s import DoubleS
    L, T = c["arc_length_m"], d["duration_s"]
    tt = np.linspace(0.0, T, 20001)
    rms_d = np.sqrt(np.trapezoid(DoubleS(0.0, L, *c["scheme_B"]).evaluate(tt)[2] ** 2, tt) / T)
    acc_ratio = rms_d / (np.sqrt(120 / 7) * L / T**2)
    assert d["Ob3_mm"] / q["Ob3_mm"] == pytest.approx(acc_ratio, rel=0.05)
    change = d["Ob3_mm"] / q["Ob3_mm"] - 1
    assert f"{change:+.1%}" in c["verdict"]            # the verdict states the measured change
    assert c["claim_reproduced"] == (change <= -0.43)
    sweep = c["first_mode_sweep"]
    assert len(sweep) == 7 and min(x["first_mode_hz"] for x in sweep) <= 3.01 and max(x["first_mode_hz"] for x in sweep) >= 11.99
    for x in sweep:                       # Eq 57 stays quasi-static; the residual swings
        assert x["Ob3_ratio"] == pytest.approx(acc_ratio, rel=0.05)
    ratios = [x["residual_ratio"] for x in sweep]
    assert max(ratios) > 1.5 * min(ratios)
    assert (tmp_path / "q" / "fig18_compare.png").stat().st_size > 10_000


def test_render_diagrams(tmp_path):
    r = run("render_diagrams.py", "--out", "d", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    dot = (tmp_path / "d" / "candidate_reference.dot").read_text()
    for name in ("path_timing", "pose_path", "synchronous_controller", "plant", "plant_state",
                 "drive_torques", "flexible_structure", "log_torch_vibration"):
        assert name in dot
    fast = (tmp_path / "d" / "candidate.dot").read_text()
    for name in ("path_projected_robot", "flexible_structure", "log_rigid_motion", "log_torch"):
        assert name in fast


def test_exhaustive_front_and_the_optimisation_held_to_it(tmp_path):
    r = run("exhaustive_front.py", "--grid", "4", "--workers", "1", "--out", "g", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    g = tmp_path / "g"
    with open(g / "grid.csv", newline="") as f:
        grid = list(csv.DictReader(f))
    with open(g / "front.csv", newline="") as f:
        front = list(csv.DictReader(f))
    assert len(grid) == 64 and 0 < len(front) <= 64
    F = np.array([[float(r[k]) for k in ("Ob1_s", "Ob2_J", "Ob3_mm")] for r in grid])
    feasible = np.array([r["feasible"] == "True" for r in grid])
    for r in front:           # no feasible grid point dominates a front point
        f = np.array([float(r[k]) for k in ("Ob1_s", "Ob2_J", "Ob3_mm")])
        assert not np.any(feasible & np.all(F <= f, axis=1) & np.any(F < f, axis=1))
    frame = json.loads((g / "frame.json").read_text())
    assert frame["ideal"] == pytest.approx(F.min(axis=0)) and frame["nadir"] == pytest.approx(F.max(axis=0))
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--workers", "1", "--exhaustive", "g",
            "--out", "o", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    held = json.loads((tmp_path / "o" / "exhaustive.json").read_text())
    assert json.loads((tmp_path / "o" / "frame.json").read_text()) == frame     # one frame
    assert held["hypervolume_exhaustive"] == pytest.approx(json.loads((g / "grid.json").read_text())["hypervolume"])
    assert 0 < held["final_front"]["fraction"] <= held["every_evaluation"]["fraction"]
    sub = held["grid_subset_of_final_size"]         # as many points of the grid front, chosen greedily
    assert sub["points"] == held["final_front"]["points"] and 0 < sub["fraction"] <= 1 + 1e-12
    # a grid of another problem is refused in one line, before the run
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "2", "--workers", "1", "--exhaustive", "g",
            "--upper", "0.05", "0.04", "0.05", "--out", "o2", cwd=tmp_path)
    assert r.returncode != 0 and "grid of another problem" in r.stderr and "upper" in r.stderr
    assert not (tmp_path / "o2").exists()


def test_reproduce_paper_refuses_a_foreign_checkpoint_in_one_line(tmp_path):
    """A checkpoint in --out that is not this version's is refused in one line (exit status 2),
    not with a traceback, and left as it was."""
    import pickle
    ckpt = tmp_path / "p" / "optimize" / "checkpoint.pkl"
    ckpt.parent.mkdir(parents=True)
    ckpt.write_bytes(pickle.dumps({"key": None}))
    before = ckpt.read_bytes()
    r = run("reproduce_paper.py", "--pop", "6", "--gen", "2", "--grid", "0", "--workers", "1", "--out", "p",
            cwd=tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip() == (f"reproduce_paper: {ckpt.relative_to(tmp_path)} was written by an older version "
                                "of weld_robot; use another --out or delete it")
    assert ckpt.read_bytes() == before


@pytest.mark.slow
def test_reproduce_paper_shrunken(tmp_path):
    """The main job end to end with a tiny population and grid: every stage's files, and the
    summary carrying this run's numbers (slow: every stage runs at the experiments' fidelity)."""
    r = run("reproduce_paper.py", "--pop", "6", "--gen", "2", "--grid", "3", "--workers", "1", "--out", "p",
            cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "p"
    s = (out / "summary.md").read_text()
    modal = json.loads((out / "modal" / "modal.json").read_text())
    schemes = json.loads((out / "optimize" / "schemes.json").read_text())
    compare = json.loads((out / "compare" / "compare.json").read_text())
    run_info = json.loads((out / "run.json").read_text())
    # the summary carries this run's numbers, not a template
    assert " | ".join(f"{p['model_hz']:.3f} ({p['mode_index'] + 1})" for p in modal["paired_modes"]) in s
    longer = json.loads((out / "paper-length" / "optimize" / "schemes.json").read_text())
    for name in schemes:
        row = f"| {name} | Ob1 (s) | " + str(__import__("weld_robot.paper").paper.TABLE6[name]["Ob1_s"])
        assert f"{row} | {schemes[name]['Ob1_s']:.3f} | {longer[name]['Ob1_s']:.3f} |" in s   # both tasks side by side
    assert compare["verdict"] in s and compare["structure_aware_verdict"] in s
    assert f"{run_info['evaluations']} evaluations" in s and run_info["evaluations"] == 2 * 12
    held = json.loads((out / "optimize" / "exhaustive.json").read_text())
    grid = json.loads((out / "exhaustive" / "grid.json").read_text())
    assert grid["points"] == 27 and f"reaches {held['final_front']['fraction']:.3f} of it" in s
    sms = json.loads((out / "optimize_sms_emoa" / "exhaustive.json").read_text())     # beyond the paper
    assert f"reaches {sms['final_front']['fraction']:.3f} with its final front" in s
    # beyond the paper: the torch on the seam and the laws when the model is 10 % off, with this
    # run's numbers; the winner is a law whose worst residual is the least of the quick ones
    seam = json.loads((out / "path_error" / "path_error.json").read_text())
    assert seam["errors"]["scheme B"]["static"]["path_error_max_mm"] < 0.02 * seam["errors"]["scheme B"]["none"]["path_error_max_mm"]
    fast = next(rows for name, rows in seam["errors"].items() if name.startswith("fast"))
    assert fast["dynamic"]["path_error_max_mm"] < 0.05 * fast["none"]["path_error_max_mm"] < fast["static"]["path_error_max_mm"]
    assert f"the dynamic feed-forward leaves {fast['dynamic']['path_error_max_mm']:.3g} mm" in s
    robust = json.loads((out / "robustness" / "insensitivity.json").read_text())
    quick = {f: r for f, r in robust["laws"].items() if r["duration_s"] <= 1.08 * robust["laws"]["double_s"]["duration_s"]}
    assert robust["winner"] == min(quick, key=lambda f: max(quick[f]["series"]["residual_rms_mm"]))
    assert f"**{robust['winner']}** keeps the least worst-case residual" in s
    for fig in ("arm_poses.png", "modal/mode_shapes.png", "optimize/fig11_pareto.png",
                "scheme_B/joints.png", "scheme_B/torch_vibration.png", "track_B/torch_pose.png",
                "compare/fig18_compare.png", "path_error/path_error.png", "robustness/insensitivity.png"):
        assert (out / fig).stat().st_size > 10_000, fig


def test_optimize_with_no_feasible_candidate_names_the_least_violating_one(tmp_path):
    """Torque limits no timing in the bounds can hold: one line naming the least violating
    candidate and its binding constraint (a drive's motor-side torque against its limit)."""
    r = run("optimize_trajectory.py", "--pop", "6", "--gen", "1", "--workers", "1", "--set",
            "limits.torque=[0.05,0.05,0.05,0.05,0.05,0.05]", "--out", "o", cwd=tmp_path)
    assert r.returncode == 2
    line = r.stderr.strip()
    assert len(line.splitlines()) == 1
    assert re.search(r"no feasible candidate among the \d+ of the front; the least violating, x = \[.*\], breaks "
                     r"Eq 58: drive \d motor-side torque [\d.]+ N m against its limit 0.05 N m", line), line

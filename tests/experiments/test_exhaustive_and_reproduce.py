"""Smoke tests of render_diagrams.py, exhaustive_front.py and reproduce_paper.py with shrunken settings."""
import csv
import json

import numpy as np
import pytest
from experiment_helpers import run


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

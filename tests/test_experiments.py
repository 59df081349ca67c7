"""Smoke tests: every experiment script runs in a temporary folder with shrunken settings."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "experiments" / script), *args],
                          cwd=cwd, capture_output=True, text=True, timeout=600)


def test_reproduce_paper_writes_model_summary(tmp_path):
    r = run("reproduce_paper.py", "--out", str(tmp_path / "paper"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "paper" / "model.json").read_text())
    assert summary["arc_length_m"] == pytest.approx(0.2076, abs=1e-4)
    assert (tmp_path / "paper" / "arm_poses.png").stat().st_size > 10_000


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
    assert max(abs(e) for e in m["relative_error"]) < 0.05
    assert all(abs(d) < 0.02 for d in m["hammer_vs_eigen_relative_difference"])
    for f in ("mode_shapes.png", "frequencies_along_path.png", "hammer_frf.png"):
        assert (tmp_path / "m" / f).stat().st_size > 10_000


def test_modal_calibration_writes_back(tmp_path):
    params = tmp_path / "params.yaml"
    text = (ROOT / "models" / "params.yaml").read_text().replace("stiffness_tilt: 1e+07", "stiffness_tilt: 5e+05")
    params.write_text(text)
    r = run("modal_validation.py", "--calibrate", "--params", str(params), "--out", "m", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "stiffness_tilt: 5e+05" not in params.read_text()
    m = json.loads((tmp_path / "m" / "modal.json").read_text())
    assert max(abs(e) for e in m["relative_error"]) < 0.05

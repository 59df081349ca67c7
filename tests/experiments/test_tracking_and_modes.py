"""Smoke tests of the tracking and modal experiments: each script runs in a temporary folder with shrunken settings."""
import json

import numpy as np
import pytest
from experiment_helpers import ROOT, run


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

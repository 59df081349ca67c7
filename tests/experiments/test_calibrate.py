"""experiments/calibrate.py end to end: a generic six-R arm (structure: auto) whose drives are 20 %
softer than its scenario says, measured by two tap tests and a modal table; the files it writes,
and a scenario naming the calibrated structure file giving the calibrated frequencies."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from taps import scenario_with, tap_file, torch_modes

from weld_robot.flex.modal import natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.flex.structure import load_structure
from weld_robot.scenario import load_scenario
from weld_robot.task import build_task

ROOT = Path(__file__).resolve().parents[2]
SIX_R = ROOT / "tests" / "data" / "six_r_seam.yaml"


def test_calibrate_end_to_end(tmp_path):
    truth = build_task(load_scenario(SIX_R, {"drive_defaults.servo_stiffness": 80.0,
                                             "drive_defaults.reducer_stiffness": 8.0e4}))
    model = FlexModel(truth.dyn, truth.structure)
    q1 = [0.3, -1.0, 1.2, -1.5, -1.2, 0.4]
    q2 = [-0.4, -1.4, 1.6, -1.9, -1.8, -0.3]
    data = tmp_path / "data"
    data.mkdir()
    tap_file(data / "tap0.csv", torch_modes(model, truth.q_start), seed=3, duration=3.0, rate_hz=1000.0)
    tap_file(data / "tap1.csv", torch_modes(model, q1), seed=4, duration=3.0, rate_hz=1000.0)
    scenario = scenario_with(SIX_R, data / "measured.yaml", {
        "recordings": [{"file": "tap0.csv", "at": {"s": 0.0}, "band": [10.0, 150.0]},
                       {"file": "tap1.csv", "at": {"joints": q1}}],
        "modes": [{"frequencies_hz": [f for f, *_ in torch_modes(model, q2)], "at": {"joints": q2}}],
        "held_out": ["modes[0]"]})
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / "calibrate.py"), "--scenario", str(scenario),
                        "--out", "cal"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "cal"
    cal = json.loads((out / "calibration.json").read_text())
    assert cal["parameters_chosen_by"] == "misfit" and 1 <= len(cal["parameters"]) <= 5
    for p in cal["parameters"]:
        assert p["lower"] <= p["value"] <= p["upper"] and p["structure_fields"]
    modes = cal["modes"]
    assert [m["role"] for m in modes] == ["predicted"] * 3 + ["fitted"] * 6
    assert all(abs(m["relative_error"]) < 0.01 for m in modes if m["role"] == "fitted")
    assert all(abs(m["relative_error"]) < 0.02 for m in modes if m["role"] == "predicted")
    assert cal["largest_error"]["predicted"] == max(abs(m["relative_error"]) for m in modes[:3])
    poses = {m["entry"]: m for m in cal["measurements"]}
    np.testing.assert_allclose(poses["measurements.recordings[0]"]["joints_rad"], truth.q_start, atol=1e-9)
    assert poses["measurements.recordings[0]"]["s_m"] == 0.0 and poses["measurements.modes[0]"]["s_m"] is None
    assert len(poses["measurements.recordings[1]"]["identified"]) == 3
    # the calibrated scenario: absolute paths, the structure file; it loads and gives the model's frequencies
    raw = yaml.safe_load((out / "calibrated_scenario.yaml").read_text())
    assert raw["structure"] == str((out / "structure.yaml").resolve())
    assert Path(raw["robot"]["model"]).is_absolute()
    assert Path(raw["measurements"]["recordings"][0]["file"]).is_absolute()
    load_structure(out / "structure.yaml")
    task = build_task(out / "calibrated_scenario.yaml")
    calibrated = FlexModel(task.dyn, task.structure)
    for m in modes:
        q = np.array(poses[m["measurement"]]["joints_rad"])
        S = calibrated.matrices(q)
        f, _ = natural_modes(S.M, S.K, 12)
        assert f[m["model_mode_index"]] == pytest.approx(m["model_hz"], rel=1e-9)
    assert "fitted" in r.stdout and "wrote" in r.stdout

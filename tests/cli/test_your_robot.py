"""A user's own robot through the commands: one model per scenario, a calibration that fails
loudly, and the UR5 of example-robot-data as it comes (its URDF unedited, tests/data)."""
import json

import numpy as np
import pytest
import yaml

from cli_helpers import ROOT, one_line_error, weld_robot

UR5 = ROOT / "tests" / "data" / "ur5_seam.yaml"
TABLE4 = ROOT / "models" / "table4_measurements.yaml"


def softer_structure(tmp_path, factor=0.5):
    """models/weld_robot_structure.yaml with every drive's servo stiffness times ``factor``."""
    d = yaml.safe_load((ROOT / "models" / "weld_robot_structure.yaml").read_text())
    for j in d["joints"]:
        if j.get("drive"):
            j["drive"]["servo_stiffness"] *= factor
    path = tmp_path / "soft.yaml"
    path.write_text(yaml.safe_dump(d))
    return path


@pytest.mark.slow
def test_every_command_uses_the_scenarios_structure(tmp_path):
    """A softer structure file named by the scenario lowers modes' and calibrate's frequencies (a
    servo half as stiff: by up to 1/sqrt(2) where the servo holds the strain)."""
    soft = softer_structure(tmp_path)
    out = {}
    for name, extra in (("nominal", []), ("soft", ["--set", f"structure={soft}"])):
        r = weld_robot("modes", "--out", str(tmp_path / f"modes_{name}"), *extra, cwd=tmp_path)
        assert r.returncode == 0, r.stderr[-2000:]
        modes = json.loads((tmp_path / f"modes_{name}" / "modal.json").read_text())["frequencies_hz"][:3]
        r = weld_robot("calibrate", "--scenario", str(TABLE4), "--out", str(tmp_path / f"cal_{name}"), *extra,
                       cwd=tmp_path)
        assert r.returncode in (0, 2), r.stderr[-2000:]
        cal = json.loads((tmp_path / f"cal_{name}" / "calibration.json").read_text())
        out[name] = (np.array(modes), np.array([m["starting_model_hz"] for m in cal["modes"]]))
    for nominal, soft_f in zip(out["nominal"], out["soft"]):
        assert np.all(soft_f < nominal) and np.all(soft_f >= nominal / np.sqrt(2) - 1e-9)


def test_the_ur5_calibration_lands_or_fails_loudly(tmp_path):
    """structure: auto on the UR5 against a 7.5 / 19 Hz tap test (its first mode 4x off): the
    fitted frequencies land within the tolerance (exit 0) or the command exits 2 with one line,
    calibration.json written and no calibrated scenario."""
    out = tmp_path / "cal"
    (out).mkdir()
    (out / "calibrated_scenario.yaml").write_text("# a stale one from an earlier run\n")
    r = weld_robot("calibrate", "--scenario", str(UR5), "--out", str(out), cwd=tmp_path)
    cal = json.loads((out / "calibration.json").read_text())
    fitted = [abs(m["relative_error"]) for m in cal["modes"] if m["role"] == "fitted"]
    assert cal["starting_scale"]["factor"] < 0.2             # the drives rescaled from the measured f1 first
    if r.returncode == 0:
        assert max(fitted) <= 0.05 and (out / "calibrated_scenario.yaml").is_file()
    else:
        one_line_error(r, "misses", "no calibrated scenario")
        assert max(fitted) > 0.05 and cal["status"] == "failed"
        assert not (out / "calibrated_scenario.yaml").exists() and not (out / "structure.yaml").exists()


def test_a_loose_tolerance_writes_the_calibrated_scenario_with_its_tool(tmp_path):
    """tool.mass fitted: the calibrated scenario carries the fitted mass (the plant's payload too)."""
    out = tmp_path / "cal"
    r = weld_robot("calibrate", "--scenario", str(UR5), "--out", str(out), "--tolerance", "0.5",
                   "--set", "measurements.fit=['tool.mass']", "--set", "measurements.modes[0].frequencies_hz=[7.5]",
                   cwd=tmp_path)
    assert r.returncode == 0, r.stderr[-2000:]
    cal = json.loads((out / "calibration.json").read_text())
    mass = cal["parameters"][0]["value"]
    scenario = yaml.safe_load((out / "calibrated_scenario.yaml").read_text())
    assert scenario["robot"]["tool"]["mass"] == pytest.approx(mass)
    assert abs(cal["modes"][0]["relative_error"]) < 1e-6       # one parameter, one frequency: exact

"""docs/your_robot.md end to end, on a "true" robot of its own: the paper's arm whose right
parallelogram's pins are 0.7 x and drive 2's reducer 1.3 x as stiff as the model says (the planner
is not told; the scenario has no tool payload yet, so the structure is the whole difference).
Tap tests synthesised on the true robot at the doc's poses -> identify -> its measurements
section -> calibrate (the truth's parameters found) ->
export --compensate static on the calibrated model -> check on the true robot: the calibrated plan
leaves at most 3 % of the true robot's uncompensated sag, where the plan on the nominal model leaves
far more; and a measured torch path (the true robot's, with noise and a clock offset) read back."""
import json
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cli_helpers import weld_robot  # noqa: E402
from taps import tap_file, torch_modes  # noqa: E402

from weld_robot.flex.model import FlexModel  # noqa: E402
from weld_robot.flex.parameters import apply_parameters, structure_parameter  # noqa: E402
from weld_robot.reports.model_files import write_structure  # noqa: E402
from weld_robot.scenario import PAPER_TASK  # noqa: E402
from weld_robot.studies.calibration import configuration_at  # noqa: E402
from weld_robot.task import build_task  # noqa: E402

PINS = "bearing right_crank_pivot+pin_N+pin_M translation"


def scenario_file(path: Path, **fields) -> Path:
    """The paper's task with its files made absolute and ``fields`` set, written to ``path``."""
    raw = yaml.safe_load(PAPER_TASK.read_text())
    for key in ("model", "params"):
        raw["robot"][key] = str((PAPER_TASK.parent / raw["robot"][key]).resolve())
    raw["structure"] = str((PAPER_TASK.parent / raw["structure"]).resolve())
    raw.update(fields)
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def run(*args, cwd):
    r = weld_robot(*args, cwd=cwd, timeout=1800)
    assert r.returncode == 0, r.stderr[-3000:]
    return r


@pytest.mark.slow
def test_tap_identify_calibrate_export_check(tmp_path):
    task = build_task(PAPER_TASK)
    st = task.structure
    pins = structure_parameter(PINS, st)
    truth, _ = apply_parameters(st, [pins, structure_parameter("reducer 2", st)], [0.7 * pins.nominal, 1.3])
    write_structure(truth, tmp_path / "true_structure.yaml")
    true_robot = scenario_file(tmp_path / "true_robot.yaml", structure=str(tmp_path / "true_structure.yaml"))
    model = FlexModel(task.dyn, truth)
    poses = [{"joints": [0.0, 1.5708, 0.0, 0.0, 0.0, 0.0]}, {"s": 0.0}, {"s": 0.1}]     # the doc's section 3
    recordings = []
    for k, at in enumerate(poses):
        q = np.array(at["joints"]) if "joints" in at else configuration_at(task, at["s"])
        tap_file(tmp_path / f"tap{k}.csv", torch_modes(model, q), seed=k + 1)
        recordings.append({"file": str(tmp_path / f"tap{k}.csv"), "at": at})
    run("identify", "tap0.csv", "--out", "modes0", cwd=tmp_path)
    assert json.loads((tmp_path / "modes0" / "modes.json").read_text())
    measured = scenario_file(tmp_path / "measured.yaml", measurements={
        "recordings": recordings, "fit": [PINS, "bearing left_crank_pivot+pin_G+pin_F translation", "reducer 2"],
        "held_out": ["recordings[2]"]})
    run("calibrate", "--scenario", str(measured), "--out", "cal", cwd=tmp_path)
    fitted = {p["name"]: p for p in json.loads((tmp_path / "cal" / "calibration.json").read_text())["parameters"]}
    assert fitted[PINS]["value"] == pytest.approx(0.7 * pins.nominal, rel=0.05)        # the truth, found
    assert fitted["reducer 2"]["value"] == pytest.approx(1.3, rel=0.05)
    assert not any(p["at_bound"] for p in fitted.values())
    calibrated = tmp_path / "cal" / "calibrated_scenario.yaml"
    common = ("--vmax", "0.035", "--amax", "0.036", "--jmax", "0.016", "--rate", "250")     # Table 6's B
    run("export", "--scenario", str(true_robot), *common, "--out", "plan_none", cwd=tmp_path)
    run("export", "--scenario", str(PAPER_TASK), *common, "--compensate", "static", "--out", "plan_nominal", cwd=tmp_path)
    run("export", "--scenario", str(calibrated), *common, "--compensate", "static", "--out", "plan_calibrated",
        cwd=tmp_path)
    left = {}
    for plan in ("plan_none", "plan_nominal", "plan_calibrated"):
        run("check", plan, "--scenario", str(true_robot), "--mode", "quick", "--out", f"{plan}/on_true", cwd=tmp_path)
        left[plan] = json.loads((tmp_path / plan / "on_true" / "check.json").read_text())["torch_path_error"]
    sag = left["plan_none"]["path_error_max_mm"]
    nominal, calibrated_left = left["plan_nominal"]["path_error_max_mm"], left["plan_calibrated"]["path_error_max_mm"]
    print(f"true robot: sag {sag:.4g} mm; left by the nominal plan {nominal:.4g} mm ({nominal / sag:.1%}), by the "
          f"calibrated plan {calibrated_left:.4g} mm ({calibrated_left / sag:.2%})")
    assert calibrated_left <= 0.03 * sag
    assert nominal > 3 * calibrated_left and nominal > 0.05 * sag

    # a measured torch path: the true robot's quick-check torch path at 2 kHz, 20 um noise, 50 ms offset
    from weld_robot.studies.check import check_samples, read_plan
    from weld_robot.scenario import load_scenario
    true_task = build_task(true_robot)
    samples = read_plan(tmp_path / "plan_calibrated")
    r = check_samples(load_scenario(true_robot), samples, "quick")
    t = np.arange(samples.t[0], samples.t[-1], 5e-4)
    s = np.interp(t, r["series"]["t"], r["series"]["s"])
    e = np.column_stack([np.interp(t, r["series"]["t"], r["series"]["e"][:, k]) for k in range(3)])
    p = true_task.path.position(s) + e + 20e-6 * np.random.default_rng(7).normal(size=e.shape)
    rows = "".join(f"{tk + 0.05:.6f},{x:.9f},{y:.9f},{z:.9f}\n" for tk, (x, y, z) in zip(t, p))
    (tmp_path / "torch_measured.csv").write_text("t,x,y,z\n" + rows)
    run("check", "plan_calibrated", "--scenario", str(true_robot), "--measured", "torch_measured.csv",
        "--out", "plan_calibrated/measured", cwd=tmp_path)
    m = json.loads((tmp_path / "plan_calibrated" / "measured" / "check.json").read_text())
    assert abs(m["clock_offset_s"] - 0.05) < 2e-3
    assert m["cross_track"]["max_mm"] <= left["plan_calibrated"]["path_error_max_mm"] + 5e-3

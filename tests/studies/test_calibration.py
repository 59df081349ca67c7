"""A scenario's structure calibrated to its measurements (weld_robot.studies.calibration):
tap tests synthesised from a structure with a stiffness change the calibration is not told,
identified and calibrated back; Table 4 as a scenario's measurements; poses along the seam."""
from pathlib import Path

import numpy as np
import pytest
import yaml
from taps import scenario_with, tap_file, torch_modes

from weld_robot.studies.calibration import calibrate_task, configuration_at, measurements_of
from weld_robot.flex.calibration import calibrate, table4_measurement
from weld_robot.flex.model import FlexModel
from weld_robot.flex.parameters import apply_parameters, structure_parameter
from weld_robot.scenario import PAPER_TASK, TABLE4_MEASUREMENTS, load_scenario
from weld_robot.task import build_task

ROOT = Path(__file__).resolve().parents[2]
SIX_R = ROOT / "tests" / "data" / "six_r_seam.yaml"
FITTED_TOL = 0.01            # relative: every measured frequency the fit took
PREDICTED_TOL = 0.02         # relative: every frequency of a held-out pose


def check(cal, truth_model=None):
    """Every fitted mode within 1 %, every predicted one within 2 % of what was measured (and,
    with the truth, of the truth's own modes at the held-out poses)."""
    for m in cal.fit.modes:
        tol = FITTED_TOL if m.role == "fitted" else PREDICTED_TOL
        assert abs(m.relative_error) < tol, m
    if truth_model is not None:                 # the held-out poses' modes against the truth's
        for meas in cal.measurements:
            if not meas.modes.fitted.any():
                truth = sorted(f for f, *_ in torch_modes(truth_model, meas.q))
                predicted = [m.model_hz for m in cal.fit.modes if m.label == meas.label]
                np.testing.assert_allclose(predicted, truth, rtol=PREDICTED_TOL)


def test_recordings_of_an_unknown_change_are_calibrated_back(tmp_path, paper_task):
    """The truth: the committed structure with drive 1's reducer 30 % stiffer (the waist's yaw
    mode moves and changes places with others).  Tap tests at Table 4's pose, P_0 (s = 0)
    and near P_f (s = 0.2 m), 1 % noise, are identified and calibrated, the parameters chosen by
    the misfit (the change is not named); a fourth pose is held out.  Every identified frequency is
    met within 1 %, the held-out pose within 2 % (of what was measured and of the truth), and the
    starting model missed by more than that."""
    st = paper_task.structure
    truth, _ = apply_parameters(st, [structure_parameter("reducer 1", st)], [1.3])
    model = FlexModel(paper_task.dyn, truth)
    poses = [{"joints": np.radians([0.0, 90.0, 0.0, 0.0, 0.0, 0.0]).tolist()}, {"s": 0.0}, {"s": 0.2},
             {"joints": np.radians([-20.0, 70.0, 20.0, 30.0, -40.0, 10.0]).tolist()}]
    recordings = []
    for k, at in enumerate(poses):
        q = np.array(at["joints"]) if "joints" in at else configuration_at(paper_task, at["s"])
        tap_file(tmp_path / f"tap{k}.csv", torch_modes(model, q), seed=k + 1)
        recordings.append({"file": f"tap{k}.csv", "at": at})
    scenario = scenario_with(PAPER_TASK, tmp_path / "measured.yaml",
                             {"recordings": recordings, "held_out": ["recordings[3]"]})
    cal = calibrate_task(build_task(scenario))
    assert cal.fit.chosen_by == "misfit" and len(cal.fit.parameters) <= 7
    assert [m.label for m in cal.fit.role("predicted")] == ["recordings[3]"] * 3
    assert len(cal.fit.role("fitted")) >= 7                 # Table 4's pose loses its 27 %-damped third mode
    check(cal, model)
    assert max(abs(m.nominal_relative_error) for m in cal.fit.modes) > 0.05


def test_a_six_r_arm_with_softer_drives(tmp_path):
    """The same path on the generic six-R arm (structure: auto): its drives 20 % softer than the
    scenario says; tap tests at two poses fitted, a third pose (a modal table, paired in order)
    held out."""
    softer = {"drive_defaults.servo_stiffness": 80.0, "drive_defaults.reducer_stiffness": 8.0e4}
    truth_task = build_task(load_scenario(SIX_R, softer))
    model = FlexModel(truth_task.dyn, truth_task.structure)
    q1 = [0.3, -1.0, 1.2, -1.5, -1.2, 0.4]
    q2 = [-0.4, -1.4, 1.6, -1.9, -1.8, -0.3]
    tap_file(tmp_path / "tap0.csv", torch_modes(model, truth_task.q_start), seed=1, duration=3.0, rate_hz=1000.0)
    tap_file(tmp_path / "tap1.csv", torch_modes(model, q1), seed=2, duration=3.0, rate_hz=1000.0)
    table = {"frequencies_hz": [f for f, *_ in torch_modes(model, q2)], "at": {"joints": q2}}
    scenario = scenario_with(SIX_R, tmp_path / "measured.yaml", {
        "recordings": [{"file": "tap0.csv", "at": {"s": 0.0}}, {"file": "tap1.csv", "at": {"joints": q1}}],
        "modes": [table], "held_out": ["modes[0]"]})
    cal = calibrate_task(build_task(scenario))
    assert len(cal.fit.role("fitted")) == 6 and len(cal.fit.role("predicted")) == 3
    check(cal, model)
    assert min(m.nominal_relative_error for m in cal.fit.modes) > 0.10      # 20 % softer: 11 % lower


def test_table4_as_measurements_is_the_paper_task_and_its_fit(dyn, params):
    """models/table4_measurements.yaml is models/paper_task.yaml plus Table 4 (f3 held out); its
    measurements are flex.calibration's Table 4, and the fit through the scenario's path
    (calibrate_task, on its structure file) is the committed one."""
    raw = yaml.safe_load(TABLE4_MEASUREMENTS.read_text())
    assert {k: v for k, v in raw.items() if k != "measurements"} == yaml.safe_load(PAPER_TASK.read_text())
    task = build_task(TABLE4_MEASUREMENTS)
    (m,) = measurements_of(task)
    t4 = table4_measurement()
    np.testing.assert_array_equal(m.modes.frequencies_hz, t4.frequencies_hz)
    np.testing.assert_allclose(m.modes.q, t4.q, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(m.modes.fitted, t4.fitted)
    cal = calibrate_task(task)
    direct = calibrate(dyn, params)["fitted"]
    values = [p.value for p in cal.fit.parameters]
    np.testing.assert_allclose(values, [direct["pins.right"], direct["pins.left"]], rtol=1e-7)
    np.testing.assert_allclose(values, [params.pins.right, params.pins.left], rtol=1e-5)
    assert cal.fit.modes[2].role == "predicted" and cal.fit.modes[2].model_hz == pytest.approx(23.034, abs=5e-4)


def test_a_pose_along_the_seam_is_the_torch_there(paper_task):
    """configuration_at(s) puts the torch on the seam's pose at s (forward kinematics), and s = 0
    is q_start."""
    np.testing.assert_allclose(configuration_at(paper_task, 0.0), paper_task.q_start, atol=1e-9)
    arm = paper_task.dyn.arm
    for s in (0.05, 0.2):
        X = arm.pose(arm.context(configuration_at(paper_task, s)))
        X_path = paper_task.path.pose(s)
        np.testing.assert_allclose(X.translation(), X_path.translation(), atol=1e-9)
        np.testing.assert_allclose(X.rotation().matrix(), X_path.rotation().matrix(), atol=1e-8)


def test_a_recording_that_cannot_be_read_is_refused_in_one_line(tmp_path):
    (tmp_path / "tap.csv").write_text("t,ax,ay\n0,1,2\n")
    scenario = scenario_with(SIX_R, tmp_path / "bad.yaml", {"recordings": [{"file": "tap.csv", "at": {"s": 0.0}}]})
    with pytest.raises(ValueError) as err:
        calibrate_task(build_task(scenario))
    text = str(err.value)
    assert "\n" not in text and text.startswith(f"{scenario.resolve()}: measurements.recordings[0]: ")
    assert "header 't,ax,ay'" in text


def test_a_failed_fit_names_the_parameter_nearest_a_bound():
    """Within x1.5 of a bound (as a factor, either side) the nearest is named; further, nothing."""
    from weld_robot.flex.fit import ParameterFit
    from weld_robot.studies.calibration import _nearest_bound
    p = lambda name, value: ParameterFit(name, "translation", "N/m", 5e5, value, 1e5, 1e9, False, {})
    assert _nearest_bound([p("a", 1.058e5), p("b", 3e6)]) == " (the nearest: a at x1.06 of its lower bound)"
    assert _nearest_bound([p("a", 5e5), p("b", 8e8)]) == " (the nearest: b at x0.8 of its upper bound)"
    assert _nearest_bound([p("a", 5e5), p("b", 3e6)]) == ""

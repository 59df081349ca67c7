"""Export refuses a plan that breaks Eq 58's limits, naming the binding constraint, unless
--allow-infeasible, and then marks it in plan.json."""
import json
import os

import pytest

from cli_helpers import SIX_R, one_line_error, weld_robot

WEAK = "limits.torque=[0.05, 0.05, 0.05, 0.05, 0.05, 0.05]"     # motor-side N m: far too weak
PLAN = ("export", "--scenario", str(SIX_R), "--set", WEAK, "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3",
        "--rate", "250", "--out", "x")


def test_an_infeasible_plan_is_refused(tmp_path):
    line = one_line_error(weld_robot(*PLAN, cwd=tmp_path), "weld-robot export", "motor-side torque",
                          "against its limit 0.05 N m", "over", "--allow-infeasible")
    assert "nothing written" in line and os.listdir(tmp_path) == []


def test_an_infeasible_plan_is_written_marked_when_allowed(tmp_path):
    r = weld_robot(*PLAN, "--allow-infeasible", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    plan = json.loads((tmp_path / "x" / "plan.json").read_text())
    assert plan["feasible_under_eq58"] is False and plan["objectives"]["feasible"] is False
    assert "motor-side torque" in plan["binding_constraint"] and "over" in plan["binding_constraint"]
    assert "feasible False (drive" in r.stdout
    assert (tmp_path / "x" / "trajectory.csv").is_file() and (tmp_path / "x" / "torch.csv").is_file()


def test_a_dynamic_plan_carries_the_feedforward_joints(tmp_path):
    """--compensate dynamic on the 6R test arm (its structure generated): the exported joints differ
    from the static plan's by the feed-forward (milliradians at most), the plan follows the law
    averaged over the feed-forward window (that much longer), the rates and accelerations agree
    with the central differences of the exported angles (to 1e-3 of the largest rate) and rates (to
    1 % of Eq 58's acceleration limit: a rate step of 8e-3 rad/s would break it 80 times over at
    1 kHz), plan.json names the compensation, and the predicted path error is below
    the static plan's."""
    import numpy as np
    plans = {}
    for mode in ("static", "dynamic"):
        r = weld_robot("export", "--scenario", str(SIX_R), "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3",
                       "--rate", "1000", "--compensate", mode, "--out", mode, cwd=tmp_path)
        assert r.returncode == 0, r.stderr
        data = np.loadtxt(tmp_path / mode / "trajectory.csv", delimiter=",", skiprows=1)
        plans[mode] = (data, json.loads((tmp_path / mode / "plan.json").read_text()))
    (static, splan), (dyn, plan) = plans["static"], plans["dynamic"]
    window = plan["compensation"]["feedforward_window_s"]
    assert plan["duration_s"] == pytest.approx(splan["duration_s"] + window, abs=1e-9)
    n = (dyn.shape[1] - 1) // 3
    k = min(len(static), len(dyn))
    assert 0 < np.abs(dyn[:k, 1:1 + n] - static[:k, 1:1 + n]).max() < 5e-3
    t, q, qd, qdd = dyn[:, 0], dyn[:, 1:1 + n], dyn[:, 1 + n:1 + 2 * n], dyn[:, 1 + 2 * n:]
    dt = (t[2:] - t[:-2])[:, None]
    np.testing.assert_allclose((q[2:] - q[:-2]) / dt, qd[1:-1], atol=1e-3 * np.abs(qd).max())
    acceleration_limit = np.array(plan["joint_limits"]["acceleration_rad_s2"])       # the target: 1 % of it
    assert np.all(np.abs((qd[2:] - qd[:-2]) / dt - qdd[1:-1]) <= 0.01 * acceleration_limit)
    assert plan["compensation"]["mode"] == "dynamic"
    assert max(plan["compensation"]["feedforward_rate_steps"]["max_rad_s"]) < 1e-9
    assert plan["within_limits_as_interpolated"] is True
    assert plan["torch_path_error"]["with_this_plan"]["path_error_max_mm"] < \
        splan["torch_path_error"]["with_this_plan"]["path_error_max_mm"]


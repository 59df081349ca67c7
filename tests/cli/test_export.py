"""Export refuses a plan that breaks Eq 58's limits, naming the binding constraint, unless
--allow-infeasible, and then marks it in plan.json."""
import json
import os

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

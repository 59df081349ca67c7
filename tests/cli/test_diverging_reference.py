"""A reference run that diverges ends with one line naming when and where, exit 2, and no
candidate.json: the synchronous controller's pose gain set beyond its discrete bound (kp times its
2 ms period above 2: each update multiplies the pose error by |1 - kp T| > 1) on the 6R test arm."""
from cli_helpers import SIX_R, one_line_error, weld_robot


def test_a_diverging_reference_run_is_one_line_and_writes_nothing(tmp_path):
    r = weld_robot("simulate", "--scenario", str(SIX_R), "--reference", "--vmax", "0.05", "--amax", "0.1",
                   "--jmax", "0.3", "--set", "simulation.controller.kp=3000", "--out", "c", cwd=tmp_path)
    line = one_line_error(r, "weld-robot simulate", "diverged at t =", "m along the seam", "joint")
    assert "no result written" in line
    assert not (tmp_path / "c" / "candidate.json").exists()

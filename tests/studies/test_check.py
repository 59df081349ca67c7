"""An exported plan checked on a model: the quick check on the plan's own scenario reproduces the
export's predicted torch path error (both are the model's quasi-static deflection where the motion
is slow), the samples read back are the exported ones, and a plan is refused on a scenario whose
seam or joints are not its own, or a folder that is not an export."""
import json
import stat
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from cli_helpers import SIX_R, one_line_error, weld_robot  # noqa: E402

from weld_robot.reports.export import write_export  # noqa: E402
from weld_robot.scenario import load_scenario, with_overrides  # noqa: E402
from weld_robot.studies.check import check_samples, read_plan  # noqa: E402
from weld_robot.studies.export import export_plan  # noqa: E402


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    folder = tmp_path_factory.mktemp("plan")
    x = export_plan(load_scenario(SIX_R), "double_s", (0.05, 0.1, 0.3), 100.0)
    write_export(x, folder)
    return folder, x


def test_the_samples_read_back(exported):
    folder, x = exported
    samples = read_plan(folder)
    rows = x["trajectory"][1]
    n = len(samples.joint_names)
    np.testing.assert_array_equal(samples.q, rows[:, 1:1 + n])
    np.testing.assert_array_equal(samples.qdd, rows[:, 1 + 2 * n:])
    assert samples.joint_names == ("j1", "j2", "j3", "j4", "j5", "j6")
    assert samples.weld_window[0] > 0 and samples.weld_window[1] < samples.duration


def test_the_quick_check_reproduces_the_prediction(exported):
    folder, x = exported
    r = check_samples(load_scenario(SIX_R), read_plan(folder), "quick")
    predicted = x["plan"]["torch_path_error"]["with_this_plan"]["path_error_max_mm"]
    assert r["torch_path_error"]["path_error_max_mm"] == pytest.approx(predicted, rel=0.05)
    assert r["feasible_under_eq58"] and r["interpolation"]["within_limits"]


def test_another_seam_or_a_folder_that_is_no_export_is_refused(exported, tmp_path):
    folder, _ = exported
    other = with_overrides(load_scenario(SIX_R), {"seam.segments": [{"line": {"to": [0.6355, 0.17, 0.328]}}]})
    with pytest.raises(ValueError, match="the scenario's seam is not the plan's"):
        check_samples(other, read_plan(folder), "quick")
    with pytest.raises(ValueError, match="no plan.json"):
        read_plan(tmp_path)
    (tmp_path / "plan.json").write_text(json.dumps({"format": {"kind": "something else"}}))
    with pytest.raises(ValueError, match="format.kind"):
        read_plan(tmp_path)


def test_the_command_refuses_a_bad_measurement_and_writes_readable_files(exported, tmp_path):
    folder, _ = exported
    bad = tmp_path / "torch.csv"
    bad.write_text("time,x,y,z\n0,1,2,3\n")
    one_line_error(weld_robot("check", str(folder), "--measured", str(bad), "--out", "c", cwd=tmp_path),
                   "weld-robot check", "no column 't'")
    assert not (tmp_path / "c" / "check.json").exists()
    r = weld_robot("check", str(folder), "--mode", "quick", "--out", "c", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    for name in ("check.json", "check.png"):
        assert stat.S_IMODE((tmp_path / "c" / name).stat().st_mode) & 0o044 == 0o044      # others may read
    assert json.loads((tmp_path / "c" / "check.json").read_text())["mode"] == "quick"


def test_an_export_over_a_checked_one_removes_the_old_check(exported, tmp_path):
    """check.json and check.png of an earlier export's check do not survive a new export into the
    folder (they would describe samples that are gone)."""
    _, x = exported
    from weld_robot.reports.check import write_check
    write_export(x, tmp_path)
    write_check(check_samples(load_scenario(SIX_R), read_plan(tmp_path), "quick"), tmp_path)
    assert (tmp_path / "check.json").is_file() and (tmp_path / "check.png").is_file()
    write_export(x, tmp_path)
    assert not (tmp_path / "check.json").exists() and not (tmp_path / "check.png").exists()
    assert (tmp_path / "plan.json").is_file()


def test_a_corrupt_cell_is_named_by_row_and_column(tmp_path):
    from weld_robot.studies.check import read_columns
    (tmp_path / "trajectory.csv").write_text("t,j1_position\n0.0,0.1\n0.01,abc\n")
    with pytest.raises(ValueError, match=r"trajectory.csv: row 3, column j1_position: 'abc' is not a number"):
        read_columns(tmp_path / "trajectory.csv")

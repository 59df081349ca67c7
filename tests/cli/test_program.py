"""`weld-robot program`: bad input is one line before any work; the 6R arm's program runs end to
end into its files."""
import json
import os

import pytest

from cli_helpers import ROOT, SIX_R, one_line_error, weld_robot

PROGRAM = ROOT / "models" / "six_r_program.yaml"


def test_a_scenario_without_a_program(tmp_path):
    r = weld_robot("program", "--scenario", str(SIX_R), "--out", "out", cwd=tmp_path)
    one_line_error(r, "weld-robot program", "has no program: section")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("args, words", [
    (["--set", "program.welds[0].travel_speed=-1"], ["program.welds[0].travel_speed = -1"]),
    (["--set", "program.air.law=fastest"], ["program.air.law = 'fastest'"]),
    (["--laws", "ruckig,fast"], ["--laws", "'fast'"]),
    (["--rate", "50"], ["--rate", "50 Hz"]),
])
def test_bad_input_is_one_line(tmp_path, args, words):
    r = weld_robot("program", "--scenario", str(PROGRAM), *args, "--out", "out", cwd=tmp_path)
    one_line_error(r, *words)
    assert os.listdir(tmp_path) == []


@pytest.mark.slow
def test_the_six_r_program_end_to_end(tmp_path):
    """The program exported in both formats, and its export checked (quick) by `weld-robot check`."""
    r = weld_robot("program", "--scenario", str(PROGRAM), "--laws", "ruckig,zvd_double_s", "--format", "ros2",
                   "--out", "out", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "out"
    assert sorted(os.listdir(out)) == ["program.json", "program.png", "seam.csv", "trajectory.csv",
                                       "trajectory.yaml", "trajectory_bag"]
    p = json.loads((out / "program.json").read_text())
    assert p["cycle_s"] == pytest.approx(sum(e["duration_s"] for e in p["timeline"]), rel=1e-12)
    assert p["feasible_under_eq58"] and p["every_arc_within_tolerance"] and p["export"]["within_limits_as_interpolated"]
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    names = p["export"]["joint_names"]
    assert header[:2] == ["t", f"{names[0]}_position"] and len(header) == 19
    assert "cycle" in r.stdout and "arc-on error" in r.stdout
    c = weld_robot("check", "out", "--mode", "quick", "--out", "checked", cwd=tmp_path)
    assert c.returncode == 0, c.stderr
    checked = json.loads((tmp_path / "checked" / "check.json").read_text())
    assert checked["plan_kind"] == "weld_robot.program" and len(checked["welds"]) == 2
    assert checked["every_arc_within_tolerance"] and checked["feasible_under_eq58"]
    one_line_error(weld_robot("check", "out", "--measured", "torch.csv", "--out", "x", cwd=tmp_path),
                   "--measured", "one plan's seam")
    # an export into the program's folder is refused; a folder missing a file is one line
    one_line_error(weld_robot("export", "--scenario", str(SIX_R), "--rate", "250", "--vmax", "0.05", "--amax", "0.1",
                              "--jmax", "0.3", "--out", "out", cwd=tmp_path),
                   "holds a weld program's export")
    (out / "seam.csv").unlink()
    one_line_error(weld_robot("check", "out", "--mode", "quick", "--out", "x", cwd=tmp_path), "seam.csv", "no such file")
    one_line_error(weld_robot("check", "nowhere", "--out", "x", cwd=tmp_path), "nowhere", "no such folder")


@pytest.mark.slow
def test_the_program_optimised_and_resumed(tmp_path):
    args = ["program", "--scenario", str(PROGRAM), "--laws", "ruckig", "--optimize", "--pop", "6", "--gen", "2",
            "--workers", "1", "--out", "out"]
    r = weld_robot(*args, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    opt = tmp_path / "out" / "optimize"
    assert {"front.csv", "history.csv", "chosen.json", "checkpoint.pkl"} <= set(os.listdir(opt))
    chosen = json.loads((opt / "chosen.json").read_text())
    assert chosen["evaluations"] == 12
    if chosen["chosen"] is not None:
        again = chosen["chosen"]["evaluated_again"]
        assert again["cycle_s"] == pytest.approx(sum(e["duration_s"] for e in again["timeline"]), rel=1e-12)
    r = weld_robot(*args, cwd=tmp_path)                    # the same settings again: resumed, nothing new
    assert r.returncode == 0 and json.loads((opt / "chosen.json").read_text())["evaluations"] == 12

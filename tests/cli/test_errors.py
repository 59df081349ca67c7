"""Every mistake a new user makes is one line on stderr, exit status 2, before any work, and
leaves no output behind."""
import os
import socket

import pytest

from cli_helpers import SIX_R, one_line_error, weld_robot


def test_out_that_is_an_existing_file(tmp_path):
    (tmp_path / "taken").write_text("mine")
    r = weld_robot("simulate", "--out", "taken", cwd=tmp_path)
    one_line_error(r, "weld-robot simulate", "--out taken", "existing file")
    assert (tmp_path / "taken").read_text() == "mine" and sorted(os.listdir(tmp_path)) == ["taken"]


def test_out_under_an_existing_file(tmp_path):
    (tmp_path / "taken").write_text("mine")
    r = weld_robot("export", "--scenario", str(SIX_R), "--vmax", "0.05", "--amax", "0.1", "--jmax", "0.3",
                   "--rate", "250", "--out", "taken/plan", cwd=tmp_path)
    one_line_error(r, "--out taken/plan", "taken is a file")
    assert sorted(os.listdir(tmp_path)) == ["taken"]


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a mode-555 folder")
def test_out_in_a_read_only_folder(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        r = weld_robot("optimize", "--pop", "6", "--gen", "1", "--out", "ro/run", cwd=tmp_path)
        one_line_error(r, "--out ro/run", "not writable")
        assert os.listdir(ro) == []
    finally:
        ro.chmod(0o755)


def test_out_on_a_read_only_file_system(tmp_path):
    """/proc refuses new files whoever asks (root included)."""
    r = weld_robot("optimize", "--pop", "6", "--gen", "1", "--out", "/proc/weld_robot_run", cwd=tmp_path)
    one_line_error(r, "--out /proc/weld_robot_run", "not writable")
    assert not os.path.exists("/proc/weld_robot_run") and os.listdir(tmp_path) == []


def closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize("command", ["optimize", "grid"])
def test_unreachable_scheduler(tmp_path, command):
    address = f"tcp://127.0.0.1:{closed_port()}"
    r = weld_robot(command, "--scheduler", address, "--out", "o", cwd=tmp_path, timeout=60)
    one_line_error(r, f"--scheduler {address}", "no dask scheduler")
    assert os.listdir(tmp_path) == []


def test_malformed_scheduler_address(tmp_path):
    r = weld_robot("optimize", "--scheduler", "somewhere", "--out", "o", cwd=tmp_path)
    one_line_error(r, "--scheduler somewhere", "tcp://host:port")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("content, words", [
    (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", ["bad.yaml", "not UTF-8"]),               # a binary file
    (b"just some words\n", ["bad.yaml", "mapping"]),                                   # text, not a scenario
    (b"robot: [1, 2\nseam: x\n", ["bad.yaml", "line 2, column 5"]),                    # a YAML syntax error
    (b"robot:\n  model: arm.urdf\n   frame: tool0\n", ["bad.yaml", "line 3"]),         # bad indentation
])
def test_bad_scenario_file(tmp_path, content, words):
    (tmp_path / "bad.yaml").write_bytes(content)
    for command in ("simulate", "pose"):
        r = weld_robot(command, "--scenario", "bad.yaml", *(["--out", "o"] if command != "pose" else []),
                       cwd=tmp_path)
        one_line_error(r, *words)
        assert sorted(os.listdir(tmp_path)) == ["bad.yaml"]


@pytest.mark.slow
def test_checkpoint_of_another_scenario(tmp_path):
    """A run's checkpoint is refused for a changed scenario, saying so, and left as it was."""
    args = ("optimize", "--scenario", str(SIX_R), "--pop", "6", "--gen", "1", "--workers", "1", "--out", "o")
    r = weld_robot(*args, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    before = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "o").iterdir()}
    r = weld_robot(*args, "--set", "bounds.upper=[0.09, 0.2, 0.5]", cwd=tmp_path)
    one_line_error(r, "checkpoint.pkl", "the scenario differs")
    assert r.stdout == ""                      # refused before any work (the step guard prints its line)
    assert {p.name: p.stat().st_mtime_ns for p in (tmp_path / "o").iterdir()} == before


def test_unknown_command_and_bad_value(tmp_path):
    one_line_error(weld_robot("simulat", cwd=tmp_path), "'simulat' is not a command", "simulate")
    one_line_error(weld_robot("simulate", "--vmax", "fast", cwd=tmp_path),
                   "weld-robot simulate: argument --vmax: 'fast' is not a number")
    one_line_error(weld_robot("pose", "--scenario", str(SIX_R), "--q", "0", "1", cwd=tmp_path),
                   "--q has 2 values", "6 joints")
    assert os.listdir(tmp_path) == []


def test_a_mode_with_a_measured_path(tmp_path):
    """--measured replays nothing, so a --mode beside it is refused rather than ignored."""
    r = weld_robot("check", "plan", "--measured", "torch.csv", "--mode", "quick", cwd=tmp_path)
    one_line_error(r, "--mode quick with --measured")
    assert os.listdir(tmp_path) == []


def test_a_grid_of_one_point_is_refused_before_any_work(tmp_path):
    r = weld_robot("grid", "--grid", "1", "--out", "g", cwd=tmp_path)
    one_line_error(r, "--grid", "at least 2")
    assert "fast diagram" not in r.stdout and os.listdir(tmp_path) == []

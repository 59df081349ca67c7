"""`weld-robot` lists its commands; each command's --help shows its defaults with their units and
names no issue (tests/test_docstrings.py holds the rest of the words)."""
import re

import pytest

from cli_helpers import weld_robot
from weld_robot.cli.main import COMMANDS


def test_the_command_lists_every_subcommand(tmp_path):
    r = weld_robot("--help", cwd=tmp_path)
    assert r.returncode == 0
    for name in ("reproduce", "simulate", "optimize", "grid", "compare", "export", "animate", "modes",
                 "diagrams", "calibrate", "pose"):
        assert f"\n  {name} " in r.stdout, name


@pytest.mark.parametrize("name", list(COMMANDS))
def test_help_shows_the_defaults(tmp_path, name):
    r = weld_robot(name, "--help", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"usage: weld-robot {name} ")
    help_text = " ".join(r.stdout.split())           # argparse wraps lines
    assert not re.search(r"(?<![a-z])issues? ?#?\d|(?<![\w&#])#\d", help_text, re.IGNORECASE), help_text
    if name != "pose":
        assert "--out FOLDER output folder" in help_text
    if name in ("simulate", "track"):
        assert "m/s (Table 6's B) (default: 0.035)" in help_text and "m/s^3 (Table 6's B) (default: 0.016)" in help_text
    if name in ("optimize", "reproduce", "compare"):
        assert "population size, candidates (default: " in help_text and "local worker processes (default: 2)" in help_text
    if name == "pose":
        assert "joint positions, rad, one per joint; default the scenario's robot.q_start" in help_text
    else:
        assert "(default: " in help_text

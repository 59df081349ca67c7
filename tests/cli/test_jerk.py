"""The jerk-limited laws on the command line: what they take and refuse, in one line before any
work (the runs themselves: tests/studies/test_jerk_limited.py)."""
import os

from cli_helpers import one_line_error, weld_robot


def test_export_of_a_jerk_limited_law_asks_for_its_jerk_limit_alone(tmp_path):
    r = weld_robot("export", "--law", "jerk_limited", "--rate", "250", "--out", "plan", cwd=tmp_path)
    one_line_error(r, "weld-robot export", "--jmax", "jerk_limited takes no other")
    assert os.listdir(tmp_path) == []


def test_the_jerk_comparison_refuses_a_band_that_is_not_a_fraction(tmp_path):
    r = weld_robot("jerk", "--band", "10", "--out", "cmp", cwd=tmp_path)
    one_line_error(r, "weld-robot jerk", "--band", "must be < 0.5")
    r = weld_robot("jerk", "--jerks", "-8", "--out", "cmp", cwd=tmp_path)
    one_line_error(r, "weld-robot jerk", "--jerks")
    assert os.listdir(tmp_path) == []


def test_the_jerk_command_is_listed_with_its_script(tmp_path):
    r = weld_robot("--help", cwd=tmp_path)
    assert r.returncode == 0 and "jerk" in r.stdout and "experiments/jerk_limited.py" in r.stdout

"""A program in the scenario: every bad entry refused in one line naming the field."""
from pathlib import Path

import pytest

from weld_robot.scenario import load_scenario
from weld_robot.scenario.schema import file_label

SIX_R = Path(__file__).resolve().parents[2] / "models" / "six_r_program.yaml"


def test_the_examples_load_with_their_defaults():
    s = load_scenario(SIX_R)
    w = s.program.welds[0]
    assert (w.approach, w.retract, w.arc_on_tolerance_mm, w.dwell_start) == (0.02, 0.02, 0.1, 0.0)
    assert s.program.air.law == "best" and s.program.air.scale is None
    assert len(s.limits.jerk) == 6
    paper = load_scenario(SIX_R.parent / "paper_program.yaml")
    assert len(paper.program.welds) == 3
    assert load_scenario(SIX_R.parent / "paper_task.yaml").program is None      # a scenario without one


@pytest.mark.parametrize("key, value, words", [
    ("limits.jerk", None, "limits.jerk is missing"),
    ("limits.jerk[2]", -1.0, "limits.jerk[2] = -1.0 must be a finite number > 0"),
    ("compensation.mode", "none", "compensation.mode = 'none'"),
    ("program.home", [], "program.home is missing"),
    ("program.welds", [], "program.welds is empty"),
    ("program.welds[0].start", [], "program.welds[0].start is missing"),
    ("program.welds[0].travel_speed", -0.01, "program.welds[0].travel_speed = -0.01 must be a finite number > 0"),
    ("program.welds[1].approach", 0.0, "program.welds[1].approach = 0.0 must be"),
    ("program.welds[1].dwell_start", -0.1, "program.welds[1].dwell_start = -0.1 must be a finite number >= 0"),
    ("program.welds[0].arc_on_tolerance_mm", 0.0, "program.welds[0].arc_on_tolerance_mm = 0.0"),
    ("program.welds[0].seam.segments", [], "program.welds[0].seam.segments is empty"),
    ("program.welds[0].seam.blend_radius", -1.0, "program.welds[0].seam.blend_radius = -1.0 must be >= 0"),
    ("program.welds[0].speed", 0.01, "program.welds[0].speed is not a known field"),
    ("program.air.law", "fast", "program.air.law = 'fast' does not exist here; choose one of best, ruckig"),
    ("program.air.scale", [0.5, 2.0, 1.0], "program.air.scale[1] = 2.0 must be in (0, 1]"),
    ("program.air.scale", [0.5], "program.air.scale has 1 values; 3 expected"),
    ("program.lines.law", "quintic", "program.lines.law = 'quintic' does not exist here"),
    ("program.lines.v_max", 0.0, "program.lines.v_max = 0.0 must be"),
    ("program.ramp.j_max", -2.0, "program.ramp.j_max = -2.0 must be"),
    ("program.tables.flex_grid", 2, "program.tables.flex_grid = 2 must be >= 3"),
])
def test_bad_entries_are_refused_in_one_line(key, value, words):
    with pytest.raises(ValueError) as err:
        load_scenario(SIX_R, {key: value})
    text = str(err.value)
    assert words in text and "\n" not in text and text.startswith(f"{file_label(SIX_R)} with the override {key}")


def test_what_needs_the_robot_is_refused_when_planned():
    from weld_robot.evaluation.program_plan import make_program_plan
    for key, value, words in (("program.home", [0.0] * 5, "program.home has 5 values; the arm has 6 joints"),
                              ("program.welds[1].start", [0.0, -1.2, 1.4, -1.8, -1.57, 9.0],
                               "program.welds[1].start[5] = 9.0 rad is outside joint 6's limits"),
                              ("limits.jerk", [100.0] * 4, "limits.jerk has 4 values; the arm has 6 joints")):
        with pytest.raises(ValueError) as err:
            make_program_plan(load_scenario(SIX_R, {key: value}))
        assert words in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("key, words", [
    ("program.welds.0.travel_speed", "program.welds is a list: index it as program.welds[0]"),
    ("program.welds[5].travel_speed", "program.welds[5] is not in the file: program.welds has 2 entries ([0] to [1])"),
    ("program.welds[0].seam.segments.line", "program.welds[0].seam.segments is a list: 'line' is not an index"),
])
def test_an_override_off_the_tree_says_where_it_went_wrong(key, words):
    with pytest.raises(ValueError) as err:
        load_scenario(SIX_R, {key: 0.01})
    assert words in str(err.value) and "\n" not in str(err.value)

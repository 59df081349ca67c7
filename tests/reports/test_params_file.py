"""Fitted values go back into the parameters file through a YAML library, comments kept."""
import pytest

from weld_robot.robot.params import DEFAULT_PARAMS, load_params
from weld_robot.reports.params_file import write_values


def test_values_are_written_and_the_comments_kept(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text(DEFAULT_PARAMS.read_text())
    write_values(path, {"bearing.stiffness_tilt": 3.25e6, "flex.sections.left_crank.outer_diameter": 0.0512})
    p = load_params(path)
    assert p.bearing.stiffness_tilt == 3.25e6 and p.flex.sections.left_crank.outer_diameter == 0.0512
    text = path.read_text()
    assert "# Crossed-roller bearings (Table 3)." in text                  # comments survive
    assert p.flex.sections.left_crank.wall == load_params(DEFAULT_PARAMS).flex.sections.left_crank.wall


def test_unknown_key_is_refused_and_the_file_left_alone(tmp_path):
    path = tmp_path / "params.yaml"
    path.write_text(DEFAULT_PARAMS.read_text())
    before = path.read_text()
    with pytest.raises(ValueError, match="key bearing.stiffnes_tilt not found"):
        write_values(path, {"bearing.stiffnes_tilt": 1e6})
    assert path.read_text() == before

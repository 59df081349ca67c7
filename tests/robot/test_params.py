from pathlib import Path

import numpy as np
import pytest

from weld_robot.robot.params import DEFAULT_PARAMS, load_params

GOOD = DEFAULT_PARAMS.read_text()


def test_loads_the_paper_tables(params):
    assert params.gravity == 9.8062
    assert params.links.rear_arm.mass == 12.68          # Table 1
    assert params.drives[0].gear_ratio == 100.0         # Table 2
    assert params.drives[5].reducer_stiffness == 1.6e5  # Table 2 (written 1.6e5 in YAML)
    assert params.bearing.damping_rotation == 700.0     # Table 3
    assert params.limits.torque == [25.0, 12.0, 7.1, 16.0, 3.0, 5.0]  # Eq 58


def test_the_paper_scenario_holds_the_same_limits_as_the_model(params, paper_task):
    """Eq 58 lives in params.yaml (written into the SDF) and in the task's scenario: they agree."""
    lim = paper_task.limits
    np.testing.assert_allclose(lim.upper, np.radians(params.limits.position_deg), rtol=1e-11)
    np.testing.assert_allclose(lim.lower, -np.radians(params.limits.position_deg), rtol=1e-11)
    np.testing.assert_array_equal(lim.velocity, params.limits.velocity)
    np.testing.assert_array_equal(lim.acceleration, params.limits.acceleration)
    np.testing.assert_array_equal(lim.torque, params.limits.torque)


@pytest.mark.parametrize("old, new, message", [
    ("mass: 12.68", "mass: -12.68", "links.rear_arm.mass = -12.68 must be > 0"),
    ("gravity: 9.8062", "gravity: heavy", "gravity = 'heavy' is not a number"),
    ("gravity: 9.8062", "", "gravity is missing"),
    ("com: 0.3, mass: 12.68", "mass: 12.68", "links.rear_arm.com is missing"),
    ("velocity: 0.5 ", "velocity: [0.5] ", "limits.velocity = [0.5] is not a number"),
    ("torque: [25.0, ", "torque: [", "limits.torque has 5 values; 6 expected"),
    ("gear_ratio: 80.0}", "gear_ratio: 0.0}", "drives[4].gear_ratio = 0.0 must be > 0"),
    ("waist_radius: 0.15 ", "waist_radius: .nan ", "geometry.waist_radius = nan is missing or not finite"),
    ("torch_mass: 0.5 ", "torch_mass: 0.5\n  colour: 3", "geometry.colour is not a known field"),
])
def test_bad_file_is_refused_naming_the_field(tmp_path: Path, old, new, message):
    assert old in GOOD
    bad = tmp_path / "bad.yaml"
    bad.write_text(GOOD.replace(old, new, 1))
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        load_params(bad)


def test_missing_file(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        load_params(tmp_path / "none.yaml")

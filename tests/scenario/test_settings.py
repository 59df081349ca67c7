"""The scenario's settings sections (compensation, simulation, fidelity): their defaults, an
override reaching any of them, a bad value named, and the tree frozen."""
import dataclasses as dc

import pytest

from weld_robot.scenario import PAPER_TASK, load_scenario, with_overrides
from weld_robot.scenario.schema import file_label


def test_the_defaults_put_the_structure_on_the_plants_acceleration_and_the_servo_gains():
    s = load_scenario()
    assert s.simulation.structure_acceleration == "plant" and s.simulation.tracking.gains == "drives"
    assert s.compensation.mode == "none" and s.compensation.plan_stiffness_scale == 1.0
    assert s.fidelity.stepping.piece == pytest.approx(0.005)


@pytest.mark.parametrize("key, value, message", [
    ("simulation.structure_acceleration", "commanded",
     "simulation.structure_acceleration = 'commanded' does not exist; choose one of plant, command"),
    ("simulation.hold", -1.0, r"simulation.hold = -1.0 s must be a finite number >= 0"),
    ("simulation.controller.kp", 0.0, "simulation.controller.kp = 0.0 must be a finite number > 0"),
    ("simulation.tracking.gains", "soft", "simulation.tracking.gains = 'soft' does not exist; choose one of drives, fixed"),
    ("compensation.mode", "quasi", "compensation.mode = 'quasi' does not exist; choose one of none, static, dynamic"),
    ("compensation.plan_stiffness_scale", -2.0, "compensation.plan_stiffness_scale = -2.0 must be a finite number > 0"),
    ("fidelity.stepping.samples", 0, r"fidelity.stepping.samples = 0 must be >= 1"),
    ("fidelity.tables.grid", 2, r"fidelity.tables.grid = 2 must be >= 3"),
    ("fidelity.stepping.stepped", 0, r"fidelity.stepping.stepped = 0 must be >= 1"),
    ("simulation.holdd", 1.0, "simulation.holdd is not a known field"),
])
def test_a_bad_setting_is_named_with_its_file(key, value, message):
    with pytest.raises(ValueError, match=message) as err:
        load_scenario(overrides={key: value})
    assert str(err.value).startswith(file_label(PAPER_TASK))


def test_an_override_reaches_every_section_and_is_recorded():
    s = load_scenario(overrides={"simulation.hold": 0.5, "compensation.mode": "dynamic",
                                 "fidelity.stepping.samples": 16})
    assert s.simulation.hold == 0.5 and s.compensation.mode == "dynamic" and s.fidelity.stepping.samples == 16
    assert '"simulation.hold": 0.5' in s.overrides


def test_with_overrides_is_a_new_tree_checked_like_a_file_and_the_old_one_is_unchanged():
    s = load_scenario()
    t = with_overrides(s, {"bounds.lower": [0.05, 0.1, 1.0], "bounds.upper": [0.4, 4.0, 40.0]})
    assert t.bounds.lower == (0.05, 0.1, 1.0) and s.bounds.lower != t.bounds.lower
    assert t == load_scenario(overrides={"bounds.lower": [0.05, 0.1, 1.0], "bounds.upper": [0.4, 4.0, 40.0]})
    assert with_overrides(t, {"simulation.hold": 0.2}).overrides.count("bounds.lower") == 1
    with pytest.raises(ValueError, match=r"bounds.upper\[0\] = 0.01 must be above bounds.lower\[0\] = 0.05"):
        with_overrides(t, {"bounds.upper[0]": 0.01})


def test_the_tree_is_frozen():
    s = load_scenario()
    with pytest.raises(dc.FrozenInstanceError):
        s.simulation.hold = 2.0
    with pytest.raises(dc.FrozenInstanceError):
        s.fidelity.stepping.samples = 1
    assert isinstance(s.robot.q_start, tuple) and isinstance(s.limits.torque, tuple)

"""The simulation settings file: the shipped one loads, and a bad choice is one clear error naming
the field, the value and what is valid."""
import pytest

from weld_robot.systems.config import DEFAULT_SIMULATION, load_simulation_config


def test_the_shipped_settings_load_with_the_structure_on_the_plants_acceleration():
    cfg = load_simulation_config()
    assert cfg.structure_acceleration == "plant" and cfg.tracking.gains == "drives"


@pytest.mark.parametrize("line, message", [
    ("structure_acceleration: commanded", "structure_acceleration = 'commanded': choose one of plant, command"),
    ("hold: -1.0", "hold = -1.0 must be >= 0"),
])
def test_a_bad_setting_is_named(tmp_path, line, message):
    key = line.split(":")[0]
    text = "\n".join(l for l in DEFAULT_SIMULATION.read_text().splitlines() if not l.startswith(key + ":"))
    path = tmp_path / "simulation.yaml"
    path.write_text(text + "\n" + line + "\n")
    with pytest.raises(ValueError, match=message):
        load_simulation_config(path)

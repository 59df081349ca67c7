"""A structure's fitted parameters (weld_robot.flex.parameters): the names refused, the bounds,
the default candidates, and two parameters on one component refused."""
import pytest

from weld_robot.flex.layout import weld_robot_structure
from weld_robot.flex.parameter_names import parameter_syntax
from weld_robot.flex.parameters import candidate_parameters, check_disjoint, structure_parameter


@pytest.fixture(scope="module")
def structure(params):
    return weld_robot_structure(params)


@pytest.mark.parametrize("name, message", [
    ("drive", "'drive' is not a parameter; one of 'drive K'"),
    ("drive 0", "'drive 0' is not a parameter"),
    ("beam", "'beam' is not a parameter"),
    ("bearing pin_N stiffness", "is not a parameter"),
    ("bearing pin_N+pin_N tilt", "is not a parameter"),
    ("reducer 7", "'reducer 7': the structure has no motor 7 (its drives: motors 1, 2, 3, 4, 5, 6)"),
    ("beam femur", "'beam femur': the structure has no beam of link 'femur' (links: rear_arm,"),
    ("bearing pin_N+pin_Q translation", "the structure has no joint 'pin_Q' (joints: joint_1,"),
])
def test_a_bad_parameter_is_refused_by_name(structure, name, message):
    with pytest.raises(ValueError) as err:
        structure_parameter(name, structure)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_parameters_and_their_bounds(structure):
    assert parameter_syntax("bearing pin_N+pin_M tilt") == ("tilt", ("pin_N", "pin_M"))
    p = structure_parameter("bearing pin_N+pin_M translation", structure)
    assert (p.nominal, p.lower, p.upper, p.unit) == (569490.0, 1e5, 1e9, "N/m")
    assert structure_parameter("servo 3", structure).nominal == 1.0
    names = [c.name for c in candidate_parameters(structure)]
    assert names[:6] == [f"drive {k}" for k in range(1, 7)] and "beam wrist" in names
    assert "bearing joint_1 tilt" in names and "bearing pin_F translation" in names
    with pytest.raises(ValueError, match="'drive 2' and 'reducer 2' both set the reducer of 2"):
        check_disjoint([structure_parameter("drive 2", structure), structure_parameter("reducer 2", structure)])
    with pytest.raises(ValueError, match="both set the translation of pin_M"):
        check_disjoint([structure_parameter(n, structure) for n in ("bearing pin_N+pin_M translation",
                                                                     "bearing pin_M translation")])

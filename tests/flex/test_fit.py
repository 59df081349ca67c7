"""Calibration of any structure (weld_robot.flex.fit): the counts of parameters refused."""
import numpy as np
import pytest

from weld_robot.flex.fit import fit_structure
from weld_robot.flex.layout import weld_robot_structure
from weld_robot.flex.pairing import MeasuredModes
from weld_robot.flex.parameters import structure_parameter

POSES = [np.radians([0.0, 90.0, 0.0, 0.0, 0.0, 0.0]), np.radians([5.0, 45.0, 12.0, 15.0, -67.0, 0.0])]


@pytest.fixture(scope="module")
def structure(params):
    return weld_robot_structure(params)


def test_too_many_parameters_are_refused(dyn, structure):
    """More parameters than fitted frequencies, or as many that the frequencies do not determine
    (drive 6 turns the torch about its own axis: Table 4's first two modes hardly feel it)."""
    m = MeasuredModes("Table 4", POSES[0], [6.836, 15.625], True)
    two = [structure_parameter(n, structure) for n in ("drive 2", "drive 3")]
    with pytest.raises(ValueError, match="do not determine the 2 parameters drive 2, drive 6"):
        fit_structure(dyn, structure, [m], [two[0], structure_parameter("drive 6", structure)])
    with pytest.raises(ValueError, match="3 parameters for 2 fitted"):
        fit_structure(dyn, structure, [m], two + [structure_parameter("drive 1", structure)])
    exact = fit_structure(dyn, structure, [m], two)         # determined: two drives, two modes
    assert max(abs(x.relative_error) for x in exact.modes) < 1e-6
    held = MeasuredModes("Table 4", POSES[0], [6.836, 15.625], False)
    with pytest.raises(ValueError, match="every measured mode is held out"):
        fit_structure(dyn, structure, [held], two)

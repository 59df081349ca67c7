"""The calibration: physical parameters, within their bounds, one frequency predicted."""
import copy

import numpy as np
import pytest

from weld_robot import paper
from weld_robot.flex.calibration import (DENSITY_RANGE, FIT_PARAMETERS, FITTED_TARGETS, calibrate,
                                         fitted_parameters, implied_densities, paired_frequencies, with_values)
from weld_robot.flex.parameters import TRANSLATION_BOUNDS


def test_the_committed_calibration(dyn, params):
    """models/params.yaml: the paired f1, f2 are Table 4's (fitted), f3 is predicted within 3 %;
    no fitted value at a bound; every beam's implied density within light alloy to steel."""
    f = paired_frequencies(dyn, params)["paired_hz"]
    target = np.array(paper.TABLE4_EXPERIMENT_HZ)
    np.testing.assert_allclose(f[list(FITTED_TARGETS)], target[list(FITTED_TARGETS)], rtol=1e-5)
    assert len(FIT_PARAMETERS) < len(target)
    predicted = [i for i in range(3) if i not in FITTED_TARGETS]
    assert np.all(np.abs(f[predicted] / target[predicted] - 1) < 0.03)
    assert not any(v["at_bound"] for v in fitted_parameters(params).values())
    for name, rho in implied_densities(params).items():
        assert DENSITY_RANGE[0] <= rho <= DENSITY_RANGE[1], name


def test_sections_outside_real_materials_are_refused(dyn, params):
    p = copy.deepcopy(params)
    p.flex.sections.right_crank.outer_diameter = 0.0264        # the old fit's crank: ~15,800 kg/m^3
    with pytest.raises(ValueError, match="right_crank.*outside"):
        calibrate(dyn, p)


#: what the calibration gave before it went through weld_robot.flex.fit (its own least squares on
#: RobotParams, three fixed starts, finite differences): pins.right, pins.left
#: (N/m) and the paired f1, f2, f3 (Hz)
BEFORE = {"pins.right": 569490.3297815036, "pins.left": 5471871.837665351}
BEFORE_HZ = (6.836, 15.625, 23.0343667)


def test_table4_through_the_general_fit_is_the_committed_one(dyn, params):
    """Table 4 through weld_robot.flex.fit gives the fit committed in models/params.yaml (written
    to 6 digits) and the one the old path gave, to the solver's tolerance; also from pins far
    from it (1e7 and 1e6 N/m), so it is a fit, not its start."""
    committed = {"pins.right": params.pins.right, "pins.left": params.pins.left}
    far = with_values(params, {"pins.right": 1e7, "pins.left": 1e6})
    for start in (params, far):
        fit = calibrate(dyn, start)
        for key, value in fit["fitted"].items():
            assert value == pytest.approx(committed[key], rel=1e-5)
            assert value == pytest.approx(BEFORE[key], rel=1e-7)
        np.testing.assert_allclose(fit["frequencies_hz"], BEFORE_HZ, rtol=1e-7)
        assert fit["at_bounds"] == [] and fit["fitted_targets"] == list(FITTED_TARGETS)
        assert [m.role for m in fit["fit"].modes] == ["fitted", "fitted", "predicted"]
        assert fit["fit"].modes[2].model_mode == 3            # drive 4's rotor mode (index 2) is not seen
    assert [(p.lower, p.upper) for p in FIT_PARAMETERS] == [TRANSLATION_BOUNDS] * 2


def test_the_calibration_refuses_what_it_cannot_write_back(dyn, params):
    with pytest.raises(ValueError, match="'drive 2' has no entry in the parameters file"):
        calibrate(dyn, params, fit=["drive 2"])

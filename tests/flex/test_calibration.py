"""The calibration: physical parameters, within their bounds, one frequency predicted."""
import copy

import numpy as np
import pytest

from weld_robot import paper
from weld_robot.flex.calibration import (DENSITY_RANGE, FIT_PARAMETERS, FITTED_TARGETS, calibrate,
                                         fitted_parameters, implied_densities, paired_frequencies)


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

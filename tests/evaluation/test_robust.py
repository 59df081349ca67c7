"""A wrong model: the scaled structures' frequencies against an eigensolution of the scaled
matrices, and the band of frequency errors."""
import numpy as np
import pytest
from scipy.linalg import eigh

from weld_robot.evaluation.robust import frequency_errors, scaled_plans


def test_a_scaled_structure_has_every_frequency_scaled(paper_plan):
    """Every stiffness times (1 + e)^2: the reduced structure's frequencies at mid-path, solved here
    from its own M and K, are the nominal ones times (1 + e)."""
    errors = frequency_errors(0.1, 5)
    np.testing.assert_allclose(errors, [-0.1, -0.05, 0.0, 0.05, 0.1])
    nominal = paper_plan.tables.flex.reduced
    k = len(nominal.s) // 2
    f0 = np.sqrt(eigh(nominal.K[k], nominal.M[k], eigvals_only=True)[:4])
    for e, ev in zip(errors, scaled_plans(paper_plan, errors)):
        red = ev.tables.flex.reduced
        f = np.sqrt(eigh(red.K[k], red.M[k], eigvals_only=True)[:4])
        np.testing.assert_allclose(f, (1 + e) * f0, rtol=1e-9)


@pytest.mark.parametrize("band, points", [(0.0, 5), (0.6, 5), (0.1, 2), (float("nan"), 5)])
def test_a_bad_band_is_refused(band, points):
    with pytest.raises(ValueError, match="0 < band < 0.5 and points >= 3"):
        frequency_errors(band, points)

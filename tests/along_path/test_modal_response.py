"""The structure's modes as the timing laws see them, read off the stepping tables, against the
fast diagram's own torch oscillation: the model's ringing envelope follows the simulated one."""
import dataclasses as dc

import numpy as np
import pytest

from weld_robot.along_path.modal_response import modal_response
from weld_robot.evaluation.plan import law_on, make_plan, restep
from weld_robot.evaluation.simulate import evaluate
from weld_robot.trajectory.robust_jerk_limited import ringing


@pytest.fixture(scope="module")
def plan():
    p = make_plan()
    return restep(p, dc.replace(p.stepping, samples=256))


def test_the_modes_are_the_structures_lightest_followed_along_the_path(plan):
    modes = modal_response(plan.tables.flex, 3)
    f = modes.lam.imag / (2 * np.pi)
    # the first is the first natural frequency along the path (the tables' own eigensolutions)
    np.testing.assert_allclose(f[:, 0], np.interp(modes.s, plan.tables.flex.s, plan.tables.flex.frequencies_hz[:, 0]),
                               rtol=0.02)
    assert np.all(np.diff(f[:, 0]) < 0.05)                              # followed smoothly, no jump
    zeta = -modes.lam.real / np.abs(modes.lam)
    assert np.all(zeta < 0.5) and np.all(modes.torch > 0)
    with pytest.raises(ValueError, match="count = 0"):
        modal_response(plan.tables.flex, 0)


def test_the_models_ringing_follows_the_fast_diagrams_torch_oscillation(plan):
    law = law_on(plan, "double_s", 0.18, 0.8, 8.0)
    (_, rec), = evaluate(plan, [law], hold=0.4)
    o = np.linalg.norm((rec.torch_vibration - rec.torch_quasi_static)[:, :3], axis=1)
    h = 1e-3
    t = np.arange(int(np.ceil((law.duration + 0.4) / h)) + 1) * h
    model = ringing(law.evaluate(t)[2], h, modal_response(plan.tables.flex, 3)).sum(axis=1)
    for t0 in (0.4, 0.7, 1.0, 1.5, 1.7):                                 # the cruise and after the stop
        sim = o[(rec.t > t0 - 0.1) & (rec.t < t0 + 0.1)].max()
        env = model[(t > t0 - 0.1) & (t < t0 + 0.1)].max()
        assert 0.8 * sim <= env <= 1.35 * sim, (t0, sim, env)             # an envelope, a little above

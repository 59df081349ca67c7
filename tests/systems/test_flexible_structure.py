"""The reference diagram's FlexibleStructure against the plain Newmark functions."""
import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from weld_robot.flex.model import FlexModel
from weld_robot.flex.response import elastic_response
from weld_robot.systems.flexible_structure import FlexibleStructure
from weld_robot.trajectory.polynomial import Quintic

from conftest import P0, PF


@pytest.fixture(scope="module")
def model(dyn):
    return FlexModel(dyn)


def test_leaf_system_matches_the_plain_function(model, params):
    """The same numbers come out of FlexibleStructure and of elastic_response on one trajectory,
    sample for sample: the logger at t_k sees the state of t_k (the update that t_k commits)."""
    law = Quintic(0.0, 1.0, 0.3)
    q0, q1 = P0, PF
    dt, steps = 1e-3, 200
    t = dt * np.arange(steps)
    s, sd, sdd, _ = law.evaluate(t)
    dq = q1 - q0
    q, v, a = q0 + np.outer(s, dq), np.outer(sd, dq), np.outer(sdd, dq)
    ref = elastic_response(model, q, v, a, dt=dt)
    b = DiagramBuilder()
    flex = b.AddSystem(FlexibleStructure(model, dt=dt))
    for name, x in (("q", q), ("v", v), ("a", a)):      # exact samples: first-order-hold trajectories
        src = b.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(t, x.T)))
        b.Connect(src.get_output_port(), flex.GetInputPort(name))
    log = LogVectorOutput(flex.GetOutputPort("torch_total"), b, dt)
    sim = Simulator(b.Build())
    sim.AdvanceTo(t[-1])
    data = log.FindLog(sim.get_context()).data().T
    assert data.shape[0] == steps
    # equal to rounding: the inputs pass through a first-order-hold trajectory (1e-9 of the signal)
    np.testing.assert_allclose(data, ref["torch"], rtol=1e-9, atol=1e-12)
    assert np.abs(ref["torch"][:, :3] - ref["torch"][0, :3]).max() > 1e-7   # it did move

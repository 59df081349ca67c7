"""The flexible substructure model (paper Sec 3) as a Drake LeafSystem over weld_robot.flex."""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from weld_robot.flex.model import FlexModel
from weld_robot.flex.newmark import Newmark
from weld_robot.flex.response import DEFAULT_DT, ElasticSample, elastic_start, elastic_step
from weld_robot.systems.path_projected import _is_current


class FlexibleStructure(LeafSystem):
    """Newmark integration of the full KED model driven by the rigid motion of the plant.

    Input ports: q (n,) rad, v (n,) rad/s, a (n,) rad/s^2 (the rigid joint motion).
    Output ports (6,) each, [dx, dy, dz (m); rx, ry, rz (rad)] at the torch tip:
        torch_total: the elastic displacement.
        torch_vibration: its motion-induced part (total minus the static gravity deflection at
            the current pose).
        torch_quasi_static: the static response to the motion's inertial load.
    Discrete state: [U; U'; U''] (3N,) and the time of the last update (1,), updated every ``dt``
    s from t = dt on (the update at t_k steps from t_(k-1) to t_k, assembling the instantaneous
    structure and its load at t_k); at initialisation the structure rests in static equilibrium
    under the load of the initial inputs.

    As in :class:`~weld_robot.systems.path_projected.ReducedFlexibleStructure`, the outputs are
    the structure at the current time on the update grid, from a declared cache entry that holds
    the step the next update commits.

    Args:
        model: the assembled KED model (physical parameters come from it).  dt: Newmark step (s).
    """

    def __init__(self, model: FlexModel, dt: float = DEFAULT_DT) -> None:
        super().__init__()
        self.model, self.newmark = model, Newmark(dt)
        n, N = model.dyn.n, model.N
        self._N = N
        self._q, self._v, self._a = (self.DeclareVectorInputPort(name, n) for name in ("q", "v", "a"))
        self._x = self.DeclareDiscreteState(3 * N)
        self._t = self.DeclareDiscreteState(1)
        self.DeclareInitializationDiscreteUpdateEvent(self.Initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(dt, dt, self.Update)
        self._now = self.DeclareCacheEntry(
            "structure_now", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcNow),
            {self.xd_ticket(), self.time_ticket()}
            | {self.input_port_ticket(p.get_index()) for p in (self._q, self._v, self._a)})
        ticket = {self._now.ticket()}
        for name in ("torch_total", "torch_vibration", "torch_quasi_static"):
            self.DeclareVectorOutputPort(name, 6, self._output(name), prerequisites_of_calc=ticket)

    def _inputs(self, context):
        return self._q.Eval(context), self._v.Eval(context), self._a.Eval(context)

    def Initialize(self, context, discrete_state) -> None:
        x = elastic_start(self.model, *self._inputs(context))
        discrete_state.get_mutable_vector(self._x).SetFromVector(np.concatenate([x.u, x.v, x.a]))
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])

    def CalcNow(self, context, value) -> None:
        x = context.get_discrete_state(self._x).get_value()
        N = self._N
        state = ElasticSample(x[:N], x[N:2 * N], x[2 * N:], *([None] * 3))
        if not _is_current(context, self._t, self.newmark.dt):
            value.set_value(elastic_step(self.model, self.newmark, state, *self._inputs(context)))
        else:   # the state is current: what it shows at the current pose
            value.set_value(elastic_step(self.model, None, state, *self._inputs(context)))

    def Update(self, context, discrete_state) -> None:
        x = self._now.Eval(context)
        discrete_state.get_mutable_vector(self._x).SetFromVector(np.concatenate([x.u, x.v, x.a]))
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])

    def _output(self, name: str):
        def calc(context, output: BasicVector) -> None:
            output.SetFromVector(getattr(self._now.Eval(context), name))
        return calc

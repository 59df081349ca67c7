"""The flexible substructure model (paper Sec 3) as a Drake LeafSystem over weld_robot.flex."""
from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from weld_robot.flex.model import FlexModel
from weld_robot.flex.response import DEFAULT_DT, DEFAULT_REASSEMBLE, ElasticIntegrator


class FlexibleStructure(LeafSystem):
    """Newmark integration of the KED model driven by the rigid motion of the plant.

    Discrete state: [U (N); U' (N); U'' (N); torch (6)], updated every ``dt`` s from t = dt on
    (the update at t_k steps from t_(k-1) to t_k with the load at t_k); at initialisation the
    structure is put at rest in static equilibrium under the load of the initial inputs.

    Input ports:
        state: rigid joint state [q; v] (2n,) rad, rad/s.
        acceleration: rigid joint accelerations (n,) rad/s^2.
    Output ports:
        torch_elastic_displacement: torch-tip elastic [dx, dy, dz (m); rx, ry, rz (rad)] (6,).

    Args:
        model: the assembled KED model (physical parameters come from it).
        dt: Newmark step (s).  reassemble_every: steps between re-assemblies of the structure.

    The LU factors of the current structure are a cache derived from q, not state.
    """

    def __init__(self, model: FlexModel, dt: float = DEFAULT_DT,
                 reassemble_every: int = DEFAULT_REASSEMBLE) -> None:
        super().__init__()
        self.model = model
        self.integrator = ElasticIntegrator(model, dt, reassemble_every)
        n, N = 6, model.N
        self._N = N
        self._state = self.DeclareVectorInputPort("state", 2 * n)
        self._acc = self.DeclareVectorInputPort("acceleration", n)
        self._x = self.DeclareDiscreteState(3 * N + 6)
        self.DeclareInitializationDiscreteUpdateEvent(self.Initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(dt, dt, self.Update)
        self.DeclareVectorOutputPort("torch_elastic_displacement", 6, self.CalcTorch,
                                     prerequisites_of_calc={self.xd_ticket()})

    def _inputs(self, context):
        x = self._state.Eval(context)
        return x[:6], x[6:], self._acc.Eval(context)

    def Initialize(self, context, discrete_state) -> None:
        u, v, a = self.integrator.start(*self._inputs(context))
        discrete_state.get_mutable_vector(self._x).SetFromVector(
            np.concatenate([u, v, a, self.integrator.torch(u)]))

    def Update(self, context, discrete_state) -> None:
        x = context.get_discrete_state(self._x).get_value()
        N = self._N
        u, v, a = self.integrator.step((x[:N], x[N:2 * N], x[2 * N:3 * N]), *self._inputs(context))
        discrete_state.get_mutable_vector(self._x).SetFromVector(
            np.concatenate([u, v, a, self.integrator.torch(u)]))

    def CalcTorch(self, context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._x).get_value()[-6:])

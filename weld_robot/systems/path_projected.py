"""Path-projected robot and structure: the fast candidate diagram's systems over the path
tables, for a batch of N candidates stepped in lockstep (N = 1: one candidate).

Each system reads the batch's path state from one port and gives what it computes on one port,
its quantities one after the other (as MultibodyPlant's state port gives [q; v]); the diagram
splits them with Demultiplexers into one port per quantity (``weld_robot.systems.diagrams``).
One port each keeps the Python calls per step few: the optimiser's time goes to them.
"""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from weld_robot.along_path.rigid import RigidTables

from weld_robot.along_path.stepping import FlexTables

#: the parts of PathProjectedRobot's ``rigid_motion``, in order, each (N n,)
RIGID_PARTS = ("q", "v", "a", "motor_torque", "motor_power")
#: the parts of ReducedFlexibleStructure's ``torch``, in order, each (6N,)
TORCH_PARTS = ("torch_total", "torch_vibration", "torch_quasi_static")


def _is_current(context, t_last_index, step: float) -> bool:
    """Whether the discrete state was updated at the context's time.  Drake computes a periodic
    update's times (offset + k h) and a logger's (k h) separately, so the same grid instant can
    differ in the last bit and come in either order: times within half a step are the same instant."""
    return abs(context.get_time() - context.get_discrete_state(t_last_index).get_value()[0]) < 0.5 * step


class PathProjectedRobot(LeafSystem):
    """The rigid robot moving along the tabulated path: joint motion and drive quantities of each
    candidate from its (s, sdot, sddot) through :meth:`RigidTables.motion_array` (exact
    path-projected dynamics, Eq 15).

    Input port path_state (3N,): [s (N) m; sdot (N) m/s; sddot (N) m/s^2].
    Output port rigid_motion (5 N n,): [q (rad); v (rad/s); a (rad/s^2); motor_torque (N m,
    motor side); motor_power (W)], each (N n,) candidate by candidate (``RIGID_PARTS``).
    """

    def __init__(self, tables: RigidTables, count: int = 1) -> None:
        super().__init__()
        self.tables, self.count = tables, count
        n = tables.q.shape[1]
        self._path_state = self.DeclareVectorInputPort("path_state", 3 * count)
        self.DeclareVectorOutputPort("rigid_motion", len(RIGID_PARTS) * count * n, self.CalcRigidMotion,
                                     prerequisites_of_calc={self._path_state.ticket()})

    def CalcRigidMotion(self, context, output: BasicVector) -> None:
        motion = self.tables.motion_array(*self._path_state.Eval(context).reshape(3, self.count))
        output.SetFromVector(motion.transpose(1, 0, 2).ravel())


class ReducedFlexibleStructure(LeafSystem):
    """The KED structure on the tabulated Ritz basis for N candidates, stepped together by its
    exact first-order-hold discretisation every ``tables.step`` s (from t = step; at
    initialisation every candidate rests in static equilibrium at its path state).

    Input port path_state (3N,): [s (N) m; sdot (N) m/s; sddot (N) m/s^2].
    Output ports, candidate by candidate:
        torch (18N,): [torch_total; torch_vibration; torch_quasi_static] (``TORCH_PARTS``), each
            (6N,) [dx, dy, dz (m); rx, ry, rz (rad)] per candidate: the torch's elastic
            displacement; its motion-induced part (total minus the static gravity deflection);
            the static response of the torch to the motion's load (the part of torch_vibration
            that follows the load without ringing).
        elastic_coordinates (rN,): the motion-induced Ritz coordinates y; U = basis @ y.
    Discrete state: each candidate's (3r,) of :class:`FlexTables` (the deviation from the
    quasi-static response and that response) at the last update, and the time of that
    update (1,).

    The outputs are the structure at the current time on the update grid: after the update at
    t_k they are the state it committed; at t_k before it (where loggers sample, Drake
    publishing before updating) they are the step the update will commit, computed once in a
    declared cache entry that the update then reads (with the path positions' place in the
    tables, which the torch output reuses).
    """

    def __init__(self, tables: FlexTables, count: int = 1) -> None:
        super().__init__()
        self.tables, self.count = tables, count
        r = tables.r
        self._path_state = self.DeclareVectorInputPort("path_state", 3 * count)
        self._x = self.DeclareDiscreteState(3 * r * count)
        self._t = self.DeclareDiscreteState(1)
        self.DeclareInitializationDiscreteUpdateEvent(self.Initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(tables.step, tables.step, self.Update)
        self._step = self.DeclareCacheEntry(
            "structure_step", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcStep),
            {self.xd_ticket(), self.time_ticket(), self._path_state.ticket()})
        ticket = {self._step.ticket()}
        self.DeclareVectorOutputPort("torch", 3 * 6 * count, self.CalcTorch, prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("elastic_coordinates", r * count, self.CalcElasticCoordinates,
                                     prerequisites_of_calc=ticket)

    def _path(self, context) -> np.ndarray:
        return self._path_state.Eval(context).reshape(3, self.count)

    def Initialize(self, context, discrete_state) -> None:
        x = self.tables.initial_state(*self._path(context))
        discrete_state.get_mutable_vector(self._x).SetFromVector(x.ravel())
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])

    def CalcStep(self, context, value) -> None:
        """(states (N, 3r), path states (3, N), their place in the tables) at the current time:
        the state as committed at this instant, or the step to it."""
        x = context.get_discrete_state(self._x).get_value().reshape(self.count, 3 * self.tables.r)
        path = self._path(context)
        at = self.tables.locate(path[0])
        if not _is_current(context, self._t, self.tables.step):
            x = self.tables.advance(x, *path, at)
        value.set_value((x, path, at))

    def CalcTorch(self, context, output: BasicVector) -> None:
        x, path, at = self._step.Eval(context)
        output.SetFromVector(self.tables.torch_array(x, *path, at).transpose(1, 0, 2).ravel())

    def CalcElasticCoordinates(self, context, output: BasicVector) -> None:
        output.SetFromVector(self.tables.coordinates(self._step.Eval(context)[0]).ravel())

    def Update(self, context, discrete_state) -> None:
        discrete_state.get_mutable_vector(self._x).SetFromVector(self._step.Eval(context)[0].ravel())
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])

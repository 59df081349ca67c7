"""Path-projected robot and structure: the fast candidate diagram's systems over the path
tables, for a batch of N candidates stepped in lockstep (N = 1: one candidate)."""
from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from weld_robot.evaluation.path_tables import FlexTables, RigidTables


def _is_current(context, t_last_index, step: float) -> bool:
    """Whether the discrete state was updated at the context's time.  Drake computes a periodic
    update's times (offset + k h) and a logger's (k h) separately, so the same grid instant can
    differ in the last bit and come in either order: times within half a step are the same instant."""
    return abs(context.get_time() - context.get_discrete_state(t_last_index).get_value()[0]) < 0.5 * step


def _path_inputs(system: LeafSystem, count: int):
    return [system.DeclareVectorInputPort(name, count) for name in ("s", "sdot", "sddot")]


class PathProjectedRobot(LeafSystem):
    """The rigid robot moving along the tabulated path: joint motion and drive quantities of each
    candidate from its (s, sdot, sddot) through :meth:`RigidTables.motion` (exact path-projected
    dynamics, Eq 15).

    Input ports (N,) each: s (m), sdot (m/s), sddot (m/s^2).
    Output ports (N n,) each, candidate by candidate: q (rad), v (rad/s), a (rad/s^2),
    motor_torque (N m, motor side), motor_power (W).

    The motion is one declared cache entry computed from the inputs; the outputs read it.
    """

    QUANTITIES = ("q", "v", "a", "motor_torque", "motor_power")

    def __init__(self, tables: RigidTables, count: int = 1) -> None:
        super().__init__()
        self.tables, self.count = tables, count
        self._inputs = _path_inputs(self, count)
        n = tables.q.shape[1]
        self._motion = self.DeclareCacheEntry(
            "rigid_motion", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcMotion),
            {self.input_port_ticket(p.get_index()) for p in self._inputs})
        for name in self.QUANTITIES:
            self.DeclareVectorOutputPort(name, count * n, self._output(name),
                                         prerequisites_of_calc={self._motion.ticket()})

    def CalcMotion(self, context, value) -> None:
        value.set_value(self.tables.motion(*(p.Eval(context) for p in self._inputs)))

    def _output(self, name: str):
        def calc(context, output: BasicVector) -> None:
            output.SetFromVector(getattr(self._motion.Eval(context), name).ravel())
        return calc


class ReducedFlexibleStructure(LeafSystem):
    """The KED structure on the tabulated Ritz basis for N candidates, stepped together by its
    exact first-order-hold discretisation every ``tables.step`` s (from t = step; at
    initialisation every candidate rests in static equilibrium at its path state).

    Input ports (N,) each: s, sdot, sddot.
    Output ports, candidate by candidate:
        torch_total (6N,): torch elastic [dx, dy, dz (m); rx, ry, rz (rad)].
        torch_vibration (6N,): its motion-induced part (total minus the static gravity deflection).
        torch_quasi_static (6N,): the static response of the torch to the motion's load (the
            part of torch_vibration that follows the load without ringing).
        elastic_coordinates (rN,): the motion-induced Ritz coordinates y; U = basis @ y.
    Discrete state: each candidate's (3r,) of :class:`FlexTables` (the deviation from the
    quasi-static response and that response) at the last update, and the time of that
    update (1,).

    The outputs are the structure at the current time on the update grid: after the update at
    t_k they are the state it committed; at t_k before it (where loggers sample, Drake
    publishing before updating) they are the step the update will commit, computed once in a
    declared cache entry that the update then reads.  The torch outputs are a second cache entry
    over that one, computed only where an output is read.
    """

    def __init__(self, tables: FlexTables, count: int = 1) -> None:
        super().__init__()
        self.tables, self.count = tables, count
        r = tables.r
        self._inputs = _path_inputs(self, count)
        self._x = self.DeclareDiscreteState(3 * r * count)
        self._t = self.DeclareDiscreteState(1)
        self.DeclareInitializationDiscreteUpdateEvent(self.Initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(tables.step, tables.step, self.Update)
        inputs = {self.input_port_ticket(p.get_index()) for p in self._inputs}
        self._step = self.DeclareCacheEntry(
            "structure_step", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcStep),
            {self.xd_ticket(), self.time_ticket()} | inputs)
        self._torch = self.DeclareCacheEntry(
            "torch_now", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcTorch),
            {self._step.ticket()} | inputs)
        ticket = {self._torch.ticket()}
        self.DeclareVectorOutputPort("torch_total", 6 * count, self._output(0), prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("torch_vibration", 6 * count, self._output(1), prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("torch_quasi_static", 6 * count, self._output(2), prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("elastic_coordinates", r * count,
                                     lambda c, o: o.SetFromVector(tables.coordinates(self._step.Eval(c)).ravel()),
                                     prerequisites_of_calc={self._step.ticket()})

    def _path(self, context):
        return [p.Eval(context) for p in self._inputs]

    def Initialize(self, context, discrete_state) -> None:
        x = self.tables.initial_state(*self._path(context))
        discrete_state.get_mutable_vector(self._x).SetFromVector(x.ravel())
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])

    def CalcStep(self, context, value) -> None:
        """The candidates' states (N, 3r) at the current time: as committed at this instant, or
        the step to it."""
        x = context.get_discrete_state(self._x).get_value().reshape(self.count, 3 * self.tables.r)
        if not _is_current(context, self._t, self.tables.step):
            x = self.tables.advance(x, *self._path(context))
        value.set_value(x)

    def CalcTorch(self, context, value) -> None:
        """(torch_total, torch_vibration, torch_quasi_static) at the current time (only where an
        output is read: the loggers' instants)."""
        value.set_value(self.tables.torch_parts(self._step.Eval(context), *self._path(context)))

    def Update(self, context, discrete_state) -> None:
        discrete_state.get_mutable_vector(self._x).SetFromVector(self._step.Eval(context).ravel())
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])

    def _output(self, k: int):
        def calc(context, output: BasicVector) -> None:
            output.SetFromVector(self._torch.Eval(context)[k].ravel())
        return calc

"""Path-projected robot and structure: the fast candidate diagram's systems over the path
tables, for a batch of N candidates stepped in lockstep (N = 1: one candidate), each reporting S
samples of every step (what happened within it, not only at its end).

Each system reads the batch's sampled path state from one port and gives what it computes on one
port, its quantities one after the other (as MultibodyPlant's state port gives [q; v]); the diagram
splits them with Demultiplexers into one port per quantity (``weld_robot.systems.diagrams``).
One port each keeps the Python calls per step few: the optimiser's time goes to them.  Every
quantity is laid out candidate by candidate, then sample by sample, then component by component.
"""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from weld_robot.along_path.rigid import RigidTables

from weld_robot.along_path.stepping import FlexTables
from weld_robot.systems.path_timing import SAMPLED_PARTS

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
    candidate at each sample from its (s, sdot, sddot) through :meth:`RigidTables.motion_array`
    (exact path-projected dynamics, Eq 15).

    Input port path_samples (4 N S,): [t; s; sdot; sddot] (``SAMPLED_PARTS``), each (N S,).
    Output port rigid_motion (5 N S n,): [q (rad); v (rad/s); a (rad/s^2); motor_torque (N m,
    motor side); motor_power (W)], each (N S n,) (``RIGID_PARTS``).
    """

    def __init__(self, tables: RigidTables, count: int = 1, samples: int = 1) -> None:
        super().__init__()
        self.tables, self.count, self.samples = tables, count, samples
        n = tables.q.shape[1]
        self._path = self.DeclareVectorInputPort("path_samples", len(SAMPLED_PARTS) * count * samples)
        self.DeclareVectorOutputPort("rigid_motion", len(RIGID_PARTS) * count * samples * n, self.CalcRigidMotion,
                                     prerequisites_of_calc={self._path.ticket()})

    def CalcRigidMotion(self, context, output: BasicVector) -> None:
        _, s, sd, sdd = self._path.Eval(context).reshape(4, -1)
        output.SetFromVector(self.tables.motion_array(s, sd, sdd).transpose(1, 0, 2).ravel())


RINGING = 2      # ringing integrals per candidate: cruise, residual
MOMENTS = 12     # and then, with ``moments``, Eq 57's (2 x 6)


class ReducedFlexibleStructure(LeafSystem):
    """The KED structure on the tabulated Ritz basis for N candidates, stepped together every
    ``tables.step`` s (from t = step; at initialisation every candidate rests in static
    equilibrium at its path state), exactly through each law's breakpoints
    (:meth:`FlexTables.advance`); it integrates each candidate's ringing exactly over its weld
    window and over the ``hold`` s after its stop (:meth:`LawBatch.ringing_windows`), and the
    moments of the torch's motion-induced deviation over its motion [0, T] that Eq 57 takes
    (``hold`` None: it does not, and ``ringing_integrals`` stays zero; ``moments`` False: not
    the moments, and ``ringing_integrals`` has only the two ringing integrals per candidate).

    Input ports:
        path_samples (4 N S,): [t; s; sdot; sddot] at the step's S sample instants.
        laws: the candidates' :class:`~weld_robot.trajectory.batch.LawBatch` (abstract).
    Output ports, candidate by candidate and sample by sample:
        torch (18 N S,): [torch_total; torch_vibration; torch_quasi_static] (``TORCH_PARTS``),
            each (6 N S,) [dx, dy, dz (m); rx, ry, rz (rad)]: the torch's elastic displacement;
            its motion-induced part (total minus the static gravity deflection); the static
            response of the torch to the motion's load (the part of torch_vibration that follows
            the load without ringing).
        elastic_coordinates (r N,): the motion-induced Ritz coordinates y now; U = basis @ y.
        ringing_integrals (w N,): per candidate [int |o|^2 dt over the weld window,
            int |o|^2 dt over the hold] (m^2 s), o the torch's oscillatory deviation
            (translation), then with ``moments`` [int e_a dt (6), int e_a^2 dt (6)] over [0, T]
            (m s or rad s, m^2 s or rad^2 s), e = torch_vibration, so far
            (:meth:`FlexTables.advance`); w = RINGING (+ MOMENTS with ``moments``).
    Discrete state: each candidate's (3r,) of :class:`FlexTables` ([d; v; y_s]) at the last
    update, y at that step's samples (N S r,), the time of that update (1,), and the ringing
    integrals then (w N,).

    The outputs are the structure over the step that ends at the current time: at t_k before the
    update, the step the update will commit, computed once in a declared cache entry that the
    update then reads; after it, the step it committed.  (Drake computes a periodic update's
    times, offset + k h, and a logger's, k h, separately, so at the same grid instant either may
    come first; the loggers see the same step either way.)
    """

    def __init__(self, tables: FlexTables, count: int = 1, samples: int = 1, hold: float | None = 0.0,
                 moments: bool = True) -> None:
        super().__init__()
        self.tables, self.count, self.samples = tables, count, samples
        self.hold = None if hold is None else float(hold)
        self.moments = bool(moments)
        self.width = RINGING + MOMENTS * self.moments          # ringing integrals per candidate
        r = tables.r
        self._path = self.DeclareVectorInputPort("path_samples", len(SAMPLED_PARTS) * count * samples)
        self._laws = self.DeclareAbstractInputPort("laws", AbstractValue.Make(None))
        self._x = self.DeclareDiscreteState(3 * r * count)
        self._d = self.DeclareDiscreteState(r * count * samples)
        self._t = self.DeclareDiscreteState(1)
        self._ring = self.DeclareDiscreteState(self.width * count)
        self.DeclareInitializationDiscreteUpdateEvent(self.Initialize)
        self.DeclarePeriodicDiscreteUpdateEvent(tables.step, tables.step, self.Update)
        self._step = self.DeclareCacheEntry(
            "structure_step", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcStep),
            {self.xd_ticket(), self.time_ticket(), self._path.ticket(), self._laws.ticket()})
        ticket = {self._step.ticket()}
        self.DeclareVectorOutputPort("torch", len(TORCH_PARTS) * 6 * count * samples, self.CalcTorch,
                                     prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("elastic_coordinates", r * count, self.CalcElasticCoordinates,
                                     prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("ringing_integrals", self.width * count, self.CalcRingingIntegrals,
                                     prerequisites_of_calc=ticket)

    def _samples(self, context) -> np.ndarray:
        """The path samples (4, N, S)."""
        return self._path.Eval(context).reshape(4, self.count, self.samples)

    def Initialize(self, context, discrete_state) -> None:
        _, s, sd, sdd = self._samples(context)[:, :, -1]
        x = self.tables.initial_state(s, sd, sdd)
        discrete_state.get_mutable_vector(self._x).SetFromVector(x.ravel())
        y = np.repeat(self.tables.coordinates(x)[:, None, :], self.samples, axis=1)
        discrete_state.get_mutable_vector(self._d).SetFromVector(y.ravel())
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])
        discrete_state.get_mutable_vector(self._ring).SetFromVector(np.zeros(self.width * self.count))

    def CalcStep(self, context, value) -> None:
        """(state now (N, 3r), y at the samples (N, S, r), path samples (4, N, S), ringing
        integrals (w N,)): the state as committed at this instant, or the step to it."""
        r = self.tables.r
        x = context.get_discrete_state(self._x).get_value().reshape(self.count, 3 * r)
        ring = context.get_discrete_state(self._ring).get_value()
        path = self._samples(context)
        if _is_current(context, self._t, self.tables.step):
            y = context.get_discrete_state(self._d).get_value().reshape(self.count, self.samples, r)
            value.set_value((x, y, path, ring.copy()))
            return
        t_last = context.get_discrete_state(self._t).get_value()[0]
        laws = self._laws.Eval(context)
        windows = profile = None
        if self.hold is not None:
            windows = laws.ringing_windows(self.hold)
            if self.moments:     # [0, T]: cuts no piece the windows do not (T starts the hold window)
                profile = np.stack([np.zeros_like(laws.t1), laws.t1], axis=1)
        x_new, y, add = self.tables.advance(x, t_last, context.get_time(), laws, path[0], windows, profile)
        value.set_value((x_new, y, path, ring + add.ravel() if windows is not None else ring.copy()))

    def CalcTorch(self, context, output: BasicVector) -> None:
        _, y, path, _ = self._step.Eval(context)
        _, s, sd, sdd = (p.ravel() for p in path)
        out = self.tables.torch_array(y.reshape(-1, self.tables.r), s, sd, sdd)      # (N S, 3, 6)
        output.SetFromVector(out.transpose(1, 0, 2).ravel())

    def CalcElasticCoordinates(self, context, output: BasicVector) -> None:
        output.SetFromVector(self.tables.coordinates(self._step.Eval(context)[0]).ravel())

    def CalcRingingIntegrals(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._step.Eval(context)[3])

    def Update(self, context, discrete_state) -> None:
        x, y, _, ring = self._step.Eval(context)
        discrete_state.get_mutable_vector(self._ring).SetFromVector(ring)
        discrete_state.get_mutable_vector(self._x).SetFromVector(x.ravel())
        discrete_state.get_mutable_vector(self._d).SetFromVector(y.ravel())
        discrete_state.get_mutable_vector(self._t).SetFromVector([context.get_time()])

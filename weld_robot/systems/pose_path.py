"""The desired torch motion along a pose path, as a Drake system."""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from weld_robot.along_path.feedforward import law_derivatives


class PosePath(LeafSystem):
    """The desired torch motion along a path (an :class:`~weld_robot.trajectory.path.ArcPath`
    or any object with its ``evaluate(s, sdot, sddot)``; given the ``law``, ``evaluate(s, sdot,
    sddot, sdddot, sddddot)`` with the law's jerk and snap at the context's time, for a path whose correction follows
    the motion, :class:`~weld_robot.trajectory.corrected.FeedforwardPath`).

    Input port path_state (3,): [s (m), sdot (m/s), sddot (m/s^2)].
    Output ports:
        X_WE_desired: RigidTransform of the torch in the world.
        V_WE_desired: twist [w; v] (6,) rad/s, m/s, world frame.
        A_WE_desired: spatial acceleration [alpha; a] (6,).
        p_WE_desired: torch position (3,) m.
    """

    def __init__(self, path, law=None) -> None:
        super().__init__()
        self.path, self.law = path, law
        self._path_state = self.DeclareVectorInputPort("path_state", 3)
        tickets = {self._path_state.ticket()} | ({self.time_ticket()} if law is not None else set())
        self._desired = self.DeclareCacheEntry(
            "desired", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcDesired), tickets)
        ticket = {self._desired.ticket()}
        self.DeclareAbstractOutputPort("X_WE_desired", lambda: AbstractValue.Make(RigidTransform()),
                                       self.CalcPose, prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("V_WE_desired", 6, self.CalcTwist, prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("A_WE_desired", 6, self.CalcAcceleration, prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("p_WE_desired", 3, self.CalcPosition, prerequisites_of_calc=ticket)

    def CalcDesired(self, context, value) -> None:
        state = self._path_state.Eval(context)
        if self.law is None:
            value.set_value(self.path.evaluate(*state))
        else:                                   # the path's correction follows the law's jerk and snap too
            value.set_value(self.path.evaluate(*state, *law_derivatives(self.law, np.array([context.get_time()]))[3:, 0]))

    def CalcPose(self, context, output) -> None:
        p, R, _, _ = self._desired.Eval(context)
        output.set_value(RigidTransform(RotationMatrix(R), p))

    def CalcTwist(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._desired.Eval(context)[2])

    def CalcAcceleration(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._desired.Eval(context)[3])

    def CalcPosition(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._desired.Eval(context)[0])

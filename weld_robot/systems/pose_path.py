"""The desired torch motion along a pose path, as a Drake system."""
from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer


class PosePath(LeafSystem):
    """The desired torch motion along a path (an :class:`~weld_robot.trajectory.path.ArcPath`
    or any object with its ``evaluate(s, sdot, sddot)``).

    Input port path_state (3,): [s (m), sdot (m/s), sddot (m/s^2)].
    Output ports:
        X_WE_desired: RigidTransform of the torch in the world.
        V_WE_desired: twist [w; v] (6,) rad/s, m/s, world frame.
        A_WE_desired: spatial acceleration [alpha; a] (6,).
        p_WE_desired: torch position (3,) m.
    """

    def __init__(self, path) -> None:
        super().__init__()
        self.path = path
        self._path_state = self.DeclareVectorInputPort("path_state", 3)
        self._desired = self.DeclareCacheEntry(
            "desired", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcDesired),
            {self._path_state.ticket()})
        ticket = {self._desired.ticket()}
        self.DeclareAbstractOutputPort("X_WE_desired", lambda: AbstractValue.Make(RigidTransform()),
                                       self.CalcPose, prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("V_WE_desired", 6, self.CalcTwist, prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("A_WE_desired", 6, self.CalcAcceleration, prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("p_WE_desired", 3, self.CalcPosition, prerequisites_of_calc=ticket)

    def CalcDesired(self, context, value) -> None:
        value.set_value(self.path.evaluate(*self._path_state.Eval(context)))

    def CalcPose(self, context, output) -> None:
        p, R, _, _ = self._desired.Eval(context)
        output.set_value(RigidTransform(RotationMatrix(R), p))

    def CalcTwist(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._desired.Eval(context)[2])

    def CalcAcceleration(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._desired.Eval(context)[3])

    def CalcPosition(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._desired.Eval(context)[0])

"""Profile source and arc pose-path systems."""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import TrajectorySource

from weld_robot.path import ArcPath
from weld_robot.profiles import PiecewiseProfile


def make_profile_source(law: PiecewiseProfile, hold: float = 0.0) -> TrajectorySource:
    """Drake's TrajectorySource of the law: output ``[s, sdot, sddot]`` (3,), held ``hold`` s."""
    src = TrajectorySource(law.to_trajectory(hold=hold), output_derivative_order=2,
                           zero_derivatives_beyond_limits=True)
    src.set_name("profile_source")
    return src


class PosePath(LeafSystem):
    """The desired torch motion along an :class:`ArcPath`.

    Input ports:
        s: ``[s, sdot, sddot]`` (3,): arc length (m) and its rates.
    Output ports:
        X_WE_desired: RigidTransform of the torch in the world.
        V_WE_desired: twist [w; v] (6,) rad/s, m/s, world frame.
        A_WE_desired: spatial acceleration [alpha; a] (6,).
        p_WE_desired: torch position (3,) m (for logging).
    """

    def __init__(self, path: ArcPath) -> None:
        super().__init__()
        self.path = path
        self._s = self.DeclareVectorInputPort("s", 3)
        self.DeclareAbstractOutputPort("X_WE_desired", lambda: AbstractValue.Make(RigidTransform()),
                                       self.CalcPose)
        self.DeclareVectorOutputPort("V_WE_desired", 6, self.CalcTwist)
        self.DeclareVectorOutputPort("A_WE_desired", 6, self.CalcAcceleration)
        self.DeclareVectorOutputPort("p_WE_desired", 3, self.CalcPosition)

    def _eval(self, context):
        s, sd, sdd = self._s.Eval(context)
        return self.path.evaluate(s, sd, sdd)

    def CalcPose(self, context, output) -> None:
        p, R, _, _ = self._eval(context)
        output.set_value(RigidTransform(RotationMatrix(R), p))

    def CalcTwist(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._eval(context)[2])

    def CalcAcceleration(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._eval(context)[3])

    def CalcPosition(self, context, output: BasicVector) -> None:
        output.SetFromVector(np.asarray(self.path.position(self._s.Eval(context)[0])))

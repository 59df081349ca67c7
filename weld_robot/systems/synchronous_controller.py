"""The terminal-trajectory synchronous controller of paper Sec 2.2 (Eq 9) as a Drake LeafSystem."""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from weld_robot.clik import clik_rates, damped_pinv
from weld_robot.config import ControllerConfig
from weld_robot.kinematics import Arm, pose_error


class SynchronousController(LeafSystem):
    """CLIK: integrates the commanded joint motion so that the torch follows the desired pose.

    Discrete state q (n,) rad, updated every ``config.period`` s by
    q <- q + h qdot + h^2/2 qddot with (qdot, qddot) from Eq 9 (:func:`weld_robot.clik.clik_rates`).

    Input ports:
        X_WE_desired: RigidTransform, desired torch pose.
        V_WE_desired: desired twist [w; v] (6,).
        A_WE_desired: desired spatial acceleration [alpha; a] (6,).
    Output ports:
        state_command: [q; qdot] (2n,) rad, rad/s.
        acceleration_command: qddot (n,) rad/s^2.
        torch_error: e1 = pose error [rotation vector rad; position m] (6,) of the commanded q.

    Args:
        arm: kinematics of the arm (its own plant; the controller never touches the simulated one).
        config: gains and period.
        q_initial: initial joint angles (n,) rad.
    """

    def __init__(self, arm: Arm, config: ControllerConfig, q_initial: np.ndarray) -> None:
        super().__init__()
        self.arm, self.config = arm, config
        n = arm.n
        self._X = self.DeclareAbstractInputPort("X_WE_desired", AbstractValue.Make(RigidTransform()))
        self._V = self.DeclareVectorInputPort("V_WE_desired", 6)
        self._A = self.DeclareVectorInputPort("A_WE_desired", 6)
        self._q = self.DeclareDiscreteState(np.asarray(q_initial, float))
        self.DeclarePeriodicDiscreteUpdateEvent(config.period, 0.0, self.Update)
        self.DeclareVectorOutputPort("state_command", 2 * n, self.CalcStateCommand,
                                     prerequisites_of_calc={self.all_sources_ticket()})
        self.DeclareVectorOutputPort("acceleration_command", n, self.CalcAccelerationCommand,
                                     prerequisites_of_calc={self.all_sources_ticket()})
        self.DeclareVectorOutputPort("torch_error", 6, self.CalcTorchError,
                                     prerequisites_of_calc={self.all_sources_ticket()})
        self._memo: tuple | None = None

    def _rates(self, context) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        q = context.get_discrete_state(self._q).get_value()
        X_d = self._X.Eval(context)
        V_d, A_d = self._V.Eval(context), self._A.Eval(context)
        key = (context.get_time(), q.tobytes(), V_d.tobytes(), A_d.tobytes(),
               X_d.GetAsMatrix34().tobytes())
        if self._memo is not None and self._memo[0] == key:
            return self._memo[1]
        arm, c = self.arm, self.config
        e1 = pose_error(X_d, arm.pose(q))
        J = arm.jacobian(q)
        Jp = damped_pinv(J, c.singular_threshold, c.max_damping)
        qd, qdd = clik_rates(J, lambda v: arm.bias(q, v), e1, V_d, A_d, c.kp, c.kv, Jp)
        result = (q.copy(), qd, qdd, e1)
        self._memo = (key, result)
        return result

    def Update(self, context, discrete_state) -> None:
        q, qd, qdd, _ = self._rates(context)
        h = self.config.period
        discrete_state.get_mutable_vector(self._q).SetFromVector(q + h * qd + 0.5 * h * h * qdd)

    def CalcStateCommand(self, context, output: BasicVector) -> None:
        q, qd, _, _ = self._rates(context)
        output.SetFromVector(np.r_[q, qd])

    def CalcAccelerationCommand(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._rates(context)[2])

    def CalcTorchError(self, context, output: BasicVector) -> None:
        output.SetFromVector(self._rates(context)[3])


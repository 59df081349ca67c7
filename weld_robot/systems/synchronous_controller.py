"""The terminal-trajectory synchronous controller of paper Sec 2.2 (Eq 9) as a Drake LeafSystem."""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem, ValueProducer

from weld_robot.robot.kinematics import Arm, pose_error
from weld_robot.scenario.schema import ControllerConfig
from weld_robot.trajectory.clik import clik_rates, damped_pinv


class SynchronousController(LeafSystem):
    """CLIK as a discrete controller: every ``config.period`` s it commits the commanded joint
    rates of Eq 9 (:func:`weld_robot.trajectory.clik.clik_rates`) at the commanded position, and
    between updates it integrates them with the acceleration held:

        q(t) = q_k + tau qdot_k + tau^2/2 qddot_k,  qdot(t) = qdot_k + tau qddot_k,
        qddot(t) = qddot_k,  tau = t - t_k,

    so the commands are consistent (qddot is the derivative of qdot, qdot of q) whenever and
    however often they are sampled.

    Input ports:
        X_WE_desired: RigidTransform, desired torch pose.
        V_WE_desired: desired twist [w; v] (6,).
        A_WE_desired: desired spatial acceleration [alpha; a] (6,).
    Output ports:
        state_command: [q; qdot] (2n,) rad, rad/s (the desired state of Drake's controllers).
        position_command: q (n,) rad.   velocity_command: qdot (n,) rad/s.
        acceleration_command: qddot (n,) rad/s^2.
        torch_error: e1 = pose error [rotation vector rad; position m] (6,) at the last update.
    Discrete state: q_k, qdot_k, qddot_k (n,) each, e1_k (6,), t_k (1,).

    Args:
        arm: kinematics of the arm (its own plant; the controller never touches the simulated one).
        config: gains and period.
        q_initial: initial joint angles (n,) rad.
    """

    def __init__(self, arm: Arm, config: ControllerConfig, q_initial: np.ndarray) -> None:
        super().__init__()
        self.arm, self.config = arm, config
        n = self.n = arm.n
        self._X = self.DeclareAbstractInputPort("X_WE_desired", AbstractValue.Make(RigidTransform()))
        self._V = self.DeclareVectorInputPort("V_WE_desired", 6)
        self._A = self.DeclareVectorInputPort("A_WE_desired", 6)
        self._x = self.DeclareDiscreteState(np.r_[np.asarray(q_initial, float), np.zeros(2 * n + 6 + 1)])
        # a plant context to run the kinematics on: workspace in the Context's cache, never stale
        # because every use sets the state it reads
        self._plant_context = self.DeclareCacheEntry(
            "plant_context", ValueProducer(allocate=AbstractValue.Make(arm.plant.CreateDefaultContext()).Clone,
                                           calc=lambda context, value: None), {self.nothing_ticket()})
        self.DeclareInitializationDiscreteUpdateEvent(self.Update)    # commands valid from t = 0
        self.DeclarePeriodicDiscreteUpdateEvent(config.period, 0.0, self.Update)
        self.DeclareVectorOutputPort("state_command", 2 * n, self.CalcStateCommand,
                                     prerequisites_of_calc={self.xd_ticket(), self.time_ticket()})
        self.DeclareVectorOutputPort("position_command", n, lambda c, o: o.SetFromVector(self._now(c)[0]),
                                     prerequisites_of_calc={self.xd_ticket(), self.time_ticket()})
        self.DeclareVectorOutputPort("velocity_command", n, lambda c, o: o.SetFromVector(self._now(c)[1]),
                                     prerequisites_of_calc={self.xd_ticket(), self.time_ticket()})
        self.DeclareVectorOutputPort("acceleration_command", n, lambda c, o: o.SetFromVector(self._now(c)[2]),
                                     prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("torch_error", 6,
                                     lambda c, o: o.SetFromVector(self._state(c)[3 * n:3 * n + 6]),
                                     prerequisites_of_calc={self.xd_ticket()})

    def _state(self, context) -> np.ndarray:
        return context.get_discrete_state(self._x).get_value()

    def _now(self, context) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q, qdot, qddot) at the context's time, integrated from the last update."""
        n, x = self.n, self._state(context)
        q, qd, qdd, tk = x[:n], x[n:2 * n], x[2 * n:3 * n], x[-1]
        tau = max(context.get_time() - tk, 0.0)
        return q + tau * qd + 0.5 * tau * tau * qdd, qd + tau * qdd, qdd

    def Update(self, context, discrete_state) -> None:
        arm, c = self.arm, self.config
        q, _, _ = self._now(context)
        ctx = self._plant_context.Eval(context)
        arm.set_state(ctx, q)
        e1 = pose_error(self._X.Eval(context), arm.pose(ctx))
        J = arm.jacobian(ctx)
        Jp = damped_pinv(J, c.singular_threshold, c.max_damping)

        def jdot_qdot(qd: np.ndarray) -> np.ndarray:
            arm.set_state(ctx, q, qd)
            return arm.bias(ctx)

        qd, qdd = clik_rates(J, jdot_qdot, e1, self._V.Eval(context), self._A.Eval(context), c.kp, c.kv, Jp)
        discrete_state.get_mutable_vector(self._x).SetFromVector(np.r_[q, qd, qdd, e1, context.get_time()])

    def CalcStateCommand(self, context, output: BasicVector) -> None:
        q, qd, _ = self._now(context)
        output.SetFromVector(np.r_[q, qd])

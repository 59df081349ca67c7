"""Motor torques and power of the six drives as a Drake system (over RobotDynamics)."""
from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from weld_robot.dynamics import RobotDynamics


class DriveTorques(LeafSystem):
    """What the motors deliver for the rigid motion: links, parallelogram links, rotors, damping.

    Input ports:
        state: [q; qdot] (12,).   acceleration: qddot (6,).
    Output ports:
        motor_torque (6,) N m (motor side).   motor_power (6,) W.
    """

    def __init__(self, dyn: RobotDynamics) -> None:
        super().__init__()
        self.dyn = dyn
        self._x = self.DeclareVectorInputPort("state", 12)
        self._a = self.DeclareVectorInputPort("acceleration", 6)
        self.DeclareVectorOutputPort("motor_torque", 6, lambda c, o: o.SetFromVector(self._eval(c).motor))
        self.DeclareVectorOutputPort("motor_power", 6, lambda c, o: o.SetFromVector(self._eval(c).power))
        self._memo = (None, None)

    def _eval(self, context):
        x, a = self._x.Eval(context), self._a.Eval(context)
        key = x.tobytes() + a.tobytes()
        if self._memo[0] != key:
            self._memo = (key, self.dyn.drive_torques(x[:6], x[6:], a))
        return self._memo[1]

"""Motor torques and power of the drives as a Drake system (over RobotDynamics)."""
from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer

from weld_robot.robot.dynamics import RobotDynamics


class DriveTorques(LeafSystem):
    """What the motors deliver for the rigid motion: links, passive links, rotors, damping.

    Input ports: q (n,) rad, v (n,) rad/s, a (n,) rad/s^2.
    Output ports: motor_torque (n,) N m (motor side), motor_power (n,) W.

    The torques are a declared cache entry of the inputs; a plant context for the inverse
    dynamics lives inside that entry's value.
    """

    def __init__(self, dyn: RobotDynamics) -> None:
        super().__init__()
        self.dyn = dyn
        n = dyn.n
        self._q, self._v, self._a = (self.DeclareVectorInputPort(name, n) for name in ("q", "v", "a"))
        self._torques = self.DeclareCacheEntry(
            "drive_torques", ValueProducer(allocate=AbstractValue.Make(None).Clone, calc=self.CalcTorques),
            {self.input_port_ticket(p.get_index()) for p in (self._q, self._v, self._a)})
        ticket = {self._torques.ticket()}
        self.DeclareVectorOutputPort("motor_torque", n, lambda c, o: o.SetFromVector(self._torques.Eval(c).motor),
                                     prerequisites_of_calc=ticket)
        self.DeclareVectorOutputPort("motor_power", n, lambda c, o: o.SetFromVector(self._torques.Eval(c).power),
                                     prerequisites_of_calc=ticket)

    def CalcTorques(self, context, value) -> None:
        value.set_value(self.dyn.drive_torques(self._q.Eval(context), self._v.Eval(context),
                                               self._a.Eval(context)))

"""Path-projected robot and structure: the candidate diagram's fast systems over PathTables."""
from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from weld_robot.path_tables import PathTables


class PathProjectedRobot(LeafSystem):
    """The rigid robot moving along the tabulated path: joint motion and drive quantities from
    (s, sdot, sddot) through :meth:`PathTables.rigid_signals` (exact path-projected dynamics, Eq 15).

    Input ports:
        s: [s, sdot, sddot] (3,) m, m/s, m/s^2.
    Output ports:
        state: [q; qdot] (12,) rad, rad/s.   acceleration: qddot (6,) rad/s^2.
        motor_torque: motor-side torques (6,) N m.   motor_power: tau_m * omega_m (6,) W.
        signals: [q; qdot; qddot; motor_torque; motor_power] (30,), for one logger.
    """

    def __init__(self, tables: PathTables) -> None:
        super().__init__()
        self.tables = tables
        self._s = self.DeclareVectorInputPort("s", 3)
        for name, part in (("state", slice(0, 12)), ("acceleration", slice(12, 18)),
                           ("motor_torque", slice(18, 24)), ("motor_power", slice(24, 30)),
                           ("signals", slice(0, 30))):
            self.DeclareVectorOutputPort(name, part.stop - part.start, self._calc(part))
        self._memo = (None, None)

    def _eval(self, context) -> np.ndarray:
        s = self._s.Eval(context)
        key = s.tobytes()
        if self._memo[0] != key:
            self._memo = (key, self.tables.rigid_signals(*s))
        return self._memo[1]

    def _calc(self, part: slice):
        def calc(context, output: BasicVector) -> None:
            output.SetFromVector(self._eval(context)[part])
        return calc


class ReducedFlexibleStructure(LeafSystem):
    """The KED structure on the tabulated Ritz basis, stepped by its exact first-order-hold
    discretisation every ``tables.flex.step`` s (from t = step; at initialisation the structure
    rests in static equilibrium at the path's start).

    Input ports:
        s: [s, sdot, sddot] (3,).
    Output ports:
        torch_elastic_displacement: [dx, dy, dz (m); rx, ry, rz (rad)] (6,).
        torch_vibration: its motion-induced part, minus the static gravity deflection (6,).
        elastic_coordinates: the motion-induced Ritz coordinates y (r,); U = basis @ y.
    Discrete state: [z (2r); load at the last update (r); torch (6); vibration (6)].
    """

    def __init__(self, tables: PathTables) -> None:
        super().__init__()
        self.tables = tables
        self._r = r = tables.flex.f_g.shape[1]
        self._n = 2 * r
        self._s = self.DeclareVectorInputPort("s", 3)
        self._x = self.DeclareDiscreteState(3 * r + 12)
        self.DeclareInitializationDiscreteUpdateEvent(self.Initialize)
        h = tables.flex.step
        self.DeclarePeriodicDiscreteUpdateEvent(h, h, self.Update)
        self.DeclareVectorOutputPort("torch_elastic_displacement", 6, self.CalcTorch,
                                     prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("torch_vibration", 6, self.CalcVibration,
                                     prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("elastic_coordinates", r, self.CalcCoordinates,
                                     prerequisites_of_calc={self.xd_ticket()})

    def Initialize(self, context, discrete_state) -> None:
        s = self._s.Eval(context)
        z = self.tables.initial_flex_state()
        torch = self.tables.torch(z, s[0])
        discrete_state.get_mutable_vector(self._x).SetFromVector(np.concatenate(
            [z, self.tables.flex_load(*s), torch, torch - self.tables.static_torch(s[0])[0]]))

    def Update(self, context, discrete_state) -> None:
        x = context.get_discrete_state(self._x).get_value()
        n, r = self._n, self._r
        s1 = self._s.Eval(context)
        z, f1, torch, vib = self.tables.flex_update(x[:n], x[n:n + r], *s1)
        discrete_state.get_mutable_vector(self._x).SetFromVector(np.concatenate([z, f1, torch, vib]))

    def CalcTorch(self, context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._x).get_value()[-12:-6])

    def CalcCoordinates(self, context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._x).get_value()[:self._r])

    def CalcVibration(self, context, output: BasicVector) -> None:
        output.SetFromVector(context.get_discrete_state(self._x).get_value()[-6:])

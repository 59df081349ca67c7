"""A recorder of whole blocks: what the fast candidate diagram logs its batches with."""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem


class Records:
    """Recorded (t, u) pairs, never changed in place: adding one makes a new Records, and a copy
    of the context shares them (Drake copies abstract state on every update)."""
    __slots__ = ("items",)

    def __init__(self, items: tuple = ()) -> None:
        self.items = items

    def added(self, entry: tuple) -> "Records":
        return Records(self.items + (entry,))

    def __deepcopy__(self, memo) -> "Records":
        return self


class BlockRecorder(LeafSystem):
    """Records its input every ``period`` s (from t = 0) into its abstract state, as Drake's
    VectorLogSink does, without allocating a log of a thousand samples of the input's size up
    front (which for the fast diagram's blocks, thousands of values wide, cost more than the
    simulation).  The input is split into equal ``parts`` when read back.

    Input port u (size,).
    Abstract state: the :class:`Records` of (t, u) so far.
    """

    def __init__(self, size: int, period: float, parts: tuple[str, ...]) -> None:
        super().__init__()
        if size % len(parts):
            raise ValueError(f"a block of {size} values does not split into {len(parts)} equal parts")
        self.parts = parts
        self._u = self.DeclareVectorInputPort("u", size)
        self._log = self.DeclareAbstractState(AbstractValue.Make(Records()))
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self.Update)

    def Update(self, context, state) -> None:
        log = context.get_abstract_state(self._log).get_value()
        state.get_mutable_abstract_state(self._log).set_value(log.added((context.get_time(), self._u.Eval(context).copy())))

    def record(self, context) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The recorded times (m,) and each part's samples (m, size / parts), from this system's
        context (or the root context of a diagram holding it)."""
        log = self.GetMyContextFromRoot(context).get_abstract_state(self._log).get_value().items
        t = np.array([x[0] for x in log])
        data = np.array([x[1] for x in log]).reshape(len(log), len(self.parts), -1)
        return t, {name: data[:, k] for k, name in enumerate(self.parts)}

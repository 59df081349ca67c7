"""The timing of a batch of candidates as a Drake system."""
from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPort, ValueProducer

from weld_robot.trajectory.profiles import LawBatch, PiecewiseProfile


class PathTiming(LeafSystem):
    """The path state of N timing laws at the context's time, each law held at its end values
    after its duration (:class:`weld_robot.trajectory.profiles.LawBatch`: each law's own exact
    polynomial, so what a candidate sees does not depend on the batch it runs in).

    Output ports (N,) each: s (m), sdot (m/s), sddot (m/s^2).  The three come from one declared
    cache entry of the time.
    """

    def __init__(self, laws: list[PiecewiseProfile]) -> None:
        super().__init__()
        self.batch = LawBatch(laws)
        n = len(laws)
        self._state = self.DeclareCacheEntry(
            "path_state", ValueProducer(allocate=AbstractValue.Make(None).Clone,
                                        calc=lambda c, v: v.set_value(self.batch.evaluate(c.get_time()))),
            {self.time_ticket()})
        for k, name in enumerate(("s", "sdot", "sddot")):
            self.DeclareVectorOutputPort(name, n, self._output(k), prerequisites_of_calc={self._state.ticket()})

    def _output(self, k: int):
        def calc(context, output) -> None:
            output.SetFromVector(self._state.Eval(context)[k])
        return calc


def add_path_timing(builder: DiagramBuilder, laws: list[PiecewiseProfile], t_end: float | None = None
                    ) -> dict[str, OutputPort]:
    """Add the laws' :class:`PathTiming` (named ``path_timing``); its ports ``s``, ``sdot``, ``sddot``."""
    timing = builder.AddNamedSystem("path_timing", PathTiming(laws))
    return {name: timing.GetOutputPort(name) for name in ("s", "sdot", "sddot")}

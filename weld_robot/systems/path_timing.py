"""The timing of a batch of candidates as a Drake system."""
from __future__ import annotations

import numpy as np
from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPort
from pydrake.systems.primitives import Demultiplexer

from weld_robot.trajectory.profiles import LawBatch, PiecewiseProfile

#: the parts of ``path_state``, in order, each (N,)
PATH_PARTS = ("s", "sdot", "sddot")


class PathTiming(LeafSystem):
    """The path state of N timing laws at the context's time, each law held at its end values
    after its duration (:class:`weld_robot.trajectory.profiles.LawBatch`: each law's own exact
    polynomial, so what a candidate sees does not depend on the batch it runs in).

    Output port path_state (3N,): [s (N) m; sdot (N) m/s; sddot (N) m/s^2], computed from the
    time alone (one port, so that a consumer of the three reads them in one evaluation).
    """

    def __init__(self, laws: list[PiecewiseProfile]) -> None:
        super().__init__()
        self.batch = LawBatch(laws)
        self.count = len(laws)
        self.DeclareVectorOutputPort("path_state", 3 * self.count, self.CalcPathState,
                                     prerequisites_of_calc={self.time_ticket()})

    def CalcPathState(self, context, output) -> None:
        output.SetFromVector(np.concatenate(self.batch.evaluate(context.get_time())))


def add_path_timing(builder: DiagramBuilder, laws: list[PiecewiseProfile]) -> dict[str, OutputPort]:
    """Add the laws' :class:`PathTiming` (named ``path_timing``) and a Demultiplexer of its
    path_state (``path_state_parts``); returns the ports ``path_state``, ``s``, ``sdot``, ``sddot``."""
    timing = builder.AddNamedSystem("path_timing", PathTiming(laws))
    parts = builder.AddNamedSystem("path_state_parts", Demultiplexer([len(laws)] * 3))
    builder.Connect(timing.get_output_port(), parts.get_input_port())
    return {"path_state": timing.get_output_port()} | {name: parts.get_output_port(k)
                                                         for k, name in enumerate(PATH_PARTS)}

"""The timing of a batch of candidates as a Drake system."""
from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPort
from pydrake.systems.primitives import Demultiplexer

from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.profile import PiecewiseProfile

#: the parts of ``path_state``, in order, each (N,)
PATH_PARTS = ("s", "sdot", "sddot")


class PathTiming(LeafSystem):
    """The path state of N timing laws at the context's time, each law held at its end values
    after its duration (:class:`weld_robot.trajectory.batch.LawBatch`: each law's own exact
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


#: the parts of ``path_samples``, in order, each (N S,) candidate by candidate
SAMPLED_PARTS = ("t",) + PATH_PARTS


class SampledPathTiming(LeafSystem):
    """The path state of N timing laws at S instants of the last step, for systems stepped every
    ``step`` s that report what happened within the step, and the laws themselves for systems
    that integrate over them exactly.

    Output ports:
        path_samples (4 N S,): [t (s); s (m); sdot (m/s); sddot (m/s^2)], each (N S,) candidate
            by candidate, at t_j = t - step + (j + 1) step / S, j = 0 ... S - 1 (the last at the
            context's time; before 0 the laws are at rest at their start).
        laws: the :class:`LawBatch` (abstract; constant).
    """

    def __init__(self, laws: list[PiecewiseProfile], step: float, samples: int = 1) -> None:
        super().__init__()
        if not step > 0 or samples < 1:
            raise ValueError(f"step = {step} s must be > 0 and samples = {samples} >= 1")
        self.batch = LawBatch(laws)
        self.count, self.step, self.samples = len(laws), float(step), int(samples)
        self._offsets = self.step * (np.arange(1, samples + 1) / samples - 1.0)      # (S,) <= 0
        self.DeclareVectorOutputPort("path_samples", 4 * self.count * samples, self.CalcPathSamples,
                                     prerequisites_of_calc={self.time_ticket()})
        self.DeclareAbstractOutputPort("laws", lambda: AbstractValue.Make(self.batch), self.CalcLaws,
                                       prerequisites_of_calc={self.nothing_ticket()})

    def sample_times(self, t: float) -> np.ndarray:
        """The S sample instants (N, S) of the step ending at t."""
        return np.broadcast_to(t + self._offsets, (self.count, self.samples))

    def CalcPathSamples(self, context, output) -> None:
        times = self.sample_times(context.get_time())
        s, sd, sdd = self.batch.evaluate_many(times)
        output.SetFromVector(np.concatenate([times.ravel(), s.ravel(), sd.ravel(), sdd.ravel()]))

    def CalcLaws(self, context, value) -> None:
        value.set_value(self.batch)


def add_sampled_path_timing(builder: DiagramBuilder, laws: list[PiecewiseProfile], step: float,
                            samples: int, split: bool = True) -> dict[str, OutputPort]:
    """Add the laws' :class:`SampledPathTiming` (named ``path_timing``) and (``split``) a
    Demultiplexer of its path_samples (``path_samples_parts``); returns the ports
    ``path_samples``, ``laws`` and, split, ``t``, ``s``, ``sdot``, ``sddot``."""
    timing = builder.AddNamedSystem("path_timing", SampledPathTiming(laws, step, samples))
    out = {"path_samples": timing.GetOutputPort("path_samples"), "laws": timing.GetOutputPort("laws")}
    if split:
        size = len(laws) * samples
        parts = builder.AddNamedSystem("path_samples_parts", Demultiplexer([size] * 4))
        builder.Connect(timing.GetOutputPort("path_samples"), parts.get_input_port())
        out |= {name: parts.get_output_port(k) for k, name in enumerate(SAMPLED_PARTS)}
    return out

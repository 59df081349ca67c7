"""The timing of a batch of candidates as Drake systems: one TrajectorySource per candidate,
gathered into three ports of N values each."""
from __future__ import annotations

from pydrake.systems.framework import DiagramBuilder, OutputPort
from pydrake.systems.primitives import Demultiplexer, Multiplexer, TrajectorySource

from weld_robot.trajectory.profiles import PiecewiseProfile, batch_trajectory


def add_path_timing(builder: DiagramBuilder, laws: list[PiecewiseProfile], t_end: float
                    ) -> dict[str, OutputPort]:
    """Add the laws' path state as three ports of N values each, each law held after it ends.

    Subsystems: ``path_timing_<k>`` (Drake's TrajectorySource of law k's exact polynomial, output
    [s; sdot; sddot]), ``path_state_<k>`` (its Demultiplexer), and ``s``, ``sdot``, ``sddot``
    (Multiplexers over the candidates).  Each candidate has its own trajectory, so what it sees
    does not depend on the batch it runs in.  Returns the ports ``s`` (m), ``sdot`` (m/s),
    ``sddot`` (m/s^2).
    """
    n = len(laws)
    mux = {name: builder.AddNamedSystem(name, Multiplexer(n)) for name in ("s", "sdot", "sddot")}
    for k, law in enumerate(laws):
        src = builder.AddNamedSystem(f"path_timing_{k}", TrajectorySource(
            batch_trajectory([law], t_end), output_derivative_order=2, zero_derivatives_beyond_limits=True))
        demux = builder.AddNamedSystem(f"path_state_{k}", Demultiplexer(3))
        builder.Connect(src.get_output_port(), demux.get_input_port())
        for i, name in enumerate(("s", "sdot", "sddot")):
            builder.Connect(demux.get_output_port(i), mux[name].get_input_port(k))
    return {name: m.get_output_port() for name, m in mux.items()}

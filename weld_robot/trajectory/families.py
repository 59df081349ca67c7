"""The families of timing laws, by name, for the experiments and the optimiser.

Plain laws need only the path length: ``double_s`` (v, a, j), ``trapezoid`` (v, a) and
``quintic`` (a duration; by default that of the dual-S with the same limits).  The laws that know
the structure need its modes along the path (:class:`ModesAlongPath`, from the path tables):

* ``synced_double_s``: jerk phases of whole periods of the local first mode
  (:class:`weld_robot.trajectory.synced.SyncedDoubleS`);
* ``synced2_double_s``: the same, averaged over one period of the second mode at mid-path (zeros
  at both modes' frequencies; :class:`weld_robot.trajectory.profiles.Averaged`);
* ``zv_double_s`` / ``zvd_double_s``: the dual-S convolved with a ZV / ZVD input shaper tuned to
  the first mode at mid-path (its frequency and damping ratio).
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.trajectory.profiles import (Averaged, DoubleS, PiecewiseProfile, Quintic, Shaped, Trapezoid,
                                            zv_shaper)
from weld_robot.trajectory.synced import SyncedDoubleS

LAWS = ("double_s", "synced_double_s", "synced2_double_s", "zv_double_s", "zvd_double_s", "quintic", "trapezoid")
STRUCTURE_AWARE = ("synced_double_s", "synced2_double_s", "zv_double_s", "zvd_double_s")


@dc.dataclass(frozen=True)
class ModesAlongPath:
    """The structure's first two natural frequencies along the path and the first mode's
    damping ratio at mid-path (what the structure-aware laws are tuned to)."""
    s: np.ndarray            # (k,) m
    f1: np.ndarray           # (k,) Hz
    f2: np.ndarray           # (k,) Hz
    zeta1: float             # first mode's damping ratio at mid-path

    def first(self, s: float) -> float:
        return float(np.interp(s, self.s, self.f1))

    def mid(self) -> tuple[float, float]:
        """(f1, f2) Hz at mid-path."""
        m = 0.5 * (self.s[0] + self.s[-1])
        return float(np.interp(m, self.s, self.f1)), float(np.interp(m, self.s, self.f2))


def make_law(name: str, length: float, v_max: float | None = None, a_max: float | None = None,
             j_max: float | None = None, duration: float | None = None,
             modes: ModesAlongPath | None = None) -> PiecewiseProfile:
    """The law ``name`` over [0, length] m (see the module docstring); ``modes`` is needed by
    the structure-aware laws."""
    if name not in LAWS:
        raise ValueError(f"law {name!r} does not exist; choose one of {', '.join(LAWS)}")
    if name == "trapezoid":
        return Trapezoid(0.0, length, v_max, a_max)
    if name == "quintic":
        return Quintic(0.0, length, DoubleS(0.0, length, v_max, a_max, j_max).duration
                       if duration is None else duration)
    if name == "double_s":
        return DoubleS(0.0, length, v_max, a_max, j_max)
    if modes is None:
        raise ValueError(f"law {name!r} is tuned to the structure's modes: give modes (the path tables')")
    if name in ("synced_double_s", "synced2_double_s"):
        law = SyncedDoubleS(0.0, length, v_max, a_max, j_max, frequency=modes.first)
        return law if name == "synced_double_s" else Averaged(law, 1.0 / modes.mid()[1])
    f1 = modes.mid()[0]
    return Shaped(DoubleS(0.0, length, v_max, a_max, j_max), *zv_shaper(f1, modes.zeta1, derivative=name == "zvd_double_s"))

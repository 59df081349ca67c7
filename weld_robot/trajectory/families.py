"""The families of timing laws, by name: one registry (:data:`FAMILIES`) that the experiments, the
optimiser and the reports all read.

Plain laws need only the path length: ``double_s`` (v, a, j), ``trapezoid`` (v, a) and
``quintic`` (a duration; by default that of the dual-S with the same limits).  The laws that know
the structure need its modes along the path (:class:`ModesAlongPath`, from the path tables):

* ``synced_double_s``: jerk phases of whole periods of the local first mode
  (:class:`weld_robot.trajectory.synced.SyncedDoubleS`);
* ``synced2_double_s``: the same, averaged over one period of the second mode at mid-path (zeros
  at both modes' frequencies; :class:`weld_robot.trajectory.shapers.Averaged`);
* ``zv_double_s`` / ``zvd_double_s``: the dual-S convolved with a ZV / ZVD input shaper tuned to
  the first mode at mid-path (its frequency and damping ratio);
* ``robust_double_s``: each ramp the fastest one under the limits that leaves the local first mode
  at rest and keeps its ringing within 0.5 % of a velocity step's over +-10 % of its frequency
  (:class:`weld_robot.trajectory.robust.RobustSyncedDoubleS`; a few linear programmes to build
  each law).

A family's optimisation variables are either the three limits along the seam
``(v_max m/s, a_max m/s^2, j_max m/s^3)`` (``LIMITS``) or one duration ``(T s,)`` (``DURATION``).
"""
from __future__ import annotations

import dataclasses as dc
from typing import Callable

import numpy as np

from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.polynomial import Quintic, Trapezoid
from weld_robot.trajectory.profile import PiecewiseProfile
from weld_robot.trajectory.shapers import Averaged, Shaped, zv_shaper
from weld_robot.trajectory.robust import RobustSyncedDoubleS
from weld_robot.trajectory.synced import SyncedDoubleS

LIMITS = ("v_max", "a_max", "j_max")          # m/s, m/s^2, m/s^3 along the seam
DURATION = ("duration",)                      # s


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


def _needs(modes: ModesAlongPath | None, name: str) -> ModesAlongPath:
    if modes is None:
        raise ValueError(f"law {name!r} is tuned to the structure's modes: give modes (the path tables')")
    return modes


def _double_s(L, v, a, j, T, modes):
    return DoubleS(0.0, L, v, a, j)


def _trapezoid(L, v, a, j, T, modes):
    return Trapezoid(0.0, L, v, a)


def _quintic(L, v, a, j, T, modes):
    return Quintic(0.0, L, DoubleS(0.0, L, v, a, j).duration if T is None else T)


def _synced(L, v, a, j, T, modes):
    return SyncedDoubleS(0.0, L, v, a, j, frequency=_needs(modes, "synced_double_s").first)


def _synced2(L, v, a, j, T, modes):
    modes = _needs(modes, "synced2_double_s")
    return Averaged(SyncedDoubleS(0.0, L, v, a, j, frequency=modes.first), 1.0 / modes.mid()[1])


def _robust(L, v, a, j, T, modes):
    return RobustSyncedDoubleS(0.0, L, v, a, j, frequency=_needs(modes, "robust_double_s").first)


def _shaped(derivative: bool):
    name = "zvd_double_s" if derivative else "zv_double_s"

    def build(L, v, a, j, T, modes):
        modes = _needs(modes, name)
        return Shaped(DoubleS(0.0, L, v, a, j), *zv_shaper(modes.mid()[0], modes.zeta1, derivative=derivative))
    return build


@dc.dataclass(frozen=True)
class LawFamily:
    """A family of timing laws: its name (what ``--law`` takes), its title in reports, its
    optimisation variables, whether it is tuned to the structure, whether the optimiser offers
    it, and how a law of it is built."""
    name: str
    title: str
    variables: tuple[str, ...]
    structure_aware: bool
    optimisable: bool
    build: Callable[..., PiecewiseProfile]

    def law(self, length: float, v_max: float | None = None, a_max: float | None = None,
            j_max: float | None = None, duration: float | None = None,
            modes: ModesAlongPath | None = None) -> PiecewiseProfile:
        """The law over [0, length] m with these limits (or duration)."""
        return self.build(length, v_max, a_max, j_max, duration, modes)

    def at(self, x, length: float, modes: ModesAlongPath | None = None) -> PiecewiseProfile:
        """The law at the optimisation variables x (``variables``)."""
        x = [float(v) for v in np.atleast_1d(x)]
        if len(x) != len(self.variables):
            raise ValueError(f"law {self.name!r} takes {len(self.variables)} variables "
                             f"({', '.join(self.variables)}), got {len(x)}")
        if self.variables == DURATION:
            return self.build(length, None, None, None, x[0], modes)
        v, a, j = (x + [None] * 3)[:3]
        return self.build(length, v, a, j, None, modes)


FAMILIES: dict[str, LawFamily] = {f.name: f for f in (
    LawFamily("double_s", "dual-S", LIMITS, False, True, _double_s),
    LawFamily("synced_double_s", "synchronised dual-S", LIMITS, True, True, _synced),
    LawFamily("synced2_double_s", "synchronised dual-S averaged over f2", LIMITS, True, True, _synced2),
    LawFamily("zv_double_s", "ZV-shaped dual-S", LIMITS, True, True, _shaped(False)),
    LawFamily("zvd_double_s", "ZVD-shaped dual-S", LIMITS, True, True, _shaped(True)),
    LawFamily("robust_double_s", "robust synchronised dual-S", LIMITS, True, True, _robust),
    LawFamily("quintic", "quintic", DURATION, False, True, _quintic),
    LawFamily("trapezoid", "trapezoid", LIMITS[:2], False, False, _trapezoid),
)}
LAWS = tuple(FAMILIES)
STRUCTURE_AWARE = tuple(n for n, f in FAMILIES.items() if f.structure_aware)
OPTIMISABLE = tuple(n for n, f in FAMILIES.items() if f.optimisable)


def family(name: str) -> LawFamily:
    """The family ``name``; ValueError naming the valid ones."""
    if name not in FAMILIES:
        raise ValueError(f"law {name!r} does not exist; choose one of {', '.join(FAMILIES)}")
    return FAMILIES[name]


def make_law(name: str, length: float, v_max: float | None = None, a_max: float | None = None,
             j_max: float | None = None, duration: float | None = None,
             modes: ModesAlongPath | None = None) -> PiecewiseProfile:
    """The law ``name`` over [0, length] m (see the module docstring); ``modes`` is needed by
    the structure-aware laws."""
    return family(name).law(length, v_max, a_max, j_max, duration, modes)

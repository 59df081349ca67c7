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

The laws that know the arm's limits along the path need them as plain arrays
(:class:`weld_robot.trajectory.path_limits.PathLimits`, from the path tables and Eq 58):

* ``jerk_limited``: the rest-to-rest law of least duration under Eq 58 at every s and
  |d3s/dt3| <= j_max (:class:`weld_robot.trajectory.jerk_limited.JerkLimitedOptimum`; a sequence
  of convex programmes, cached per j_max);
* ``robust_jerk_limited``: the same law given a little more time and re-timed (linear programmes,
  cached per j_max) so that the structure's modes along the path (``ModesAlongPath.response``;
  without it a single mode at f1) ring least through the weld and after the stop over +-10 % of
  their frequencies, at one speed through the weld
  (:class:`weld_robot.trajectory.robust_jerk_limited.RobustJerkLimited`).

A family's optimisation variables are the three limits along the seam
``(v_max m/s, a_max m/s^2, j_max m/s^3)`` (``LIMITS``), the jerk limit alone ``(j_max m/s^3,)``
(``JERK``: the path's own limits set the speed and acceleration) or one duration ``(T s,)``
(``DURATION``).
"""
from __future__ import annotations

import dataclasses as dc
from typing import Callable

import numpy as np

from weld_robot.trajectory.double_s import DoubleS
from weld_robot.trajectory.jerk_limited import optimum
from weld_robot.trajectory.path_limits import PathLimits
from weld_robot.trajectory.path_modes import PathModes, single_mode
from weld_robot.trajectory.polynomial import Quintic, Trapezoid
from weld_robot.trajectory.profile import PiecewiseProfile
from weld_robot.trajectory.shapers import Averaged, Shaped, zv_shaper
from weld_robot.trajectory.robust import RobustSyncedDoubleS
from weld_robot.trajectory.robust_jerk_limited import robust_optimum
from weld_robot.trajectory.synced import SyncedDoubleS

LIMITS = ("v_max", "a_max", "j_max")          # m/s, m/s^2, m/s^3 along the seam
DURATION = ("duration",)                      # s
JERK = ("j_max",)                             # m/s^3 along the seam
#: each variable's key in schemes.json and candidate.json (its unit in the name)
KEYS = {"v_max": "v_max_m_s", "a_max": "a_max_m_s2", "j_max": "j_max_m_s3", "duration": "duration_s"}


@dc.dataclass(frozen=True)
class ModesAlongPath:
    """The structure's first two natural frequencies along the path and the first mode's
    damping ratio at mid-path (what the structure-aware laws are tuned to); ``response``: its
    oscillatory modes' eigenvalues, forcing and torch maps along the path, for the laws that
    shape their ringing (None: a single mode of frequency f1 and damping zeta1 stands in)."""
    s: np.ndarray            # (k,) m
    f1: np.ndarray           # (k,) Hz
    f2: np.ndarray           # (k,) Hz
    zeta1: float             # first mode's damping ratio at mid-path
    response: PathModes | None = None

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


def _on_path(path: PathLimits, L: float, j: float | None, name: str) -> float:
    """j_max checked for a law timed under the path's limits (ValueError naming the bad value)."""
    if j is None:
        raise ValueError(f"law {name!r} needs j_max (m/s^3)")
    if not abs(path.length - L) <= 1e-9 * max(L, 1.0):
        raise ValueError(f"law {name!r}: the path's limits cover {path.length:.6g} m, the law {L:.6g} m")
    return j


def _jerk_limited(L, v, a, j, T, modes, path):
    return optimum(path, _on_path(path, L, j, "jerk_limited"))


def _robust_jerk_limited(L, v, a, j, T, modes, path):
    modes = _needs(modes, "robust_jerk_limited")
    response = modes.response if modes.response is not None else single_mode(modes.s, modes.f1, modes.zeta1)
    return robust_optimum(path, _on_path(path, L, j, "robust_jerk_limited"), response)


@dc.dataclass(frozen=True)
class LawFamily:
    """A family of timing laws: its name (what ``--law`` takes), its title in reports, its
    optimisation variables, whether it is tuned to the structure, whether the optimiser offers
    it, and how a law of it is built; ``needs_path``: the build also takes the arm's limits along
    the path (``path=``, a :class:`PathLimits`)."""
    name: str
    title: str
    variables: tuple[str, ...]
    structure_aware: bool
    optimisable: bool
    build: Callable[..., PiecewiseProfile]
    needs_path: bool = False

    def law(self, length: float, v_max: float | None = None, a_max: float | None = None,
            j_max: float | None = None, duration: float | None = None,
            modes: ModesAlongPath | None = None, path: PathLimits | None = None) -> PiecewiseProfile:
        """The law over [0, length] m with these limits (or duration); ``path`` for the families
        that need the arm's limits along it."""
        if not self.needs_path:
            return self.build(length, v_max, a_max, j_max, duration, modes)
        if path is None:
            raise ValueError(f"law {self.name!r} is timed under the arm's limits along the path: give path "
                             "(the plan's PathLimits)")
        return self.build(length, v_max, a_max, j_max, duration, modes, path=path)

    def at(self, x, length: float, modes: ModesAlongPath | None = None,
           path: PathLimits | None = None) -> PiecewiseProfile:
        """The law at the optimisation variables x (``variables``)."""
        x = [float(v) for v in np.atleast_1d(x)]
        if len(x) != len(self.variables):
            raise ValueError(f"law {self.name!r} takes {len(self.variables)} variables "
                             f"({', '.join(self.variables)}), got {len(x)}")
        named = dict(zip(self.variables, x))
        return self.law(length, named.get("v_max"), named.get("a_max"), named.get("j_max"), named.get("duration"),
                        modes, path)

    def named(self, x) -> dict[str, float]:
        """The variables x as schemes.json's keys (``KEYS``: the unit in the name)."""
        return {KEYS[v]: float(value) for v, value in zip(self.variables, np.atleast_1d(x))}

    def x_like(self, limits, duration: float) -> list[float]:
        """This family's variables for a point given as limits (v_max, a_max, j_max) and the
        duration of the dual-S at them (what a comparison at the same point evaluates)."""
        given = dict(zip(LIMITS, limits)) | {"duration": duration}
        return [float(given[v]) for v in self.variables]


FAMILIES: dict[str, LawFamily] = {f.name: f for f in (
    LawFamily("double_s", "dual-S", LIMITS, False, True, _double_s),
    LawFamily("synced_double_s", "synchronised dual-S", LIMITS, True, True, _synced),
    LawFamily("synced2_double_s", "synchronised dual-S averaged over f2", LIMITS, True, True, _synced2),
    LawFamily("zv_double_s", "ZV-shaped dual-S", LIMITS, True, True, _shaped(False)),
    LawFamily("zvd_double_s", "ZVD-shaped dual-S", LIMITS, True, True, _shaped(True)),
    LawFamily("robust_double_s", "robust synchronised dual-S", LIMITS, True, True, _robust),
    LawFamily("quintic", "quintic", DURATION, False, True, _quintic),
    LawFamily("trapezoid", "trapezoid", LIMITS[:2], False, False, _trapezoid),
    LawFamily("jerk_limited", "jerk-limited time-optimal", JERK, False, True, _jerk_limited, needs_path=True),
    LawFamily("robust_jerk_limited", "robust jerk-limited time-optimal", JERK, True, True,
              _robust_jerk_limited, needs_path=True),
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
             modes: ModesAlongPath | None = None, path: PathLimits | None = None) -> PiecewiseProfile:
    """The law ``name`` over [0, length] m (see the module docstring); ``modes`` is needed by
    the structure-aware laws, ``path`` by the laws timed under the arm's limits."""
    return family(name).law(length, v_max, a_max, j_max, duration, modes, path)

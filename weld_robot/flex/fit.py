"""Calibration of any flexible structure (generated or from a file) to measured modes.

A few physical parameters of a :class:`~weld_robot.flex.structure.Structure`, each within
physical bounds and fitted in log space, are chosen so that the model's natural frequencies meet
measured ones at one or more configurations; measured frequencies held out of the fit are
predicted.  No Drake systems: only :class:`~weld_robot.flex.model.FlexModel`'s matrices.

Parameters (by name, as a scenario's ``measurements.fit`` writes them)
---------------------------------------------------------------------
==========================================  ==========================================  ==============
``drive K``                                 servo and reducer stiffness of motor K        scale 0.2-5
                                            (from 1, as FlexModel.parts names them),
                                            together
``servo K`` / ``reducer K``                 the servo's or the reducer's alone            scale 0.2-5
``beam LINK``                               E and G of every beam of LINK together (its    scale 0.2-5
                                            section's EA, EI and GJ; its mass unchanged)
``bearing J[+J2...] translation``           radial and axial stiffness of the bearings of  1e5-1e9 N/m
                                            the joints named, one value for all of them
``bearing J[+J2...] tilt``                  their tilt stiffness                          1e4-1e8 N m/rad
==========================================  ==========================================  ==============

A scale multiplies the structure's own value (the one the calibration starts from); a bearing
stiffness is absolute (from a pin with clearance to a preloaded crossed-roller bearing).  Two
parameters may not act on the same component (``drive 2`` with ``reducer 2``, a joint in two
bearing groups of the same kind).

Method
------
* Every parameter enters K linearly (beams: E A, E I, G J; bearings: D^T k D; drives: the servo
  on the rotor, the reducer on the twist), and M not at all.  So at each measured configuration
  q the model is ``K(p) = K_0(q) + sum_j p_j dK_j(q)`` exactly, with dK_j from the assembly's
  parts (``FlexModel.parts``; bearings from copies of the structure with unit translation or tilt
  stiffness), and the frequencies' derivatives are exact: ``d(w_i^2)/dp_j = phi_i^T dK_j phi_i``
  (mass-normalised phi).
* Pairing, as a hammer test at the torch sees the modes (:func:`weld_robot.flex.modal.pair_modes`):
  a table of frequencies is paired in ascending order with the modes whose torch translation is
  at least 5 % of the largest.  When the measurement gives each mode's direction at the torch (a
  recording does), the pairing is the assignment (``scipy.optimize.linear_sum_assignment``) among
  those modes that minimises ``sum |ln(f_measured / f_model)| + (1 - MAC)``, MAC the squared cosine
  between the measured direction and the model's torch translation in the sensor's axes; a mode
  missing from the measurement then costs nothing.  Pairs are re-made at every evaluation.
* Residuals: ``f_model / f_measured - 1`` of the fitted frequencies.  ``scipy.optimize.least_squares``
  (trust-region reflective, bounds in log space, the exact Jacobian, tolerances 1e-12) from
  ``starts`` points: the default choice's own values (below) when it made the choice, the
  structure's values (clipped into the bounds), the centre of the log box, seeded uniform draws in
  it; the lowest cost wins.
* Result: the calibrated structure re-assembled through FlexModel at every configuration (not
  the linear form), paired again; per measured mode the measured, the calibrated (fitted or
  predicted) and the starting model's frequency, the relative errors, the model's modal damping
  ratio and the fitted parameters at a bound that this mode is sensitive to
  (``|d ln f / d ln p| >= SENSITIVE``).
* Default parameters (none named): forward selection, driven by the misfit, among the
  candidates (every drive, servo and reducer together; every link's beams; every joint's bearing
  translation and tilt within the bounds).  At each step, with r the fitted modes' log errors
  ln(f / f_measured) and S their log sensitivities d ln f / d ln p (half the strain-energy share
  of the parameter's component in the mode) at the current values, the parameter added is the one
  that, with the ones already chosen, leaves the least misfit |r + S dx| in the linearised,
  bounded least squares (``scipy.optimize.lsq_linear``, dx within the log bounds): a forward
  selection of the kind of orthogonal matching pursuit that also respects the bounds.  A column
  whose part off the chosen columns is shorter than ``MIN_PIVOT`` adds no independent information
  and is skipped.  The chosen ones are then refitted (nonlinear, from their current values) and
  the modes re-paired.  It goes on until every fitted frequency is met within
  ``FORWARD_TOLERANCE`` (0.2 %), the next parameter would cut the log misfit by less than
  ``MIN_GAIN``, or there are as many as the fitted modes less one.  A backward pass then drops,
  one at a time, the chosen parameter whose refit without it still meets every fitted frequency
  within ``FIT_TOLERANCE`` (0.5 %: what a tap test's identification resolves, 0.2-0.5 %) or leaves
  the log misfit within ``MIN_GAIN``: a greedy choice that later ones made redundant (one drive's
  stand-in before the drives that together explain the data), one that a mis-pairing at the
  starting structure suggested, or one that only fits the identification's noise.  At least one
  parameter is fitted.  The final fit starts from this selection's values first.
"""
from __future__ import annotations

import copy
import dataclasses as dc
from typing import Sequence

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import least_squares, linear_sum_assignment, lsq_linear
from threadpoolctl import threadpool_limits

from weld_robot.flex.modal import VISIBLE, pair_modes, torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.flex.structure import Bearing, Structure
from weld_robot.robot.dynamics import RobotDynamics

SCALE_BOUNDS = (0.2, 5.0)            # -, a drive's or a beam's stiffness relative to the structure's
TRANSLATION_BOUNDS = (1e5, 1e9)      # N/m: a pin with clearance to a preloaded crossed-roller bearing
TILT_BOUNDS = (1e4, 1e8)             # N m/rad
SENSITIVE = 0.01                     # |d ln f / d ln p| above which a mode is said to depend on p
MIN_PIVOT = 0.005                    # default choice: least log sensitivity a parameter adds
FORWARD_TOLERANCE = 0.002            # default choice: parameters are added until the fit is this close...
FIT_TOLERANCE = 0.005                # ... and dropped again while it stays this close
MIN_GAIN = 0.05                      # ... and a parameter must cut the log misfit by this much to stay
MAX_EVALUATIONS = 60                 # of each least-squares start (one that converges takes 10-25)
MIN_MODES = 12                       # model modes computed at a configuration (at least)
AT_BOUND = 1e-6                      # a log value within this fraction of its box of a bound sits at it
FORMS = ("'drive K', 'servo K', 'reducer K' (K the motor, from 1), 'beam LINK', "
         "'bearing JOINT[+JOINT...] translation' or 'bearing JOINT[+JOINT...] tilt'")


# ------------------------------------------------------------------------------------ parameters

@dc.dataclass(frozen=True)
class StructureParameter:
    """A fitted parameter of a structure (module docstring).

    ``kind``: drive | servo | reducer | beam | translation | tilt; ``of``: the motor (1-based, as
    text), the link, or the joints; ``nominal``: its value in the structure the fit starts from
    (1 for a scale; N/m or N m/rad for a bearing, the geometric mean when the joints differ);
    ``lower``, ``upper``: bounds in the same unit; ``unit``: "-" (scale), "N/m", "N m/rad".
    """
    name: str
    kind: str
    of: tuple[str, ...]
    nominal: float
    lower: float
    upper: float
    unit: str

    @property
    def components(self) -> set[tuple[str, str]]:
        """What it acts on: (servo | reducer | beam | translation | tilt, motor/link/joint)."""
        if self.kind == "drive":
            return {("servo", self.of[0]), ("reducer", self.of[0])}
        return {(self.kind, x) for x in self.of}


def parameter_syntax(name: str) -> tuple[str, tuple[str, ...]]:
    """(kind, of) of a parameter's name; ValueError naming the valid forms."""
    words = str(name).split()
    bad = ValueError(f"{name!r} is not a parameter; one of {FORMS} expected")
    if len(words) == 2 and words[0] in ("drive", "servo", "reducer"):
        if not (words[1].isdigit() and int(words[1]) >= 1):
            raise bad
        return words[0], (str(int(words[1])),)
    if len(words) == 2 and words[0] == "beam":
        return "beam", (words[1],)
    if len(words) == 3 and words[0] == "bearing" and words[2] in ("translation", "tilt"):
        joints = tuple(words[1].split("+"))
        if not all(joints) or len(set(joints)) != len(joints):
            raise bad
        return words[2], joints
    raise bad


def structure_parameter(name: str, structure: Structure) -> StructureParameter:
    """The parameter ``name`` of ``structure`` with its starting value and bounds; ValueError when
    it names a motor, link or joint the structure lacks, or a bearing whose value lies outside
    the physical bounds."""
    kind, of = parameter_syntax(name)
    if kind in ("drive", "servo", "reducer"):
        motors = sorted(j.drive.motor + 1 for j in structure.joints if j.drive is not None)
        if int(of[0]) not in motors:
            raise ValueError(f"{name!r}: the structure has no motor {of[0]} (its drives: motors "
                             f"{', '.join(map(str, motors)) or 'none'})")
        return StructureParameter(name, kind, of, 1.0, *SCALE_BOUNDS, "-")
    if kind == "beam":
        links = list(dict.fromkeys(b.link for b in structure.beams))
        if of[0] not in links:
            raise ValueError(f"{name!r}: the structure has no beam of link {of[0]!r} (links: {', '.join(links)})")
        return StructureParameter(name, kind, of, 1.0, *SCALE_BOUNDS, "-")
    joints = {j.name: j for j in structure.joints}
    missing = [x for x in of if x not in joints]
    if missing:
        raise ValueError(f"{name!r}: the structure has no joint {missing[0]!r} (joints: {', '.join(joints)})")
    field = "stiffness_translation" if kind == "translation" else "stiffness_tilt"
    lo, hi = TRANSLATION_BOUNDS if kind == "translation" else TILT_BOUNDS
    unit = "N/m" if kind == "translation" else "N m/rad"
    values = np.array([getattr(joints[x].bearing, field) for x in of])
    if not np.all((values >= lo) & (values <= hi)):
        k = int(np.argmax((values < lo) | (values > hi)))
        raise ValueError(f"{name!r}: joint {of[k]}'s bearing {field} = {values[k]:.4g} {unit} lies outside "
                         f"the physical bounds [{lo:.4g}, {hi:.4g}] {unit}")
    nominal = float(values[0]) if np.all(values == values[0]) else float(np.exp(np.log(values).mean()))
    return StructureParameter(name, kind, of, nominal, lo, hi, unit)


def candidate_parameters(structure: Structure) -> list[StructureParameter]:
    """The default candidates: every drive (servo and reducer together), every link's beams, and
    every joint's bearing translation and tilt whose value lies within the bounds."""
    names = [f"drive {j.drive.motor + 1}" for j in sorted((j for j in structure.joints if j.drive is not None),
                                                          key=lambda j: j.drive.motor)]
    names += [f"beam {link}" for link in dict.fromkeys(b.link for b in structure.beams)]
    names += [f"bearing {j.name} {kind}" for j in structure.joints for kind in ("translation", "tilt")]
    out = []
    for n in names:
        try:
            out.append(structure_parameter(n, structure))
        except ValueError:           # a bearing outside the physical bounds is not a candidate
            continue
    return out


def check_disjoint(parameters: Sequence[StructureParameter]) -> None:
    """ValueError when two parameters act on the same component."""
    seen: dict[tuple[str, str], str] = {}
    for p in parameters:
        for c in sorted(p.components):
            if c in seen:
                raise ValueError(f"{seen[c]!r} and {p.name!r} both set the {c[0]} of {c[1]}; each "
                                 "component in one parameter at most expected")
            seen[c] = p.name


def apply_parameters(structure: Structure, parameters: Sequence[StructureParameter],
                     values: Sequence[float]) -> tuple[Structure, dict[str, float]]:
    """A copy of ``structure`` with the parameters set to ``values`` (a scale multiplies the
    structure's value, a bearing stiffness replaces it), and the fields it set (dotted path into
    the structure file, e.g. ``joints[3].drive.servo_stiffness``, -> new value, SI)."""
    s = copy.deepcopy(structure)
    changed: dict[str, float] = {}
    for p, v in zip(parameters, values):
        v = float(v)
        if p.kind in ("drive", "servo", "reducer"):
            fields = {"drive": ("servo_stiffness", "reducer_stiffness"), "servo": ("servo_stiffness",),
                      "reducer": ("reducer_stiffness",)}[p.kind]
            for i, j in enumerate(s.joints):
                if j.drive is not None and j.drive.motor + 1 == int(p.of[0]):
                    for f in fields:
                        setattr(j.drive, f, getattr(j.drive, f) * v / p.nominal)
                        changed[f"joints[{i}].drive.{f}"] = getattr(j.drive, f)
        elif p.kind == "beam":
            for i, b in enumerate(s.beams):
                if b.link == p.of[0]:
                    for f in ("youngs_modulus", "shear_modulus"):
                        setattr(b, f, getattr(b, f) * v / p.nominal)
                        changed[f"beams[{i}].{f}"] = getattr(b, f)
        else:
            f = "stiffness_translation" if p.kind == "translation" else "stiffness_tilt"
            for i, j in enumerate(s.joints):
                if j.name in p.of:
                    j.bearing = dc.replace(j.bearing, **{f: v})
                    changed[f"joints[{i}].bearing.{f}"] = v
    return s, changed


def _unit_bearings(structure: Structure, kind: str) -> Structure:
    """A copy whose every bearing has unit ``kind`` stiffness (translation or tilt) and none of
    the other: its parts are each bearing's dK/dk."""
    s = copy.deepcopy(structure)
    for j in s.joints:
        t = 1.0 if kind == "translation" else 0.0
        j.bearing = Bearing(t, 1.0 - t, j.bearing.damping_translation, j.bearing.damping_rotation)
    return s


# ------------------------------------------------------------------------------------ measurements

@dc.dataclass(frozen=True, eq=False)
class MeasuredModes:
    """Modes measured at one configuration.

    ``label``: where they come from (``modes[0]``, ``recordings[1]``), mode k is ``label`` /
    ``k``; ``q`` (n,) rad; ``frequencies_hz`` (k,) Hz, increasing when there are no directions;
    ``fitted`` (k,) bool: in the fit, else only predicted; ``damping_ratios`` (k,) or None;
    ``directions`` (k, 3) unit vectors of each mode's acceleration at the torch in the sensor's
    axes, or None; ``sensor_rotation`` (3, 3): the sensor's axes in the world frame (columns).
    """
    label: str
    q: np.ndarray
    frequencies_hz: np.ndarray
    fitted: np.ndarray
    damping_ratios: np.ndarray | None = None
    directions: np.ndarray | None = None
    sensor_rotation: np.ndarray = dc.field(default_factory=lambda: np.eye(3))

    def __post_init__(self) -> None:
        f = np.asarray(self.frequencies_hz, float)
        object.__setattr__(self, "q", np.asarray(self.q, float))
        object.__setattr__(self, "frequencies_hz", f)
        object.__setattr__(self, "fitted", np.broadcast_to(np.asarray(self.fitted, bool), f.shape).copy())
        if self.directions is not None:
            d = np.asarray(self.directions, float).reshape(f.size, 3)
            object.__setattr__(self, "directions", d / np.linalg.norm(d, axis=1, keepdims=True))
        if not (f.ndim == 1 and f.size and np.all(f > 0)):
            raise ValueError(f"{self.label}: frequencies {f.tolist()} Hz; one or more, each > 0, expected")
        if self.directions is None and np.any(np.diff(f) <= 0):
            raise ValueError(f"{self.label}: frequencies {f.tolist()} Hz must increase (they are paired "
                             "in order with the modes the torch sees)")


def pair_measured(freqs: np.ndarray, participation: np.ndarray, shapes: np.ndarray,
                  m: MeasuredModes) -> tuple[list[int], np.ndarray | None]:
    """The model mode paired with each measured mode, and the MAC of each pair (None without
    directions).  ``freqs`` (k,) Hz, ``participation`` (k,), ``shapes`` (3, k): each mode's
    torch translation in the sensor's axes.  See the module docstring."""
    if m.directions is None:
        return pair_modes(freqs, participation, m.frequencies_hz), None
    seen = [int(i) for i in np.argsort(freqs) if participation[i] >= VISIBLE]
    if len(seen) < m.frequencies_hz.size:
        raise ValueError(f"only {len(seen)} of the modes are seen at the torch; {m.frequencies_hz.size} measured")
    u = shapes[:, seen]
    mac = (m.directions @ u) ** 2 / np.maximum((u * u).sum(axis=0), np.finfo(float).tiny)
    cost = np.abs(np.log(m.frequencies_hz[:, None] / np.maximum(freqs[seen][None, :], 1e-12))) + (1.0 - mac)
    rows, cols = linear_sum_assignment(cost)
    idx = [seen[c] for _, c in sorted(zip(rows, cols))]
    return idx, np.array([mac[r, c] for r, c in sorted(zip(rows, cols))])


# ------------------------------------------------------------------------------------ the linear form

@dc.dataclass(frozen=True, eq=False)
class _Pose:
    measured: MeasuredModes
    M: np.ndarray            # (N, N)
    K0: np.ndarray           # (N, N): K without the parameters' parts
    dK: np.ndarray           # (P, N, N): dK/dp_j
    shapes_map: np.ndarray   # (3, N): torch translation in the sensor's axes
    torch_map: np.ndarray    # (6, N)


def _parts(dyn: RobotDynamics, structure: Structure, parameters: Sequence[StructureParameter],
           q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(M, K0, dK (P, N, N), torch_map) at q: K = K0 + sum_j p_j dK_j for the parameters' values p."""
    model = FlexModel(dyn, structure)
    S = model.matrices(q)
    stiff, _ = model.parts(q)
    unit = {}
    for kind in ("translation", "tilt"):
        if any(p.kind == kind for p in parameters):
            unit[kind] = FlexModel(dyn, _unit_bearings(structure, kind)).parts(q)[0]
    values = {(j.name, k): getattr(j.bearing, f"stiffness_{k}")
              for j in structure.joints for k in ("translation", "tilt")}
    dK = np.zeros((len(parameters), model.N, model.N))
    K0 = S.K.copy()
    for n, p in enumerate(parameters):
        if p.kind in ("translation", "tilt"):
            for joint in p.of:
                part = unit[p.kind][f"bearing {joint}"]
                dK[n] += part
                K0 -= values[(joint, p.kind)] * part
        else:
            names = {"drive": [f"servo {p.of[0]}", f"reducer {p.of[0]}"], "servo": [f"servo {p.of[0]}"],
                     "reducer": [f"reducer {p.of[0]}"], "beam": [f"beam {p.of[0]}"]}[p.kind]
            for key in names:
                dK[n] += stiff[key] / p.nominal
            K0 -= p.nominal * dK[n]
    return S.M, K0, dK, S.torch_map


def _count(measured: Sequence[MeasuredModes], N: int) -> int:
    return int(min(N, max(MIN_MODES, 3 * max(m.frequencies_hz.size for m in measured))))


def _modes(pose: _Pose, K: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray, list[int], np.ndarray | None]:
    """(frequencies (count,) Hz, phi (N, count), the paired modes, MAC) of the stiffness K."""
    w2, phi = eigh(K, pose.M, subset_by_index=[0, count - 1])
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    idx, mac = pair_measured(f, torch_participation(phi, pose.torch_map), pose.shapes_map @ phi, pose.measured)
    return f, phi, idx, mac


def _log_sensitivity(dK: np.ndarray, p: np.ndarray, f: np.ndarray, phi: np.ndarray, idx: list[int]) -> np.ndarray:
    """d ln f_i / d ln p_j (k, P) of the paired modes: p_j phi^T dK_j phi / (2 w^2), for the
    parameters' dK (P, N, N) and values p (P,)."""
    ph = phi[:, idx]
    energy = np.einsum("pnk,nk->kp", dK @ ph, ph)                  # (k, P): d(w^2)/dp_j
    w2 = (2 * np.pi * f[idx]) ** 2
    return energy * p[None, :] / (2 * np.maximum(w2, np.finfo(float).tiny)[:, None])


# ------------------------------------------------------------------------------------ results

@dc.dataclass(frozen=True)
class ParameterFit:
    """A fitted parameter: starting value, fitted value and bounds (unit ``unit``), whether it
    sits at a bound, and the structure fields it sets (dotted path -> value, SI)."""
    name: str
    kind: str
    unit: str
    nominal: float
    value: float
    lower: float
    upper: float
    at_bound: bool
    fields: dict


@dc.dataclass(frozen=True)
class ModeFit:
    """One measured mode against the calibrated model.

    ``label``/``index``: the measurement and the mode in it; ``role``: fitted | predicted;
    ``measured_hz``; ``model_hz``: the calibrated model's paired mode (``model_mode``, 0-based
    among its modes); ``nominal_hz``: the starting model's; ``relative_error`` =
    model / measured - 1 (and ``nominal_relative_error``); damping ratios (measured, or None;
    the model's modal phi^T C phi / 2 w); ``mac`` (None without a direction); ``at_bound``: the
    fitted parameters at a bound this mode depends on.
    """
    label: str
    index: int
    role: str
    measured_hz: float
    model_hz: float
    nominal_hz: float
    relative_error: float
    nominal_relative_error: float
    model_mode: int
    measured_damping_ratio: float | None
    model_damping_ratio: float
    mac: float | None
    at_bound: tuple[str, ...]


@dc.dataclass(frozen=True, eq=False)
class StructureFit:
    """A calibration's result: the parameters, every measured mode, the calibrated structure, the
    log sensitivities ``d ln f / d ln p`` (fitted and predicted modes in ``modes`` order x
    parameters) at the solution, the least-squares cost (half the sum of squared relative
    errors of the fitted modes), the starts tried and how the parameters were chosen
    ("given", or "misfit": the forward selection of the module docstring)."""
    parameters: list[ParameterFit]
    modes: list[ModeFit]
    structure: Structure
    sensitivity: np.ndarray
    cost: float
    starts: int
    chosen_by: str

    @property
    def values(self) -> dict[str, float]:
        return {p.name: p.value for p in self.parameters}

    def role(self, role: str) -> list[ModeFit]:
        return [m for m in self.modes if m.role == role]


def _reassembled(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes], count: int
              ) -> list[tuple[np.ndarray, list[int], np.ndarray | None, np.ndarray]]:
    """Re-assembled through FlexModel at each configuration: (frequencies, paired modes, MAC,
    modal damping ratios) per measurement."""
    model = FlexModel(dyn, structure)
    out = []
    for m in measured:
        S = model.matrices(m.q)
        f, phi = eigh(S.K, S.M, subset_by_index=[0, count - 1])
        f = np.sqrt(np.clip(f, 0, None)) / (2 * np.pi)
        try:
            idx, mac = pair_measured(f, torch_participation(phi, S.torch_map),
                                     m.sensor_rotation.T @ S.torch_map[:3] @ phi, m)
        except ValueError as err:
            raise ValueError(f"{m.label}: {err}") from None
        zeta = np.array([phi[:, i] @ S.C @ phi[:, i] / (4 * np.pi * max(f[i], 1e-12)) for i in idx])
        out.append((f[idx], idx, mac, zeta))
    return out


# ------------------------------------------------------------------------------------ the fit

class _Problem:
    """The measured modes against the linear form of ``structure`` in ``parameters``: residuals,
    their exact Jacobian, and least-squares fits of any subset of the parameters with the rest
    held at given values."""

    def __init__(self, dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes],
                 parameters: Sequence[StructureParameter]) -> None:
        self.measured, self.parameters = list(measured), list(parameters)
        self.poses = []
        for m in self.measured:
            M, K0, dK, tm = _parts(dyn, structure, self.parameters, m.q)
            self.poses.append(_Pose(m, M, K0, dK, m.sensor_rotation.T @ tm[:3], tm))
        self.count = _count(self.measured, self.poses[0].M.shape[0])
        self.nominal = np.array([p.nominal for p in self.parameters])
        self.lo = np.log([p.lower for p in self.parameters])
        self.hi = np.log([p.upper for p in self.parameters])

    def evaluate(self, p: np.ndarray, free: Sequence[int] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Relative errors f / f_measured - 1 of the fitted modes (n_fit,) at parameter values p
        (P,), and their derivatives by ln p of the parameters ``free`` (n_fit, len(free); default
        all).  ValueError naming the measurement when fewer modes are seen at the torch than it
        has."""
        free = list(range(len(p))) if free is None else list(free)
        return self._evaluate(self._frame(p, free), p[free])

    def _frame(self, p: np.ndarray, free: Sequence[int]) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per pose: K with every parameter but ``free`` at its value in p, and the free ones' dK."""
        fixed = [j for j in range(len(p)) if j not in set(free)]
        return [(pose.K0 + np.tensordot(p[fixed], pose.dK[fixed], axes=1), pose.dK[list(free)]) for pose in self.poses]

    def _evaluate(self, frame: list[tuple[np.ndarray, np.ndarray]],
                  values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`evaluate` in a frame of :meth:`_frame`, the free parameters at ``values``."""
        r, J = [], []
        for pose, (K_fixed, dK) in zip(self.poses, frame):
            m = pose.measured
            try:
                f, phi, idx, _ = _modes(pose, K_fixed + np.tensordot(values, dK, axes=1), self.count)
            except ValueError as err:
                raise ValueError(f"{m.label}: {err}") from None
            ratio = f[idx] / m.frequencies_hz
            r.append((ratio - 1)[m.fitted])
            J.append((_log_sensitivity(dK, values, f, phi, idx) * ratio[:, None])[m.fitted])
        return np.concatenate(r), np.vstack(J)

    def solve(self, free: Sequence[int], p: np.ndarray, x0s: Sequence[np.ndarray]
              ) -> tuple[np.ndarray, float, int]:
        """The best of least-squares fits of the parameters ``free`` from each start ``x0s``
        (ln values), the others held at ``p``: (parameter values (P,), cost, starts that ran)."""
        free = list(free)
        lo, hi = self.lo[free], self.hi[free]
        frame = self._frame(p, free)
        cache: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

        def full(x):
            q = p.copy()
            q[free] = np.exp(x)
            return q

        def evaluated(x):
            key = np.asarray(x, float).tobytes()
            if key not in cache:
                cache.clear()
                cache[key] = self._evaluate(frame, np.exp(x))
            return cache[key]

        best, tried, error = None, 0, None
        for x0 in x0s:
            try:
                res = least_squares(lambda x: evaluated(x)[0], np.clip(x0, lo, hi), jac=lambda x: evaluated(x)[1],
                                    bounds=(lo, hi), method="trf", x_scale=1.0, xtol=1e-12, ftol=1e-12,
                                    gtol=1e-12, max_nfev=MAX_EVALUATIONS)
            except ValueError as err:          # a start where too few modes are seen at the torch
                error = error or err
                continue
            tried += 1
            if best is None or res.cost < best.cost:
                best = res
        if best is None:
            raise ValueError(f"no start could be fitted: {error}")
        return full(best.x), float(best.cost), tried


def _forward(problem: _Problem, limit: int) -> tuple[list[int], np.ndarray]:
    """The stepwise selection (module docstring), forward then backward (:func:`_prune`): the
    chosen parameters' indices and the values of the last refit."""
    P = len(problem.parameters)
    p = problem.nominal.copy()
    chosen: list[int] = []
    while len(chosen) < limit:
        r, J = problem.evaluate(p)
        if chosen and np.max(np.abs(r)) <= FORWARD_TOLERANCE:
            break
        y = np.log1p(r)                                           # log errors of the fitted modes
        S = J / (1 + r)[:, None]                                  # d ln f / d ln p
        x = np.log(p)
        Q = np.linalg.qr(S[:, chosen])[0] if chosen else np.zeros((S.shape[0], 0))
        taken = set().union(*(problem.parameters[j].components for j in chosen)) if chosen else set()
        best, misfit = None, np.inf
        for j in range(P):
            if j in chosen or problem.parameters[j].components & taken:
                continue
            if np.linalg.norm(S[:, j] - Q @ (Q.T @ S[:, j])) < MIN_PIVOT:
                continue
            cols = chosen + [j]
            step = lsq_linear(S[:, cols], -y, bounds=(problem.lo[cols] - x[cols], problem.hi[cols] - x[cols]))
            left = float(np.linalg.norm(y + S[:, cols] @ step.x))
            if left < misfit:
                best, misfit = j, left
        if best is None or (chosen and misfit > (1 - MIN_GAIN) * np.linalg.norm(y)):
            break
        chosen.append(best)
        p, _, _ = problem.solve(chosen, p, [x[chosen]])
    if not chosen:
        raise ValueError("no parameter moves the measured frequencies (every log sensitivity is below "
                         f"{MIN_PIVOT}); name the parameters to fit")
    return _prune(problem, chosen, p)


def _prune(problem: _Problem, chosen: list[int], p: np.ndarray) -> tuple[list[int], np.ndarray]:
    """Backward pass (module docstring): drop a chosen parameter while the refit without it meets
    every fitted frequency within FIT_TOLERANCE or leaves the log misfit within MIN_GAIN of the
    refit with it; the one whose loss costs least goes first."""
    r = problem.evaluate(p, [])[0]
    while len(chosen) > 1:
        misfit = float(np.linalg.norm(np.log1p(r)))
        trials = []
        for j in chosen:
            rest = [k for k in chosen if k != j]
            base = p.copy()
            base[j] = problem.nominal[j]
            try:
                q, _, _ = problem.solve(rest, base, [np.log(p[rest])])
            except ValueError:
                continue
            rq = problem.evaluate(q, [])[0]
            trials.append((float(np.linalg.norm(np.log1p(rq))), j, q, rq))
        if not trials:
            break
        left, j, q, rq = min(trials, key=lambda t: t[0])
        if not (np.max(np.abs(rq)) <= FIT_TOLERANCE or left <= (1 + MIN_GAIN) * misfit):
            break
        chosen, p, r = [k for k in chosen if k != j], q, rq
    return chosen, p


def select_parameters(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes],
                      candidates: Sequence[StructureParameter] | None = None,
                      count: int | None = None) -> list[StructureParameter]:
    """The default parameters (module docstring): the stepwise selection among ``candidates``
    (default :func:`candidate_parameters`), ``count`` at most (default: the fitted modes less
    one, at least one)."""
    with threadpool_limits(limits=1, user_api="blas"):
        candidates = candidate_parameters(structure) if candidates is None else list(candidates)
        n_fit = int(sum(m.fitted.sum() for m in measured))
        chosen, _ = _forward(_Problem(dyn, structure, measured, candidates),
                             max(1, n_fit - 1) if count is None else count)
        return [candidates[j] for j in chosen]


def fit_structure(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes],
                  parameters: Sequence[StructureParameter] | None = None, starts: int = 4,
                  seed: int = 0) -> StructureFit:
    """Fit ``parameters`` of ``structure`` (default: chosen by :func:`select_parameters`) so that
    the model's paired frequencies meet the fitted measured ones; the rest are predicted (module
    docstring).  BLAS runs single-threaded here (as in weld_robot.identification): its small
    eigenproblems ran ten times slower with OpenBLAS's threads on a shared 2-core machine.

    Raises:
        ValueError: no fitted frequency; more parameters than fitted frequencies, or as many with
            nothing to predict; two parameters on one component; a measurement with fewer modes
            seen at the torch than it has.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _fit(dyn, structure, measured, parameters, starts, seed)


def _fit(dyn, structure, measured, parameters, starts, seed) -> StructureFit:
    measured = list(measured)
    if not measured:
        raise ValueError("no measured modes")
    n_fit = int(sum(m.fitted.sum() for m in measured))
    n_pred = int(sum((~m.fitted).sum() for m in measured))
    if n_fit == 0:
        raise ValueError("every measured mode is held out; at least one fitted frequency expected")
    if not (isinstance(starts, int) and starts >= 1):
        raise ValueError(f"starts = {starts!r}; an integer >= 1 expected")
    first: list[np.ndarray] = []
    if parameters is not None:
        parameters = list(parameters)
        check_disjoint(parameters)
        if not parameters:
            raise ValueError("no parameter to fit")
    P = len(parameters) if parameters is not None else 1
    if P > n_fit or (P == n_fit and n_pred == 0):
        raise ValueError(f"{P} parameter{'s' if P != 1 else ''} for {n_fit} fitted frequenc"
                         f"{'ies' if n_fit != 1 else 'y'}: fewer parameters than fitted frequencies, or "
                         "as many with a held-out one to predict, expected")
    if parameters is not None:
        problem = _Problem(dyn, structure, measured, parameters)
        chosen, chosen_by = list(range(P)), "given"
    else:
        problem = _Problem(dyn, structure, measured, candidate_parameters(structure))
        chosen, p_sel = _forward(problem, max(1, n_fit - 1))
        first, chosen_by = [np.log(p_sel[chosen])], "misfit"
    params = [problem.parameters[j] for j in chosen]
    lo, hi = problem.lo[chosen], problem.hi[chosen]
    rng = np.random.default_rng(seed)
    x0s = first + [np.log(problem.nominal[chosen]), 0.5 * (lo + hi)]
    x0s += [lo + rng.uniform(size=len(chosen)) * (hi - lo) for _ in range(max(starts - len(x0s), 0))]
    p, cost, tried = problem.solve(chosen, problem.nominal, x0s[:starts])
    values = p[chosen]
    x = np.log(values)
    at_bound = [bool(min(xi - a, b - xi) <= AT_BOUND * (b - a)) for xi, a, b in zip(x, lo, hi)]
    calibrated, _ = apply_parameters(structure, params, values)
    fitted_params = [ParameterFit(q.name, q.kind, q.unit, q.nominal, float(v), q.lower, q.upper, ab,
                                  apply_parameters(structure, [q], [v])[1])
                     for q, v, ab in zip(params, values, at_bound)]
    after = _reassembled(dyn, calibrated, measured, problem.count)
    before = _reassembled(dyn, structure, measured, problem.count)
    sens, modes = [], []
    for pose, m, (f, idx, mac, zeta), (f0, _, _, _) in zip(problem.poses, measured, after, before):
        f_lin, phi_lin, idx_lin, _ = _modes(pose, pose.K0 + np.tensordot(p, pose.dK, axes=1), problem.count)
        S = _log_sensitivity(pose.dK[chosen], p[chosen], f_lin, phi_lin, idx_lin)
        sens.append(S)
        for k in range(m.frequencies_hz.size):
            fm = float(m.frequencies_hz[k])
            bound = tuple(q.name for j, q in enumerate(params) if at_bound[j] and abs(S[k, j]) >= SENSITIVE)
            modes.append(ModeFit(
                label=m.label, index=k, role="fitted" if m.fitted[k] else "predicted", measured_hz=fm,
                model_hz=float(f[k]), nominal_hz=float(f0[k]), relative_error=float(f[k] / fm - 1),
                nominal_relative_error=float(f0[k] / fm - 1), model_mode=int(idx[k]),
                measured_damping_ratio=None if m.damping_ratios is None else float(m.damping_ratios[k]),
                model_damping_ratio=float(zeta[k]), mac=None if mac is None else float(mac[k]), at_bound=bound))
    return StructureFit(fitted_params, modes, calibrated, np.vstack(sens), cost, tried, chosen_by)

"""The fitted parameters of a structure: what each one acts on, its bounds, and the structure with
parameters set.  The names' grammar alone is weld_robot.flex.parameter_names.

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
``tool.mass``                               the tool's payload (the structure's mass       x0.2-x5 of the
                                            named "tool", weld_robot.flex.tool): its mass  structure's, kg
                                            and inertia together
==========================================  ==========================================  ==============

A scale multiplies the structure's own value (the one the calibration starts from); a bearing
stiffness and the tool's mass are absolute (from a pin with clearance to a preloaded crossed-roller bearing).  Two
parameters may not act on the same component (``drive 2`` with ``reducer 2``, a joint in two
bearing groups of the same kind).
"""
from __future__ import annotations

import copy
import dataclasses as dc
from typing import Sequence

import numpy as np

from weld_robot.flex.parameter_names import parameter_syntax
from weld_robot.flex.structure import Bearing, Structure

SCALE_BOUNDS = (0.2, 5.0)            # -, a drive's or a beam's stiffness relative to the structure's
TRANSLATION_BOUNDS = (1e5, 1e9)      # N/m: a pin with clearance to a preloaded crossed-roller bearing
TILT_BOUNDS = (1e4, 1e8)             # N m/rad


@dc.dataclass(frozen=True)
class StructureParameter:
    """A fitted parameter of a structure (module docstring).

    ``kind``: drive | servo | reducer | beam | translation | tilt | tool; ``of``: the motor
    (1-based, as text), the link, the joints, or ("mass",); ``nominal``: its value in the
    structure the fit starts from (1 for a scale; N/m or N m/rad for a bearing, the geometric mean
    when the joints differ; kg for the tool); ``lower``, ``upper``: bounds in the same unit;
    ``unit``: "-" (scale), "N/m", "N m/rad", "kg".  A tool's mass enters M, the rest K.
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


def structure_parameter(name: str, structure: Structure) -> StructureParameter:
    """The parameter ``name`` of ``structure`` with its starting value and bounds; ValueError when
    it names a motor, link or joint the structure lacks, or a bearing whose value lies outside
    the physical bounds."""
    kind, of = parameter_syntax(name)
    if kind == "tool":
        tool = next((m for m in structure.masses if m.name == "tool"), None)
        if tool is None:
            raise ValueError(f"{name!r}: the structure carries no tool (robot.tool with a mass > 0 adds it)")
        return StructureParameter(name, kind, of, float(tool.mass), SCALE_BOUNDS[0] * tool.mass,
                                  SCALE_BOUNDS[1] * tool.mass, "kg")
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
        elif p.kind == "tool":
            for i, m in enumerate(s.masses):
                if m.name == "tool":
                    m.mass = m.mass * v / p.nominal
                    m.inertia = [x * v / p.nominal for x in m.inertia]
                    changed[f"masses[{i}].mass"] = m.mass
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


def unit_bearings(structure: Structure, kind: str) -> Structure:
    """A copy whose every bearing has unit ``kind`` stiffness (translation or tilt) and none of
    the other: its parts are each bearing's dK/dk."""
    s = copy.deepcopy(structure)
    for j in s.joints:
        t = 1.0 if kind == "translation" else 0.0
        j.bearing = Bearing(t, 1.0 - t, j.bearing.damping_translation, j.bearing.damping_rotation)
    return s

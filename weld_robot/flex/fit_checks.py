"""What a calibration checks around its fit (weld_robot.flex.fit): where it starts, whether its
parameters are determined, and what a parameter that ran far may be absorbing.

Starting scale
--------------
A structure whose lowest fitted mode is more than ``FAR`` times off the measured one cannot be
reached by parameters bounded to x0.2-x5 of their starting values (a frequency moves as the
square root of a stiffness: at most x0.45-x2.2).  The fit then starts from the structure with
every drive's servo and reducer stiffness times one factor, chosen so that the model's lowest
fitted mode meets the measured one (:func:`starting_scale`: a secant search in log space).  The
drives are what an arm's data sheet tells least well and what dominates its low modes; the
factor is reported, and for ``structure: auto`` turns into the drive_defaults to set.

How many parameters a set of frequencies determines
---------------------------------------------------
P parameters need P fitted frequencies at least, and those frequencies must move independently
with them: the matrix of the fitted frequencies' log sensitivities d ln f / d ln p (n_fit x P,
at the start) must have rank P, its smallest singular value at least ``MIN_SINGULAR``
(:func:`check_determined`).  P = n_fit is then allowed: the fit is exact, and only a held-out
frequency tests it.

What a parameter may absorb
---------------------------
A fitted parameter that ends at a bound, or more than ``FAR_MOVE`` times from its start, is
flagged (:func:`parameter_warnings`) with the errors it cannot be told apart from on these
measurements: every other candidate (the structure's drives, beams and bearings, and the tool's
mass when there is a tool) whose log sensitivities on the measured modes are parallel to its own
(|cos| >= ``ALIKE``) and at least ``STRONG`` times as large.  A stiffness that moved down may stand for a mass that is too light (a
heavier tool lowers the same modes): the message names both.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
from scipy.linalg import eigh

from weld_robot.flex.modal import pair_modes, torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.flex.pairing import MeasuredModes, pair_measured
from weld_robot.flex.parameters import StructureParameter, apply_parameters, candidate_parameters, structure_parameter
from weld_robot.flex.structure import Structure
from weld_robot.robot.dynamics import RobotDynamics

FAR = 1.5                  # measured / model lowest fitted frequency beyond which the drives are rescaled first
FAR_MOVE = 2.0             # a fitted parameter moved more than this factor from its start is flagged
ALIKE = 0.9                # |cos| of two parameters' log sensitivities above which they cannot be told apart
STRONG = 0.2              # ... and the other moves them at least this fraction as much
MIN_SINGULAR = 0.005       # least singular value of the fitted frequencies' log sensitivities
SCALE_RANGE = (1e-3, 1e3)  # the drives' starting scale stays within this


def lowest_fitted(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes]
                  ) -> tuple[float, float, str]:
    """(model Hz, measured Hz, label) of the lowest fitted measured mode and its paired model mode."""
    best = None
    model = FlexModel(dyn, structure)
    for m in measured:
        if not m.fitted.any():
            continue
        S = model.matrices(m.q)
        count = int(min(S.M.shape[0], max(12, 3 * m.frequencies_hz.size)))
        w2, phi = eigh(S.K, S.M, subset_by_index=[0, count - 1])
        f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
        if m.directions is None:
            idx = pair_modes(f, torch_participation(phi, S.torch_map), m.frequencies_hz)
        else:
            idx, _ = pair_measured(f, torch_participation(phi, S.torch_map),
                                   m.sensor_rotation.T @ S.torch_map[:3] @ phi, m)
        k = int(np.argmin(np.where(m.fitted, m.frequencies_hz, np.inf)))
        if best is None or m.frequencies_hz[k] < best[1]:
            best = (float(f[idx[k]]), float(m.frequencies_hz[k]), f"{m.label}[{k}]")
    return best


def drives_scaled(structure: Structure, factor: float) -> Structure:
    """A copy with every drive's servo and reducer stiffness times ``factor``."""
    motors = sorted(j.drive.motor + 1 for j in structure.joints if j.drive is not None)
    params = [structure_parameter(f"drive {k}", structure) for k in motors]
    return apply_parameters(structure, params, [factor] * len(params))[0]


def starting_scale(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes]
                   ) -> tuple[float, float, float]:
    """(factor on every drive's stiffness, model Hz before, model Hz after) for the lowest fitted
    mode: 1 when it is within FAR of the measured one (module docstring)."""
    f0, fm, _ = lowest_fitted(dyn, structure, measured)
    if not any(j.drive is not None for j in structure.joints) or 1 / FAR <= fm / f0 <= FAR:
        return 1.0, f0, f0
    x, fx = 0.0, f0
    step = 2.0 * np.log(fm / f0)                       # f ~ sqrt(k) when the drives hold all the strain
    for _ in range(12):
        x_new = float(np.clip(x + step, *np.log(SCALE_RANGE)))
        f_new = lowest_fitted(dyn, drives_scaled(structure, np.exp(x_new)), measured)[0]
        if abs(np.log(f_new / fm)) < 1e-3 or x_new == x:
            x, fx = x_new, f_new
            break
        slope = np.log(f_new / fx) / (x_new - x) if x_new != x else 0.5
        x, fx = x_new, f_new
        step = np.log(fm / fx) / max(slope, 0.05)
    return float(np.exp(x)), f0, fx


def check_determined(S: np.ndarray, names: Sequence[str]) -> None:
    """ValueError unless the fitted frequencies' log sensitivities S (n_fit, P) determine the P
    parameters (module docstring)."""
    n_fit, P = S.shape
    if P > n_fit:
        raise ValueError(f"{P} parameters for {n_fit} fitted frequenc{'ies' if n_fit != 1 else 'y'}: "
                         "at most as many parameters as fitted frequencies expected")
    sv = np.linalg.svd(S, compute_uv=False)
    if sv.min() < MIN_SINGULAR:
        weakest = names[int(np.argmin(np.linalg.norm(S, axis=0)))]
        raise ValueError(f"the {n_fit} fitted frequencies do not determine the {P} parameters "
                         f"{', '.join(names)}: their log sensitivities are dependent (smallest singular value "
                         f"{sv.min():.2g} < {MIN_SINGULAR}; {weakest!r} moves them least); fit fewer parameters "
                         "or measure more modes or poses")


def _others(structure: Structure, chosen: Sequence[str]) -> list[StructureParameter]:
    """Every candidate not chosen, and tool.mass when the structure carries a tool."""
    out = [p for p in candidate_parameters(structure) if p.name not in chosen]
    if any(m.name == "tool" for m in structure.masses) and "tool.mass" not in chosen:
        out.append(structure_parameter("tool.mass", structure))
    return out


def parameter_warnings(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes],
                       fits: Sequence, sensitivity: np.ndarray) -> list[str]:
    """One line per fitted parameter at a bound or moved more than FAR_MOVE (module docstring).
    ``fits``: the ParameterFit of each, ``sensitivity`` (modes, P) their log sensitivities at the
    solution, ``structure`` the calibrated one."""
    flagged = [k for k, p in enumerate(fits) if p.at_bound or max(p.value / p.nominal, p.nominal / p.value) > FAR_MOVE]
    if not flagged:
        return []
    from weld_robot.flex.linear_form import FitProblem
    others = _others(structure, [p.name for p in fits])
    cols = np.zeros((sensitivity.shape[0], 0))
    if others:
        try:
            problem = FitProblem(dyn, structure, [_all_fitted(m) for m in measured], others)
            r, J = problem.evaluate(problem.nominal)
            cols = J / (1 + r)[:, None]
        except ValueError:
            cols = np.zeros((sensitivity.shape[0], 0))
    lines = []
    for k in flagged:
        p, s = fits[k], sensitivity[:, k]
        how = "at its bound" if p.at_bound else "moved"
        ratio = p.value / p.nominal
        alike = []
        for j, q in enumerate(others):
            c = cols[:, j] if cols.shape[1] else np.zeros_like(s)
            cos = abs(float(s @ c)) / max(float(np.linalg.norm(s) * np.linalg.norm(c)), 1e-300)
            if cos >= ALIKE and np.linalg.norm(c) >= STRONG * np.linalg.norm(s):
                alike.append((cos, q.name))
        alike.sort(reverse=True)
        named = ", ".join(f"{n} ({c:.2f})" for c, n in alike[:4]) or "no other candidate"
        mass_hint = (" A stiffness fitted low may stand for a mass too light in the model (a heavier tool or payload "
                     "lowers the same modes)." if p.kind != "tool" and ratio < 1 else "")
        lines.append(f"{p.name} {how} x{ratio:.3g} of its start ({p.nominal:.4g} -> {p.value:.4g} {p.unit}): on these "
                     f"measurements it acts like {named} (|cos| of the log sensitivities); it may be absorbing an error "
                     f"there.{mass_hint}")
    return lines


def _all_fitted(m: MeasuredModes) -> MeasuredModes:
    """The measurement with every mode fitted (the warnings compare sensitivities on all modes)."""
    return MeasuredModes(m.label, m.q, m.frequencies_hz, True, m.damping_ratios, m.directions, m.sensor_rotation)

"""Calibration of any flexible structure (generated or from a file) to measured modes.

A few physical parameters of a :class:`~weld_robot.flex.structure.Structure`, each within
physical bounds and fitted in log space (weld_robot.flex.parameters), are chosen so that the
model's natural frequencies meet measured ones at one or more configurations; measured frequencies
held out of the fit are predicted.  No Drake systems: only :class:`~weld_robot.flex.model.FlexModel`'s
matrices.

Method
------
* The measured modes are paired with the model's (weld_robot.flex.pairing), and the parameters
  fitted by least squares on the linear form of the structure in them, with its exact Jacobian
  (weld_robot.flex.linear_form).
* Starts: ``starts`` points: the default choice's own values (weld_robot.flex.selection) when it
  made the choice, the structure's values (clipped into the bounds), the centre of the log box,
  seeded uniform draws in it; the lowest cost wins.
* Result: the calibrated structure re-assembled through FlexModel at every configuration (not
  the linear form), paired again; per measured mode the measured, the calibrated (fitted or
  predicted) and the starting model's frequency, the relative errors, the model's modal damping
  ratio and the fitted parameters at a bound that this mode is sensitive to
  (``|d ln f / d ln p| >= SENSITIVE``).
* Default parameters (none named): the stepwise selection driven by the misfit of
  weld_robot.flex.selection.
"""
from __future__ import annotations

import dataclasses as dc
from typing import Sequence

import numpy as np
from scipy.linalg import eigh
from threadpoolctl import threadpool_limits

from weld_robot.flex.fit_checks import check_determined, drives_scaled, parameter_warnings, starting_scale
from weld_robot.flex.linear_form import FitProblem, log_sensitivity, paired_modes
from weld_robot.flex.modal import torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.flex.pairing import MeasuredModes, pair_measured
from weld_robot.flex.parameters import (StructureParameter, apply_parameters, candidate_parameters, check_disjoint,
                                        structure_parameter)
from weld_robot.flex.selection import forward_selection
from weld_robot.flex.structure import Structure
from weld_robot.robot.dynamics import RobotDynamics

SENSITIVE = 0.01                     # |d ln f / d ln p| above which a mode is said to depend on p
AT_BOUND = 1e-6                      # a log value within this fraction of its box of a bound sits at it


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
    ("given", or "misfit": the forward selection of weld_robot.flex.selection)."""
    parameters: list[ParameterFit]
    modes: list[ModeFit]
    structure: Structure
    sensitivity: np.ndarray
    cost: float
    starts: int
    chosen_by: str
    start_scale: float = 1.0          # every drive's stiffness was scaled so before the fit (fit_checks)
    start_hz: tuple[float, float] = (0.0, 0.0)   # the lowest fitted model mode before and after that scale
    warnings: tuple[str, ...] = ()    # parameters at a bound or moved far, and what they may absorb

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


def fit_structure(dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes],
                  parameters: Sequence[StructureParameter] | None = None, starts: int = 4,
                  seed: int = 0, rescale: bool = True) -> StructureFit:
    """Fit ``parameters`` of ``structure`` (default: chosen by
    :func:`~weld_robot.flex.selection.select_parameters`) so that the model's paired frequencies
    meet the fitted measured ones; the rest are predicted (module docstring).  BLAS runs
    single-threaded here, as in weld_robot.identification (docs/results.md, Speed, says why).

    With ``rescale``, a structure whose lowest fitted mode is far off first has every drive's
    stiffness scaled to meet it (weld_robot.flex.fit_checks.starting_scale; the parameters' starts
    and bounds are then that structure's).

    Raises:
        ValueError: no fitted frequency; more parameters than fitted frequencies, or as many
            whose frequencies do not determine them (weld_robot.flex.fit_checks.check_determined);
            two parameters on one component; a measurement with fewer modes seen at the torch than
            it has.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        return _fit(dyn, structure, measured, parameters, starts, seed, rescale)


def _fit(dyn, structure, measured, parameters, starts, seed, rescale=True) -> StructureFit:
    measured = list(measured)
    if not measured:
        raise ValueError("no measured modes")
    n_fit = int(sum(m.fitted.sum() for m in measured))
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
    if P > n_fit:
        raise ValueError(f"{P} parameter{'s' if P != 1 else ''} for {n_fit} fitted frequenc"
                         f"{'ies' if n_fit != 1 else 'y'}: at most as many parameters as fitted frequencies expected")
    original = structure
    scale, f_before, f_after = starting_scale(dyn, structure, measured) if rescale else (1.0, 0.0, 0.0)
    if scale != 1.0:
        structure = drives_scaled(structure, scale)
        if parameters is not None:
            parameters = [structure_parameter(q.name, structure) for q in parameters]
    if parameters is not None:
        problem = FitProblem(dyn, structure, measured, parameters)
        chosen, chosen_by = list(range(P)), "given"
        r0, J0 = problem.evaluate(problem.nominal)
        try:
            check_determined(J0 / (1 + r0)[:, None], [q.name for q in parameters])
        except ValueError as err:
            if scale == 1.0:
                raise
            raise ValueError(f"{err} (at the start the fit took: every drive's servo and reducer stiffness scaled "
                             f"x{scale:.3g}, which moved the lowest fitted mode from {f_before:.4g} to "
                             f"{f_after:.4g} Hz)") from None
    else:
        problem = FitProblem(dyn, structure, measured, candidate_parameters(structure))
        chosen, p_sel = forward_selection(problem, n_fit)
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
    before = _reassembled(dyn, original, measured, problem.count)
    sens, modes = [], []
    for pose, (K, M), m, (f, idx, mac, zeta), (f0, _, _, _) in zip(problem.poses, problem.matrices(p), measured,
                                                                   after, before):
        f_lin, phi_lin, idx_lin, _ = paired_modes(pose, K, problem.count, M)
        S = log_sensitivity(pose.dK[chosen], p[chosen], f_lin, phi_lin, idx_lin, pose.dM[chosen])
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
    sensitivity = np.vstack(sens)
    warnings = parameter_warnings(dyn, calibrated, measured, fitted_params, sensitivity)
    return StructureFit(fitted_params, modes, calibrated, sensitivity, cost, tried, chosen_by, scale,
                        (f_before, f_after), tuple(warnings))

"""The measured modes against the linear form of a structure in its fitted parameters: the
residuals, their exact Jacobian, and least squares on them.

* Every stiffness parameter enters K linearly (beams: E A, E I, G J; bearings: D^T k D; drives:
  the servo on the rotor, the reducer on the twist), and M not at all; the tool's mass enters M
  linearly (its lumped mass matrix) and K not at all.  So at each measured configuration q the
  model is ``K(p) = K_0(q) + sum_j p_j dK_j(q)``, ``M(p) = M_0(q) + sum_j p_j dM_j(q)`` exactly,
  with dK_j, dM_j from the assembly's parts (``FlexModel.parts``; bearings from copies of the
  structure with unit translation or tilt stiffness), and the frequencies' derivatives are
  exact: ``d(w_i^2)/dp_j = phi_i^T (dK_j - w_i^2 dM_j) phi_i`` (mass-normalised phi).
* The model's modes are paired with the measured ones (weld_robot.flex.pairing) at every
  evaluation.
* Residuals: ``f_model / f_measured - 1`` of the fitted frequencies.  ``scipy.optimize.least_squares``
  (trust-region reflective, bounds in log space, the exact Jacobian, tolerances 1e-12) from each
  of the starts it is given; the lowest cost wins.
"""
from __future__ import annotations

import dataclasses as dc
from typing import Sequence

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import least_squares

from weld_robot.flex.modal import torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.flex.pairing import MeasuredModes, pair_measured
from weld_robot.flex.parameters import StructureParameter, unit_bearings
from weld_robot.flex.structure import Structure
from weld_robot.robot.dynamics import RobotDynamics

MAX_EVALUATIONS = 60                 # of each least-squares start
MIN_MODES = 12                       # model modes computed at a configuration (at least)


@dc.dataclass(frozen=True, eq=False)
class _Pose:
    measured: MeasuredModes
    M0: np.ndarray           # (N, N): M without the parameters' parts
    K0: np.ndarray           # (N, N): K without the parameters' parts
    dK: np.ndarray           # (P, N, N): dK/dp_j
    dM: np.ndarray           # (P, N, N): dM/dp_j
    shapes_map: np.ndarray   # (3, N): torch translation in the sensor's axes
    torch_map: np.ndarray    # (6, N)


def _parts(dyn: RobotDynamics, structure: Structure, parameters: Sequence[StructureParameter],
           q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(M0, K0, dK (P, N, N), dM (P, N, N), torch_map) at q: K = K0 + sum_j p_j dK_j and
    M = M0 + sum_j p_j dM_j for the parameters' values p."""
    model = FlexModel(dyn, structure)
    S = model.matrices(q)
    stiff, mass = model.parts(q)
    unit = {}
    for kind in ("translation", "tilt"):
        if any(p.kind == kind for p in parameters):
            unit[kind] = FlexModel(dyn, unit_bearings(structure, kind)).parts(q)[0]
    values = {(j.name, k): getattr(j.bearing, f"stiffness_{k}")
              for j in structure.joints for k in ("translation", "tilt")}
    dK = np.zeros((len(parameters), model.N, model.N))
    dM = np.zeros_like(dK)
    K0, M0 = S.K.copy(), S.M.copy()
    for n, p in enumerate(parameters):
        if p.kind == "tool":
            dM[n] = mass["mass tool"] / p.nominal
            M0 -= p.nominal * dM[n]
        elif p.kind in ("translation", "tilt"):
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
    return M0, K0, dK, dM, S.torch_map


def _count(measured: Sequence[MeasuredModes], N: int) -> int:
    return int(min(N, max(MIN_MODES, 3 * max(m.frequencies_hz.size for m in measured))))


def paired_modes(pose: _Pose, K: np.ndarray, count: int, M: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, list[int], np.ndarray | None]:
    """(frequencies (count,) Hz, phi (N, count), the paired modes, MAC) of the stiffness K and
    the mass M at the pose (FitProblem.matrices gives both at parameter values)."""
    w2, phi = eigh(K, M, subset_by_index=[0, count - 1])
    f = np.sqrt(np.clip(w2, 0, None)) / (2 * np.pi)
    idx, mac = pair_measured(f, torch_participation(phi, pose.torch_map), pose.shapes_map @ phi, pose.measured)
    return f, phi, idx, mac


def log_sensitivity(dK: np.ndarray, p: np.ndarray, f: np.ndarray, phi: np.ndarray, idx: list[int],
                    dM: np.ndarray | None = None) -> np.ndarray:
    """d ln f_i / d ln p_j (k, P) of the paired modes: p_j phi^T (dK_j - w^2 dM_j) phi / (2 w^2),
    for the parameters' dK, dM (P, N, N) (dM None: none enters M) and values p (P,)."""
    ph = phi[:, idx]
    w2 = (2 * np.pi * f[idx]) ** 2
    energy = np.einsum("pnk,nk->kp", dK @ ph, ph)                  # (k, P): d(w^2)/dp_j
    if dM is not None:
        energy = energy - np.einsum("pnk,nk->kp", dM @ ph, ph) * w2[:, None]
    return energy * p[None, :] / (2 * np.maximum(w2, np.finfo(float).tiny)[:, None])


class FitProblem:
    """The measured modes against the linear form of ``structure`` in ``parameters``: residuals,
    their exact Jacobian, and least-squares fits of any subset of the parameters with the rest
    held at given values."""

    def __init__(self, dyn: RobotDynamics, structure: Structure, measured: Sequence[MeasuredModes],
                 parameters: Sequence[StructureParameter]) -> None:
        self.measured, self.parameters = list(measured), list(parameters)
        self.poses = []
        for m in self.measured:
            M0, K0, dK, dM, tm = _parts(dyn, structure, self.parameters, m.q)
            self.poses.append(_Pose(m, M0, K0, dK, dM, m.sensor_rotation.T @ tm[:3], tm))
        self.count = _count(self.measured, self.poses[0].M0.shape[0])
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

    def _frame(self, p: np.ndarray, free: Sequence[int]) -> list[tuple]:
        """Per pose: K and M with every parameter but ``free`` at its value in p, and the free
        ones' dK and dM."""
        fixed = [j for j in range(len(p)) if j not in set(free)]
        free = list(free)
        return [(pose.K0 + np.tensordot(p[fixed], pose.dK[fixed], axes=1), pose.dK[free],
                 pose.M0 + np.tensordot(p[fixed], pose.dM[fixed], axes=1), pose.dM[free]) for pose in self.poses]

    def matrices(self, p: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """(K, M) of each pose at parameter values p (P,)."""
        return [(pose.K0 + np.tensordot(p, pose.dK, axes=1), pose.M0 + np.tensordot(p, pose.dM, axes=1))
                for pose in self.poses]

    def _evaluate(self, frame: list[tuple], values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`evaluate` in a frame of :meth:`_frame`, the free parameters at ``values``."""
        r, J = [], []
        for pose, (K_fixed, dK, M_fixed, dM) in zip(self.poses, frame):
            m = pose.measured
            try:
                f, phi, idx, _ = paired_modes(pose, K_fixed + np.tensordot(values, dK, axes=1), self.count,
                                              M_fixed + np.tensordot(values, dM, axes=1))
            except ValueError as err:
                raise ValueError(f"{m.label}: {err}") from None
            ratio = f[idx] / m.frequencies_hz
            r.append((ratio - 1)[m.fitted])
            J.append((log_sensitivity(dK, values, f, phi, idx, dM) * ratio[:, None])[m.fitted])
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

"""Calibration of the flexible model to the paper's hammer test (Table 4): the fit only.

What is fitted, and why these three: with Table 2's drives and Table 1's masses the low modes are
(i) the rear arm's pitch, driven by motor 2 through the right parallelogram, (ii) the lateral
rocking of the arm on its bearings, (iii) the rotating arm's pitch through the left parallelogram,
and (iv) the forearm roll on drive 4 (fixed by Table 2 alone, ~22.5 Hz).  The paper gives neither
bearing stiffness (Table 3's row is not physical) nor section sizes, so we fit three of them to the
measured 6.836 / 15.625 / 23.438 Hz by scipy least squares on the relative errors:

* ``bearing.stiffness_tilt``: tilt stiffness of every crossed-roller bearing, bounds 1e5-1e7 N m/rad
  (catalogue range for robot-joint bearings);
* ``flex.sections.right_crank.outer_diameter`` and ``flex.sections.left_crank.outer_diameter``:
  the two driven cranks' tube diameters, bounds 21-150 mm (walls kept; a crank's mass stays Table 1's).

Everything else (material, other sections, translational bearing stiffness, Rayleigh damping) is
assumed and documented in models/params.yaml.  The fit is started from a few points and the best
kept.  Writing the values back is the studies' job (:mod:`weld_robot.studies.params_file`).
"""
from __future__ import annotations

import copy
import dataclasses as dc

import numpy as np
from scipy.optimize import least_squares

from weld_robot import paper
from weld_robot.flex.modal import natural_modes
from weld_robot.flex.layout import weld_robot_structure
from weld_robot.flex.model import FlexModel
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.robot.params import RobotParams


@dc.dataclass(frozen=True)
class FitParameter:
    path: str          # dotted path into RobotParams
    lower: float
    upper: float
    log: bool          # fit in log space


FIT_PARAMETERS = (
    FitParameter("bearing.stiffness_tilt", 1e5, 1e7, True),
    FitParameter("flex.sections.right_crank.outer_diameter", 0.021, 0.15, False),
    FitParameter("flex.sections.left_crank.outer_diameter", 0.021, 0.15, False),
)


def get_value(obj, path: str):
    """The value at a dotted path into a (nested) dataclass."""
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj


def with_values(params: RobotParams, values: dict[str, float]) -> RobotParams:
    """A copy of ``params`` with the dotted-path ``values`` set."""
    p = copy.deepcopy(params)
    for key, value in values.items():
        *head, last = key.split(".")
        obj = p
        for part in head:
            obj = getattr(obj, part)
        setattr(obj, last, float(value))
    return p


def frequencies(dyn: RobotDynamics, params: RobotParams, q: np.ndarray, count: int = 10) -> np.ndarray:
    S = FlexModel(dyn, weld_robot_structure(params)).matrices(q)
    return natural_modes(S.M, S.K, count)[0]


def calibrate(dyn: RobotDynamics, params: RobotParams | None = None) -> dict:
    """Fit FIT_PARAMETERS to Table 4; returns the fitted values, frequencies and residuals."""
    params = dyn.params if params is None else params
    q = np.radians(paper.TEST_POSE_DEG)
    target = np.array(paper.TABLE4_EXPERIMENT_HZ)
    enc = lambda fp, v: np.log(v) if fp.log else v
    dec = lambda fp, x: float(np.exp(x)) if fp.log else float(x)
    lo = np.array([enc(fp, fp.lower) for fp in FIT_PARAMETERS])
    hi = np.array([enc(fp, fp.upper) for fp in FIT_PARAMETERS])

    def values(x):
        return {fp.path: dec(fp, xi) for fp, xi in zip(FIT_PARAMETERS, x)}

    def residual(x):
        return frequencies(dyn, with_values(params, values(x)), q, 3) / target - 1

    starts = [np.array([enc(fp, np.clip(get_value(params, fp.path), fp.lower, fp.upper)) for fp in FIT_PARAMETERS])]
    starts += [lo + f * (hi - lo) for f in (np.array([0.8, 0.1, 0.1]), np.array([0.5, 0.3, 0.3]),
                                            np.array([0.95, 0.05, 0.1]))]
    best = None
    for x0 in starts:
        r = least_squares(residual, x0, bounds=(lo, hi), diff_step=1e-3)
        if best is None or r.cost < best.cost:
            best = r
    fitted = values(best.x)
    f = frequencies(dyn, with_values(params, fitted), q, 3)
    return {"fitted": fitted, "frequencies_hz": f, "relative_error": f / target - 1,
            "at_bounds": [fp.path for fp, xi, a, b in zip(FIT_PARAMETERS, best.x, lo, hi)
                          if np.isclose(xi, a, rtol=1e-6, atol=1e-9) or np.isclose(xi, b, rtol=1e-6, atol=1e-9)],
            "starts": len(starts)}

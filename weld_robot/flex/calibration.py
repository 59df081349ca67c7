"""Calibration of the flexible model to the paper's hammer test (Table 4), and the modal figures.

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
kept; the fitted values are written back to the parameters file.
"""
from __future__ import annotations

import copy
import dataclasses as dc
import re
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

from weld_robot.dynamics import RobotDynamics
from weld_robot.flex.modal import natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.params import RobotParams, load_params

TEST_POSE_DEG = [0.0, 90.0, 0.0, 0.0, 0.0, 0.0]            # Sec 3.6
PAPER_EXPERIMENT_HZ = [6.836, 15.625, 23.438]                 # Table 4, hammer test
PAPER_MODEL_HZ = [6.892, 16.157, 24.293]                      # Table 4, the paper's model
PAPER_EFFECTIVE_MASS_FIRST3 = 0.8286                          # Sec 3.6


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


def _get(obj, path: str):
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj


def _set(obj, path: str, value: float) -> None:
    *head, last = path.split(".")
    for part in head:
        obj = getattr(obj, part)
    setattr(obj, last, float(value))


def with_values(params: RobotParams, values: dict[str, float]) -> RobotParams:
    p = copy.deepcopy(params)
    for k, v in values.items():
        _set(p, k, v)
    return p


def frequencies(dyn: RobotDynamics, params: RobotParams, q: np.ndarray, count: int = 10) -> np.ndarray:
    S = FlexModel(dyn, params).matrices(q)
    return natural_modes(S.M, S.K, count)[0]


def calibrate(dyn: RobotDynamics, params: RobotParams | None = None) -> dict:
    """Fit FIT_PARAMETERS to Table 4; returns the fitted values, frequencies and residuals."""
    params = dyn.params if params is None else params
    q = np.radians(TEST_POSE_DEG)
    target = np.array(PAPER_EXPERIMENT_HZ)
    enc = lambda fp, v: np.log(v) if fp.log else v
    dec = lambda fp, x: float(np.exp(x)) if fp.log else float(x)
    lo = np.array([enc(fp, fp.lower) for fp in FIT_PARAMETERS])
    hi = np.array([enc(fp, fp.upper) for fp in FIT_PARAMETERS])

    def values(x):
        return {fp.path: dec(fp, xi) for fp, xi in zip(FIT_PARAMETERS, x)}

    def residual(x):
        return frequencies(dyn, with_values(params, values(x)), q, 3) / target - 1

    starts = [np.array([enc(fp, np.clip(_get(params, fp.path), fp.lower, fp.upper)) for fp in FIT_PARAMETERS])]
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


def write_back(path: str | Path, values: dict[str, float]) -> None:
    """Replace the fitted values in the YAML text (comments kept), validate, write atomically."""
    path = Path(path)
    lines = path.read_text().splitlines(keepends=True)
    for key, value in values.items():
        *parents, field = key.split(".")
        depth, i = 0, 0
        # walk down the block keys, then replace ``field: number`` on the deepest key's line(s)
        for parent in parents:
            pat = re.compile(rf"^(\s*){re.escape(parent)}:")
            while i < len(lines) and not pat.match(lines[i]):
                i += 1
            if i == len(lines):
                raise ValueError(f"{path}: key {key} not found")
            depth = i
            i += 1
        start = depth
        num = r"[-+0-9.eE]+"
        for j in range(start, len(lines)):
            m = re.search(rf"(\b{re.escape(field)}:\s*)({num})", lines[j])
            if m and (j == start or re.match(rf"^\s*{re.escape(field)}:", lines[j])):
                lines[j] = lines[j][:m.start(2)] + f"{value:.6g}" + lines[j][m.end(2):]
                break
        else:
            raise ValueError(f"{path}: key {key} not found")
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("".join(lines))
    try:
        check = load_params(tmp)
        for key, value in values.items():
            if not np.isclose(_get(check, key), value, rtol=1e-5):
                raise ValueError(f"{path}: writing {key} = {value} failed")
    except Exception:
        tmp.unlink()
        raise
    tmp.replace(path)

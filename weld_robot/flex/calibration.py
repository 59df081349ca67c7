"""Calibration of the welding robot's flexible model to the paper's hammer test (Table 4).

What the torch sees at theta = [0, 90 deg, 0, 0, 0, 0] (modes paired by torch participation,
weld_robot.flex.modal.pair_modes): (1) the rear arm's pitch on drive 2 through the right
parallelogram, (2) the rotating arm's pitch on drive 3 through the left one, (3) the waist's yaw
on drive 1.  Drive 4's rotor ringing on its servo stiffness (22.5 Hz) moves the torch by 0.4 % of
mode 3's and is not seen.

With Table 2's drives, Table 1's masses and physical sections, modes (1) and (2) come out at
12.9 and 17.5 Hz against the measured 6.836 and 15.625: their strain energy is 65-81 % in the
servo and reducer, which Table 2 fixes.  No bearing tilt or section within real materials lowers
(1) by half while leaving (2) near 15.6 Hz (both drives and their inertias are alike); what
separates them is each parallelogram's own load path.  So the fit takes the radial stiffness of
the pins of each parallelogram (three per side; bounds 1e5-1e9 N/m, from a pin with clearance to a
preloaded crossed-roller bearing), two parameters for Table 4's f1 and f2; f3 is a prediction.
models/README.md discusses the values.

The fit is weld_robot.flex.fit's, the one that calibrates any structure to measured modes: the two
parameters are the bearing translation stiffness of each parallelogram's three pins
(``PIN_PARAMETERS``), and Table 4 is one measurement at the test pose with f3 held out
(``models/table4_measurements.yaml`` says the same as a scenario's measurements section).
"""
from __future__ import annotations

import copy
import dataclasses as dc

import numpy as np

from weld_robot import paper
from weld_robot.flex.beam import tube_section
from weld_robot.flex.fit import StructureFit, fit_structure
from weld_robot.flex.layout import LEFT_PINS, RIGHT_PINS, weld_robot_structure
from weld_robot.flex.modal import natural_modes, pair_modes, torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.flex.pairing import MeasuredModes
from weld_robot.flex.parameters import structure_parameter
from weld_robot.robot.dynamics import RobotDynamics
from weld_robot.robot.params import PinStiffness, RobotParams

DENSITY_RANGE = (1500.0, 9000.0)     # kg/m^3: light alloy to steel with fittings


@dc.dataclass(frozen=True)
class FitParameter:
    path: str          # dotted path into RobotParams
    lower: float
    upper: float
    log: bool          # fit in log space


FIT_PARAMETERS = (
    FitParameter("pins.right", 1e5, 1e9, True),
    FitParameter("pins.left", 1e5, 1e9, True),
)
FITTED_TARGETS = (0, 1)              # Table 4's f1 and f2; f3 is predicted
#: each parameters-file entry fitted, as the structure's parameter (weld_robot.flex.fit) it sets
PIN_PARAMETERS = {
    "pins.right": f"bearing {'+'.join(RIGHT_PINS)} translation",
    "pins.left": f"bearing {'+'.join(LEFT_PINS)} translation",
}


def get_value(obj, path: str):
    """The value at a dotted path into a (nested) dataclass."""
    for part in path.split("."):
        obj = getattr(obj, part)
    return obj


def with_values(params: RobotParams, values: dict[str, float]) -> RobotParams:
    """A copy of ``params`` with the dotted-path ``values`` set."""
    p = copy.deepcopy(params)
    if p.pins is None:
        k = p.bearing.stiffness_translation
        p.pins = PinStiffness(k, k)
    for key, value in values.items():
        *head, last = key.split(".")
        obj = p
        for part in head:
            obj = getattr(obj, part)
        setattr(obj, last, float(value))
    return p


def implied_densities(params: RobotParams) -> dict[str, float]:
    """rho = m / (A L) of every link's tube (kg/m^3)."""
    out = {}
    for name in params.links.__dataclass_fields__:
        link, sec = getattr(params.links, name), getattr(params.flex.sections, name)
        out[name] = link.mass / (tube_section(sec.outer_diameter, sec.wall)[0] * link.length)
    return out


def paired_frequencies(dyn: RobotDynamics, params: RobotParams, modes: int = 12) -> dict:
    """At Table 4's pose: frequencies (modes,), participation, and the modes paired with Table 4."""
    S = FlexModel(dyn, weld_robot_structure(params)).matrices(np.radians(paper.TEST_POSE_DEG))
    f, phi = natural_modes(S.M, S.K, modes)
    part = torch_participation(phi, S.torch_map)
    idx = pair_modes(f, part, paper.TABLE4_EXPERIMENT_HZ)
    return {"frequencies_hz": f, "participation": part, "paired": idx, "paired_hz": f[idx]}


def table4_measurement() -> MeasuredModes:
    """Table 4 as a measurement: f1 and f2 fitted, f3 only predicted, at the test pose."""
    return MeasuredModes("Table 4", np.radians(paper.TEST_POSE_DEG), paper.TABLE4_EXPERIMENT_HZ,
                         [i in FITTED_TARGETS for i in range(len(paper.TABLE4_EXPERIMENT_HZ))])


def calibrate(dyn: RobotDynamics, params: RobotParams | None = None,
              measured: list[MeasuredModes] | None = None, fit: list[str] | None = None) -> dict:
    """Fit the pins' stiffnesses (``PIN_PARAMETERS``, or the ones ``fit`` names among them) so that
    the paired frequencies meet ``measured`` (default :func:`table4_measurement`: f1, f2 fitted,
    f3 follows), through weld_robot.flex.fit.

    Returns the fitted values (parameters-file paths), the paired frequencies of every measured
    mode in order, their relative errors, which fitted values sit at a bound, the indices of the
    fitted modes, the implied densities (ValueError when one leaves DENSITY_RANGE) and the fit
    itself (``fit``: a weld_robot.flex.fit.StructureFit).
    """
    params = dyn.params if params is None else params
    bad = {k: v for k, v in implied_densities(params).items() if not DENSITY_RANGE[0] <= v <= DENSITY_RANGE[1]}
    if bad:
        raise ValueError(f"implied densities {bad} kg/m^3 are outside {DENSITY_RANGE}: fix the sections first")
    names = list(PIN_PARAMETERS.values()) if fit is None else list(fit)
    entry = {v: k for k, v in PIN_PARAMETERS.items()}
    for name in names:
        if name not in entry:
            raise ValueError(f"{name!r} has no entry in the parameters file: the welding robot's calibration "
                             f"writes back {', '.join(f'{k} ({v!r})' for k, v in PIN_PARAMETERS.items())}")
    measured = [table4_measurement()] if measured is None else list(measured)
    structure = weld_robot_structure(with_values(params, {}))
    result: StructureFit = fit_structure(dyn, structure, measured, [structure_parameter(n, structure) for n in names])
    f = np.array([m.model_hz for m in result.modes])
    target = np.array([m.measured_hz for m in result.modes])
    return {"fitted": {entry[p.name]: p.value for p in result.parameters}, "frequencies_hz": f,
            "relative_error": f / target - 1, "at_bounds": [entry[p.name] for p in result.parameters if p.at_bound],
            "fitted_targets": [k for k, m in enumerate(result.modes) if m.role == "fitted"],
            "implied_density_kg_m3": implied_densities(params), "fit": result}


def fitted_parameters(params: RobotParams) -> dict:
    """The fitted parameters' values in ``params`` with their bounds, for a report."""
    p = with_values(params, {})
    out = {}
    for fp in FIT_PARAMETERS:
        v = float(get_value(p, fp.path))
        out[fp.path] = {"value": v, "lower": fp.lower, "upper": fp.upper,
                        "at_bound": bool(np.isclose(v, fp.lower, rtol=1e-6) or np.isclose(v, fp.upper, rtol=1e-6))}
    return out

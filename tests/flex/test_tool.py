"""The tool's payload on a structure (weld_robot.flex.tool) and its mass as a fitted parameter."""
import numpy as np
import pytest

from weld_robot.flex import linear_form
from weld_robot.flex.fit import fit_structure
from weld_robot.flex.generate import generate_structure
from weld_robot.flex.modal import natural_modes, pair_modes, torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.flex.pairing import MeasuredModes
from weld_robot.flex.parameters import apply_parameters, structure_parameter
from weld_robot.flex.tool import tool_mass_of, with_tool
from weld_robot.robot.dynamics import arm_dynamics
from weld_robot.robot.tool import Tool
from weld_robot.scenario.schema import BearingDefaults, DriveDefaults, Material

from conftest import ROOT

URDF = ROOT / "tests" / "data" / "six_r_arm.urdf"
MATERIAL = Material(youngs_modulus=7e10, shear_modulus=2.6e10, density=2700.0)
DEFAULTS = DriveDefaults(gear_ratio=100.0, rotor_inertia=1e-4, motor_damping=0.1, servo_stiffness=100.0,
                         reducer_stiffness=1e5, reducer_damping=50.0)
TOOL = Tool(2.0, (0.0, 0.0, 0.06), (0.008, 0.008, 0.002, 0.0, 0.0, 0.0), (0.0, 0.0, 0.15, 0.0, 0.0, 0.0))
Q = np.array([0.0, -1.2, 1.4, -1.8, -1.57, 0.0])


def tooled(tool=TOOL):
    dyn = arm_dynamics(URDF, "tool0", 9.81, DEFAULTS, tool=tool)
    return dyn, with_tool(generate_structure(dyn, MATERIAL, DEFAULTS, BearingDefaults()), dyn, tool)


def sag(dyn, structure, q=Q):
    """The torch's static gravity deflection (3,) m: T K^-1 M g."""
    model = FlexModel(dyn, structure)
    S = model.matrices(q)
    return S.torch_map[:3] @ np.linalg.solve(S.K, S.M @ model.gravity_field())


def test_the_sag_follows_the_tool_linearly():
    """Superposition: the sag at the TCP with a massless tool, the tool and twice the tool lie on
    one line."""
    d0 = sag(*tooled(Tool(0.0, tcp=TOOL.tcp)))
    d1 = sag(*tooled())
    d2 = sag(*tooled(TOOL.scaled(2.0)))
    np.testing.assert_allclose(d2 - d1, d1 - d0, rtol=1e-9, atol=1e-12)
    assert np.linalg.norm(d1) > 1.2 * np.linalg.norm(d0)
    assert tool_mass_of(tooled()[1]).mass == 2.0


def test_the_tool_mass_jacobian_is_the_finite_difference_one():
    dyn, s = tooled()
    p = structure_parameter("tool.mass", s)
    assert (p.nominal, p.lower, p.upper, p.unit) == (2.0, pytest.approx(0.4), pytest.approx(10.0), "kg")
    m = MeasuredModes("a", Q, [5.0, 12.0], True)
    problem = linear_form.FitProblem(dyn, s, [m], [p])
    x = np.array([3.1])
    r, J = problem.evaluate(x)

    def freqs(v):
        S = FlexModel(dyn, apply_parameters(s, [p], [v])[0]).matrices(Q)
        f, phi = natural_modes(S.M, S.K, 12)
        return f[pair_modes(f, torch_participation(phi, S.torch_map), m.frequencies_hz)]

    np.testing.assert_allclose(r, freqs(3.1) / m.frequencies_hz - 1, atol=1e-9)
    h = 3e-3                                         # truncation ~1e-6, round-off of the eigenvalues ~1e-6
    fd = (freqs(3.1 * np.exp(h)) - freqs(3.1 * np.exp(-h))) / (2 * h) / m.frequencies_hz
    np.testing.assert_allclose(J[:, 0], fd, rtol=2e-5, atol=1e-8)
    assert np.all(J[:, 0] < 0)                       # a heavier tool lowers every mode


def test_a_tool_half_again_as_heavy_is_recovered_with_its_sag():
    """A 'true' robot whose tool is 50 % heavier than the model's: its first two modes at two poses
    fitted with tool.mass free give the mass within 10 % and the sag within 2 %."""
    dyn, model_s = tooled()
    true_dyn, true_s = tooled(TOOL.scaled(1.5))
    poses = [Q, np.array([0.4, -0.9, 1.1, -1.5, -1.2, 0.3])]
    measured = []
    for i, q in enumerate(poses):
        S = FlexModel(true_dyn, true_s).matrices(q)
        f, phi = natural_modes(S.M, S.K, 12)
        seen = [k for k in np.argsort(f) if torch_participation(phi, S.torch_map)[k] >= 0.05][:2]
        measured.append(MeasuredModes(f"p{i}", q, f[seen], True))
    fit = fit_structure(dyn, model_s, measured, [structure_parameter("tool.mass", model_s)])
    assert fit.parameters[0].value == pytest.approx(3.0, rel=0.10)
    true_sag, fitted_sag = sag(true_dyn, true_s), sag(dyn, fit.structure)
    assert np.linalg.norm(fitted_sag - true_sag) <= 0.02 * np.linalg.norm(true_sag)

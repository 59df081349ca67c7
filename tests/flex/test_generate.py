"""A structure generated for an arm nobody here wrote (tests/data/six_r_arm.urdf)."""
import numpy as np
import pytest

from weld_robot.flex.generate import generate_structure
from weld_robot.flex.modal import base_influence, effective_mass, natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.robot.dynamics import arm_dynamics
from weld_robot.scenario.schema import BearingDefaults, DriveDefaults, Material

from conftest import ROOT

URDF = ROOT / "tests" / "data" / "six_r_arm.urdf"
MATERIAL = Material(youngs_modulus=7e10, shear_modulus=2.6e10, density=2700.0)
DEFAULTS = DriveDefaults(gear_ratio=100.0, rotor_inertia=1e-4, motor_damping=0.1, servo_stiffness=100.0,
                         reducer_stiffness=1e5, reducer_damping=50.0)


def build(urdf=URDF):
    dyn = arm_dynamics(urdf, "tool0", 9.81, DEFAULTS)
    return dyn, generate_structure(dyn, MATERIAL, DEFAULTS, BearingDefaults())


def test_the_generated_structure_carries_the_arms_moving_mass():
    """Under a unit base translation the structure moves every link's mass (the base's excluded)."""
    dyn, s = build()
    model = FlexModel(dyn, s)
    S = model.matrices(np.zeros(6))
    _, total = effective_mass(S.M, np.zeros((model.N, 0)), base_influence(model.n_nodes, model.N - 6 * model.n_nodes))
    moving = 3.7 + 8.4 + 2.3 + 1.2 + 1.2 + 0.2                       # the URDF's link masses
    np.testing.assert_allclose(total, moving, rtol=1e-12)
    assert len(s.beams) == 6 and len(s.joints) == 6 and all(j.drive is not None for j in s.joints)
    assert np.linalg.eigvalsh(S.M).min() > 0 and np.linalg.eigvalsh(S.K).min() > 0
    # the first natural frequency between two bounds that need no eigensolver: the Rayleigh
    # quotient of the static gravity deflection above it, and 1 / sqrt(trace(K^-1 M)) (the sum of
    # 1 / w_i^2 over all modes) below it; the gravity shape is close to the first mode here
    f, _ = natural_modes(S.M, S.K, 3)
    u = np.linalg.solve(S.K, S.M @ model.gravity_field())
    upper = np.sqrt(u @ S.K @ u / (u @ S.M @ u)) / (2 * np.pi)
    lower = 1 / np.sqrt(np.trace(np.linalg.solve(S.K, S.M))) / (2 * np.pi)
    assert lower <= f[0] <= upper * (1 + 1e-9) and f[0] >= 0.98 * upper
    assert f[0] < f[1] < f[2]


def test_a_beam_has_the_links_mass_for_the_material():
    dyn, s = build()
    upper = next(b for b in s.beams if b.link == "upper")
    A = np.pi / 4 * (upper.section.outer_diameter**2 - (upper.section.outer_diameter - 2 * upper.section.wall) ** 2)
    assert upper.density * A * upper.length == pytest.approx(8.4, rel=1e-12)
    assert upper.length == pytest.approx(np.hypot(0.425, 0.12), rel=1e-12)        # joint 2 to joint 3
    assert upper.section.wall == pytest.approx(0.1 * upper.section.outer_diameter)


def test_a_link_of_zero_length_is_a_lumped_mass(tmp_path):
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(URDF.read_text().replace('<origin xyz="0 0 -0.095"/>', '<origin xyz="0 0 0"/>'))
    dyn, s = build(urdf)
    assert "w2" not in {b.link for b in s.beams}
    lumped = [m for m in s.masses if m.node == "w2_a"]
    assert len(lumped) == 1 and lumped[0].mass == pytest.approx(1.2)


def test_drives_come_from_the_model_file_where_it_has_them(params):
    """The welding robot's SDF carries drake:gear_ratio and drake:rotor_inertia: they are used;
    a URDF without them takes the scenario's defaults."""
    from weld_robot.robot.sdf import DEFAULT_SDF
    dyn = arm_dynamics(DEFAULT_SDF, "torch_tip", 9.8062, DEFAULTS)
    np.testing.assert_allclose(dyn.ratio, params.gear_ratios)
    np.testing.assert_allclose(dyn.drives.rotor_inertia, params.rotor_inertias)
    _, s = build()
    assert all(j.drive.gear_ratio == 100.0 and j.drive.rotor_inertia == 1e-4 for j in s.joints)

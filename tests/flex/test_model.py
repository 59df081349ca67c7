import copy

import numpy as np
import pytest

from weld_robot.flex.modal import base_influence, effective_mass, natural_modes
from weld_robot.flex.model import FlexModel
from weld_robot.paper import TEST_POSE_DEG
from weld_robot.robot.params import validate

from conftest import P0, PF, random_configuration


@pytest.fixture(scope="module")
def model(dyn):
    return FlexModel(dyn)


def test_assembled_matrices(model):
    S = model.matrices(np.radians(TEST_POSE_DEG))
    assert S.M.shape == (model.N, model.N) == (132, 132)
    np.testing.assert_allclose(S.M, S.M.T, atol=1e-12)
    np.testing.assert_allclose(S.K, S.K.T, rtol=0, atol=1e-6 * np.abs(S.K).max())
    assert np.linalg.eigvalsh(S.M).min() > 0
    assert np.linalg.eigvalsh(S.K).min() > 0              # grounded: no rigid-body modes left
    c = np.linalg.eigvalsh(S.C)
    assert c.min() > -1e-9 * c.max()                      # damping dissipates


def test_total_mass_equals_the_robot(model, params):
    """Under a unit base translation the structure carries every link, the waist and the torch."""
    S = model.matrices(np.radians(TEST_POSE_DEG))
    _, total = effective_mass(S.M, np.zeros((model.N, 0)), base_influence(model.n_nodes, 6))
    L = params.links
    links = sum(getattr(L, n).mass for n in L.__dataclass_fields__)
    expected = links + params.geometry.waist_mass + params.geometry.torch_mass
    np.testing.assert_allclose(total, expected, rtol=1e-12)


def test_gravity_load_is_the_weight(model, params):
    S = model.matrices(np.radians(TEST_POSE_DEG))
    fz = S.load[2:6 * model.n_nodes:6].sum()
    _, total = effective_mass(S.M, np.zeros((model.N, 0)), base_influence(model.n_nodes, 6))
    assert fz == pytest.approx(-total[2] * params.gravity, rel=1e-12)


def test_rigid_accelerations_against_finite_differences(model, dyn, rng):
    q = random_configuration(rng, dyn, 0.5)
    v, a = rng.normal(size=6) * 0.2, rng.normal(size=6)
    h = 1e-5
    traj = lambda t: q + v * t + 0.5 * a * t * t
    pos = [model.node_positions(traj(s)) for s in (-h, 0.0, h)]
    acc = model.rigid_accelerations(q, v, a)
    for n in model.nodes:
        fd = (pos[2][n] - 2 * pos[1][n] + pos[0][n]) / h**2
        i = model.node_index[n]
        np.testing.assert_allclose(acc[i:i + 3], fd, atol=2e-4)


def test_frequencies_vary_continuously_with_q(model, params):
    q0, q1 = P0, PF
    prev = None
    for lam in np.linspace(0, 1, 11):
        S = model.matrices(q0 + lam * (q1 - q0))
        f, _ = natural_modes(S.M, S.K, 4)
        if prev is not None:
            assert np.all(np.abs(f - prev) / prev < 0.05)
        prev = f


def test_bad_section_data_is_refused(params):
    p = copy.deepcopy(params)
    p.flex.sections.rear_arm.wall = 0.2
    with pytest.raises(ValueError, match="flex.sections.rear_arm.wall = 0.2 exceeds the outer radius"):
        validate(p)
    p = copy.deepcopy(params)
    p.flex.youngs_modulus = -1.0
    with pytest.raises(ValueError, match="flex.youngs_modulus = -1.0 must be > 0"):
        validate(p)


def test_the_servo_reflected_to_the_joints_stores_the_rotors_spring_energy(model):
    """For any joint displacement dq each rotor turns by i (G dq)_k against its servo spring K_m:
    1/2 dq^T K_j dq is the springs' energy summed rotor by rotor (the parallelogram's third drive
    turns with q2 + q3), and the damping likewise dissipates sum C_m (i (G dq'))^2."""
    K_j, C_j = model.joint_servo()
    rng = np.random.default_rng(4)
    for dq in rng.normal(size=(5, K_j.shape[0])) * 1e-3:
        energy = dissipation = 0.0
        for k, d in enumerate(model.drives):
            turn = d.gear_ratio * float(model.G[k] @ dq)
            energy += 0.5 * d.servo_stiffness * turn ** 2
            dissipation += d.motor_damping * turn ** 2
        assert 0.5 * dq @ K_j @ dq == pytest.approx(energy, rel=1e-12)
        assert dq @ C_j @ dq == pytest.approx(dissipation, rel=1e-12)

"""The linear form of a structure in its parameters (weld_robot.flex.linear_form) against the
assembly, and its exact sensitivities against finite differences."""
import numpy as np
import pytest

from weld_robot.flex import linear_form
from weld_robot.flex.layout import weld_robot_structure
from weld_robot.flex.modal import natural_modes, pair_modes, torch_participation
from weld_robot.flex.model import FlexModel
from weld_robot.flex.pairing import MeasuredModes
from weld_robot.flex.parameters import apply_parameters, structure_parameter

POSES = [np.radians([0.0, 90.0, 0.0, 0.0, 0.0, 0.0]), np.radians([5.0, 45.0, 12.0, 15.0, -67.0, 0.0])]
NAMES = ["drive 2", "servo 4", "reducer 1", "beam forearm", "bearing pin_N+pin_M translation", "bearing elbow tilt"]


@pytest.fixture(scope="module")
def structure(params):
    return weld_robot_structure(params)


def values_in_bounds(rng, parameters):
    """Values drawn log-uniformly in the middle half of each parameter's bounds."""
    return np.array([np.exp(np.log(p.lower) + rng.uniform(0.25, 0.75) * np.log(p.upper / p.lower)) for p in parameters])


def test_the_linear_form_is_the_assembly(dyn, structure, rng):
    """K0 + sum_j p_j dK_j at values the structure never had equals FlexModel's assembly of the
    structure with those values (and M is untouched)."""
    parameters = [structure_parameter(n, structure) for n in NAMES]
    p = values_in_bounds(rng, parameters)
    changed, fields = apply_parameters(structure, parameters, p)
    assert fields["joints[2].drive.servo_stiffness"] == pytest.approx(50.0 * p[0])      # a scale multiplies
    assert fields["joints[2].drive.reducer_stiffness"] == pytest.approx(1.8e5 * p[0])
    assert fields["joints[4].bearing.stiffness_translation"] == p[4]                    # a bearing replaces
    for q in POSES:
        M0, K0, dK, dM, _ = linear_form._parts(dyn, structure, parameters, q)
        S = FlexModel(dyn, changed).matrices(q)
        K = K0 + np.tensordot(p, dK, axes=1)
        assert np.abs(K - S.K).max() <= 1e-11 * np.abs(S.K).max()
        assert not dM.any()                       # stiffness parameters leave M alone
        np.testing.assert_array_equal(M0, S.M)


def reassembled(dyn, structure, parameters, p, m):
    """The paired frequencies of the structure with values p, assembled anew (FlexModel,
    natural_modes, pair_modes)."""
    S = FlexModel(dyn, apply_parameters(structure, parameters, p)[0]).matrices(m.q)
    f, phi = natural_modes(S.M, S.K, 12)
    return f[pair_modes(f, torch_participation(phi, S.torch_map), m.frequencies_hz)]


def test_the_exact_jacobian_is_the_finite_difference_one(dyn, structure, rng):
    """The linear form's frequencies and d (f / f_measured) / d ln p against frequencies assembled
    anew (to 1e-7, their round-off: the low modes' eigenvalues are 1e-6 of K's largest entries)
    and their central differences (ln p +- 3e-3; to 2e-3 relative and 1e-5, the truncation where
    a mode is near a crossing and the round-off)."""
    parameters = [structure_parameter(n, structure) for n in NAMES]
    measured = [MeasuredModes("a", POSES[0], [6.836, 15.625, 23.438], True),
                MeasuredModes("b", POSES[1], [5.0, 16.0, 17.0], True)]
    problem = linear_form.FitProblem(dyn, structure, measured, parameters)
    p = values_in_bounds(rng, parameters)
    r, J = problem.evaluate(p)
    f = np.concatenate([reassembled(dyn, structure, parameters, p, m) for m in measured])
    target = np.concatenate([m.frequencies_hz for m in measured])
    np.testing.assert_allclose(r, f / target - 1, rtol=0, atol=1e-7)
    h = 3e-3
    for j in range(len(parameters)):
        up, down = p.copy(), p.copy()
        up[j] *= np.exp(h)
        down[j] *= np.exp(-h)
        fd = (np.concatenate([reassembled(dyn, structure, parameters, up, m) for m in measured])
              - np.concatenate([reassembled(dyn, structure, parameters, down, m) for m in measured])) / (2 * h) / target
        np.testing.assert_allclose(J[:, j], fd, rtol=2e-3, atol=1e-5)

"""Calibration of any structure (weld_robot.flex.fit): the linear form against the assembly, the
exact sensitivities against finite differences, the pairing by direction, the parameters' names
and the counts refused."""
import numpy as np
import pytest

from weld_robot.flex import fit
from weld_robot.flex.fit import (MeasuredModes, apply_parameters, candidate_parameters, check_disjoint,
                                 fit_structure, pair_measured, parameter_syntax, structure_parameter)
from weld_robot.flex.layout import weld_robot_structure
from weld_robot.flex.modal import natural_modes, pair_modes, torch_participation
from weld_robot.flex.model import FlexModel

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
        M, K0, dK, _ = fit._parts(dyn, structure, parameters, q)
        S = FlexModel(dyn, changed).matrices(q)
        K = K0 + np.tensordot(p, dK, axes=1)
        assert np.abs(K - S.K).max() <= 1e-11 * np.abs(S.K).max()
        np.testing.assert_array_equal(M, S.M)


def reassembled(dyn, structure, parameters, p, m):
    """The paired frequencies of the structure with values p, assembled anew (FlexModel,
    natural_modes, pair_modes)."""
    S = FlexModel(dyn, apply_parameters(structure, parameters, p)[0]).matrices(m.q)
    f, phi = natural_modes(S.M, S.K, 12)
    return f[pair_modes(f, torch_participation(phi, S.torch_map), m.frequencies_hz)]


def test_the_exact_jacobian_is_the_finite_difference_one(dyn, structure, rng):
    """The linear form's frequencies and d (f / f_measured) / d ln p against frequencies assembled
    anew (to their round-off, 1e-8: the low modes' eigenvalues are 1e-6 of K's largest entries)
    and their central differences (ln p +- 3e-3: truncation up to 5e-4 relative where a mode is
    near a crossing, round-off 5e-6)."""
    parameters = [structure_parameter(n, structure) for n in NAMES]
    measured = [MeasuredModes("a", POSES[0], [6.836, 15.625, 23.438], True),
                MeasuredModes("b", POSES[1], [5.0, 16.0, 17.0], True)]
    problem = fit._Problem(dyn, structure, measured, parameters)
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


def test_pairing_by_direction():
    """Two model modes close in frequency: the measured directions, not the order, pair them; a
    mode the measurement lacks costs nothing; an unseen mode is never paired."""
    freqs = np.array([10.0, 10.5, 12.0, 30.0])
    part = np.array([1.0, 0.8, 0.01, 0.5])
    shapes = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    swapped = MeasuredModes("m", np.zeros(6), [10.2, 10.3], True, directions=[[0, 1, 0], [1, 0.1, 0]])
    idx, mac = pair_measured(freqs, part, shapes, swapped)
    assert idx == [1, 0] and mac == pytest.approx([1.0, 1 / 1.01])
    missing = MeasuredModes("m", np.zeros(6), [11.9, 29.0], True, directions=[[0, 1, 0], [0, 0, 1]])
    assert pair_measured(freqs, part, shapes, missing)[0] == [1, 3]      # not mode 2: unseen at the torch
    in_order = MeasuredModes("m", np.zeros(6), [10.2, 10.3], True)
    assert pair_measured(freqs, part, shapes, in_order) == ([0, 1], None)


@pytest.mark.parametrize("name, message", [
    ("drive", "'drive' is not a parameter; one of 'drive K'"),
    ("drive 0", "'drive 0' is not a parameter"),
    ("beam", "'beam' is not a parameter"),
    ("bearing pin_N stiffness", "is not a parameter"),
    ("bearing pin_N+pin_N tilt", "is not a parameter"),
    ("reducer 7", "'reducer 7': the structure has no motor 7 (its drives: motors 1, 2, 3, 4, 5, 6)"),
    ("beam femur", "'beam femur': the structure has no beam of link 'femur' (links: rear_arm,"),
    ("bearing pin_N+pin_Q translation", "the structure has no joint 'pin_Q' (joints: joint_1,"),
])
def test_a_bad_parameter_is_refused_by_name(structure, name, message):
    with pytest.raises(ValueError) as err:
        structure_parameter(name, structure)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_parameters_and_their_bounds(structure):
    assert parameter_syntax("bearing pin_N+pin_M tilt") == ("tilt", ("pin_N", "pin_M"))
    p = structure_parameter("bearing pin_N+pin_M translation", structure)
    assert (p.nominal, p.lower, p.upper, p.unit) == (569490.0, 1e5, 1e9, "N/m")
    assert structure_parameter("servo 3", structure).nominal == 1.0
    names = [c.name for c in candidate_parameters(structure)]
    assert names[:6] == [f"drive {k}" for k in range(1, 7)] and "beam wrist" in names
    assert "bearing joint_1 tilt" in names and "bearing pin_F translation" in names
    with pytest.raises(ValueError, match="'drive 2' and 'reducer 2' both set the reducer of 2"):
        check_disjoint([structure_parameter("drive 2", structure), structure_parameter("reducer 2", structure)])
    with pytest.raises(ValueError, match="both set the translation of pin_M"):
        check_disjoint([structure_parameter(n, structure) for n in ("bearing pin_N+pin_M translation",
                                                                     "bearing pin_M translation")])


def test_too_many_parameters_are_refused(dyn, structure):
    """More parameters than fitted frequencies, or as many with nothing to predict."""
    m = MeasuredModes("Table 4", POSES[0], [6.836, 15.625], True)
    two = [structure_parameter(n, structure) for n in ("drive 2", "drive 3")]
    with pytest.raises(ValueError, match="2 parameters for 2 fitted frequencies: fewer parameters"):
        fit_structure(dyn, structure, [m], two)
    with pytest.raises(ValueError, match="3 parameters for 2 fitted"):
        fit_structure(dyn, structure, [m], two + [structure_parameter("drive 1", structure)])
    held = MeasuredModes("Table 4", POSES[0], [6.836, 15.625], False)
    with pytest.raises(ValueError, match="every measured mode is held out"):
        fit_structure(dyn, structure, [held], two)

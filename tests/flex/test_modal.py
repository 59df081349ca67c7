"""Modal analysis: pairing as a hammer test at the torch would, energy shares, effective mass."""
import copy

import numpy as np
import pytest

from weld_robot import paper
from weld_robot.flex.calibration import paired_frequencies
from weld_robot.flex.modal import (VISIBLE, base_influence, effective_mass, energy_shares, hammer_test,
                                   natural_modes, pair_modes, torch_participation)
from weld_robot.flex.model import FlexModel

Q_TEST = np.radians(paper.TEST_POSE_DEG)


@pytest.fixture(scope="module")
def model(dyn):
    return FlexModel(dyn)


def test_a_rotor_only_mode_is_listed_but_never_paired(dyn, params):
    """Drive 4's servo softened so that its rotor rings at ~10 Hz, between Table 4's f1 and f2
    (at this pose the torch sits on the forearm's roll axis, so that rotor moves no torch): the
    torch barely sees the mode, and the pairing keeps the same structural modes."""
    soft = copy.deepcopy(params)
    d = soft.drives[3]
    d.servo_stiffness = d.rotor_inertia * (2 * np.pi * 10.0) ** 2
    before, after = paired_frequencies(dyn, params), paired_frequencies(dyn, soft)
    f, part = after["frequencies_hz"], after["participation"]
    rotor = int(np.argmin(np.abs(f - 10.0)))
    assert abs(f[rotor] - 10.0) < 0.3 and part[rotor] < VISIBLE
    assert rotor not in after["paired"]
    np.testing.assert_allclose(after["paired_hz"], before["paired_hz"], rtol=0.01)
    assert f[after["paired"][0]] < f[rotor] < f[after["paired"][1]]        # it does sit in between


def test_pairing_refuses_too_few_visible_modes():
    with pytest.raises(ValueError, match="only 1 of the modes are seen at the torch; 2 targets"):
        pair_modes(np.array([5.0, 9.0]), np.array([1.0, 0.001]), [5.0, 9.0])


def test_energy_shares_name_what_dominates(model):
    S = model.matrices(Q_TEST)
    f, phi = natural_modes(S.M, S.K, 6)
    stiff, mass = model.parts(Q_TEST)
    np.testing.assert_allclose(sum(stiff.values()), S.K, atol=1e-9 * np.abs(S.K).max())
    np.testing.assert_allclose(sum(mass.values()), S.M, atol=1e-12 * np.abs(S.M).max())
    strain = energy_shares(phi, stiff)
    for shares in strain:
        assert sum(shares.values()) == pytest.approx(1.0)
    rotor = int(np.argmin(np.abs(f - np.sqrt(50 / 2.5e-3) / (2 * np.pi))))   # drive 4's rotor, sqrt(K_m / I_m)
    assert strain[rotor]["servo 4"] > 0.99


def test_effective_masses_over_all_modes_sum_to_the_mass(model):
    """Completeness: summed over every mode, (phi^T M r)^2 is r^T M r for each direction."""
    S = model.matrices(Q_TEST)
    f, phi = natural_modes(S.M, S.K, model.N)
    m_eff, m_tot = effective_mass(S.M, phi, base_influence(model.n_nodes, model.N - 6 * model.n_nodes))
    np.testing.assert_allclose(m_eff.sum(axis=0), m_tot, rtol=1e-8)


def test_hammer_peaks_sit_at_the_modes_the_torch_sees(model):
    S = model.matrices(Q_TEST)
    f, phi = natural_modes(S.M, S.K, 6)
    part = torch_participation(phi, S.torch_map)
    peaks = np.array(hammer_test(S.M, S.C, S.K, S.torch_map, duration=10.0)["peaks_hz"])
    for i in pair_modes(f, part, paper.TABLE4_EXPERIMENT_HZ):
        assert np.min(np.abs(peaks - f[i])) / f[i] < 0.02

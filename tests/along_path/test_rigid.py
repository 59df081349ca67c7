"""The drives sampled along a batch of laws, independently of the structure's pieces."""
import numpy as np
import pytest

from weld_robot.along_path.rigid import drive_samples
from weld_robot.trajectory.batch import LawBatch
from weld_robot.trajectory.double_s import DoubleS

FAST, PAPER = (0.4, 4.0, 40.0), (0.035, 0.036, 0.016)     # m/s, m/s^2, m/s^3


def brute_force(rigid, law, dt: float = 1e-4):
    """The rigid motion every ``dt`` s from the law's own evaluation: t (K,), motion (K, 5, n)."""
    t = np.linspace(0.0, law.duration, int(np.ceil(law.duration / dt)) + 1)
    s, sd, sdd = (np.array([float(law.evaluate(x)[k]) for x in t]) for k in range(3))
    return t, rigid.motion_array(s, sd, sdd)


@pytest.fixture(scope="module")
def laws(paper_plan):
    length = paper_plan.tables.rigid.s[-1]
    return [DoubleS(0.0, length, *FAST), DoubleS(0.0, length, *PAPER)]


def test_the_samples_hold_every_breakpoint_from_both_sides(paper_plan, laws):
    """Sorted times in [0, T] of each law, no further apart than the spacing, every breakpoint
    twice; the motion at a time is the law's own (its path state from ``evaluate``), and at a
    breakpoint's two copies the path acceleration of the piece before and of the piece after."""
    rigid = paper_plan.tables.rigid
    t, motion = drive_samples(rigid, LawBatch(laws), 0.04)
    for c, law in enumerate(laws):
        tc = t[c]
        assert np.all(np.diff(tc) >= 0) and tc[0] == 0 and tc[-1] == pytest.approx(law.duration, abs=1e-12)
        assert np.diff(tc).max() <= 0.04 + 1e-12
        for b in LawBatch([law]).breaks[0]:
            if np.isfinite(b):
                assert np.count_nonzero(np.abs(tc - b) < 1e-12) >= 2
        inner = np.flatnonzero(np.diff(tc) > 1e-12)[1:]        # samples not at a breakpoint
        inner = inner[np.diff(tc)[inner - 1] > 1e-12]
        state = np.array([[float(v) for v in law.evaluate(x)[:3]] for x in tc[inner]])
        np.testing.assert_allclose(motion[c, inner], rigid.motion_array(*state.T), rtol=1e-9, atol=1e-12)
        # a jerk switch of the dual-S: its two sides take the path acceleration from either piece,
        # which agree (the acceleration is continuous); a trapezoid's would jump
        for b in LawBatch([law]).starts[0, 1:]:
            if not np.isfinite(b) or b >= law.duration:
                continue
            k = np.flatnonzero(np.abs(tc - b) < 1e-12)[:2]
            before = rigid.motion_array(*(np.array([float(v)]) for v in law.evaluate(b - 1e-10)[:3]))[0, 2]
            np.testing.assert_allclose(motion[c, k[0], 2], before, rtol=1e-6, atol=1e-12)


@pytest.mark.parametrize("limits, energy_tol", [(FAST, 1e-3), pytest.param(PAPER, 1e-5, marks=pytest.mark.slow)])
def test_energy_and_peaks_against_a_tenth_of_a_millisecond(paper_plan, limits, energy_tol):
    """The drives' energy int |P| dt (Eq 56) by the trapezoid of the samples, 40 ms apart and 16
    to a law piece, against the trapezoid every 0.1 ms: within 1e-3 fast, 1e-5 in the paper's
    bounds.  The peak joint acceleration is at least the fine sampling's (it peaks at the
    breakpoints, which are sampled exactly, and the fine sampling falls up to 0.05 ms beside
    them); the peak joint speed and motor torque, which peak within pieces, within 0.1 % of the
    fine sampling's."""
    rigid = paper_plan.tables.rigid
    law = DoubleS(0.0, rigid.s[-1], *limits)
    t, motion = drive_samples(rigid, LawBatch([law]), 0.04)
    tf, fine = brute_force(rigid, law)
    energy = np.trapezoid(np.abs(motion[0, :, 4]), t[0], axis=0).sum()
    reference = np.trapezoid(np.abs(fine[:, 4]), tf, axis=0).sum()
    assert energy == pytest.approx(reference, rel=energy_tol)
    peak = {k: (np.abs(motion[0, :, k]).max(axis=0), np.abs(fine[:, k]).max(axis=0)) for k in (1, 2, 3)}
    assert np.all(peak[2][0] >= peak[2][1] * (1 - 1e-9))
    for k in (1, 3):
        np.testing.assert_allclose(*peak[k], rtol=1e-3)


@pytest.mark.parametrize("spacing, per_piece", [(0.0, 16), (-0.04, 16), (np.nan, 16), (0.04, 0)])
def test_a_bad_sampling_is_refused_by_value(paper_plan, laws, spacing, per_piece):
    with pytest.raises(ValueError, match="spacing"):
        drive_samples(paper_plan.tables.rigid, LawBatch(laws), spacing, per_piece)

"""The pairing of measured with model modes (weld_robot.flex.pairing): by direction when the
measurement has them, else in order."""
import numpy as np
import pytest

from weld_robot.flex.pairing import MeasuredModes, pair_measured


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

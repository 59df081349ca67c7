"""Rest-to-rest timing laws in closed form, plain numpy: the quintic polynomial (the paper's
comparison law) and the trapezoidal velocity."""
from __future__ import annotations

import math

import numpy as np

from weld_robot.trajectory.profile import PiecewiseProfile, _check_finite, _check_positive


class Quintic(PiecewiseProfile):
    """Fifth-order polynomial from q0 to q1 in ``duration`` s, zero boundary velocity and
    acceleration (the paper's comparison law, Sec 5.2)."""

    def __init__(self, q0: float, q1: float, duration: float) -> None:
        _check_finite(q0=q0, q1=q1)
        _check_positive(duration=duration)
        self.q0, self.q1 = float(q0), float(q1)
        T, h = float(duration), float(q1 - q0)
        self.breaks = np.array([0.0, T])
        self.coeffs = np.array([[q0, 0.0, 0.0, 10 * h / T**3, -15 * h / T**4, 6 * h / T**5]])


class Trapezoid(PiecewiseProfile):
    """Trapezoidal velocity (bang-coast-bang acceleration) rest to rest; triangular when v_max
    is not reached.  Infinite jerk at the switches: ``evaluate`` reports 0 there."""

    def __init__(self, q0: float, q1: float, v_max: float, a_max: float) -> None:
        _check_positive(v_max=v_max, a_max=a_max)
        _check_finite(q0=q0, q1=q1)
        self.q0, self.q1 = float(q0), float(q1)
        sigma = 1.0 if q1 >= q0 else -1.0
        h = abs(q1 - q0)
        Ta = v_max / a_max
        if h < v_max * Ta:                       # triangular
            Ta = math.sqrt(h / a_max)
            Tv = 0.0
        else:
            Tv = h / v_max - Ta
        vp = a_max * Ta
        breaks = np.cumsum([0.0, Ta, Tv, Ta])
        c = [[0.0, 0.0, a_max / 2], [a_max * Ta**2 / 2, vp, 0.0], [h - a_max * Ta**2 / 2, vp, -a_max / 2]]
        keep = np.diff(breaks) > 0
        self.breaks = np.r_[0.0, breaks[1:][keep]] if keep.any() else np.array([0.0, 0.0])
        coeffs = sigma * np.array(c)[keep] if keep.any() else np.zeros((1, 3))
        coeffs[:, 0] += self.q0
        self.coeffs = coeffs
        self.Ta, self.Tv = Ta, Tv

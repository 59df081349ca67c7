"""A model that is wrong by a frequency error: the plan on the structure with every natural
frequency scaled by (1 + e), for frequency errors e spread evenly over [-band, +band] (every
stiffness scaled by (1 + e)^2; the Ritz basis and the rigid tables reused), as input-shaping
practice measures a law's insensitivity (Singer & Seering).  The robust objective and the
insensitivity study read the worst case over the band."""
from __future__ import annotations

import numpy as np

from weld_robot.evaluation.plan import Plan, with_stiffness_scaled


def frequency_errors(band: float, points: int = 5) -> np.ndarray:
    """The frequency errors (points,) evenly over [-band, +band] (0 among them for an odd count);
    ValueError for a band outside (0, 0.5) or fewer than 3 points."""
    if not (np.isfinite(band) and 0 < band < 0.5) or points < 3:
        raise ValueError(f"uncertainty band = {band}, points = {points}: 0 < band < 0.5 and points >= 3 expected")
    return np.linspace(-band, band, points)


def scaled_plans(plan: Plan, errors: np.ndarray) -> list[Plan]:
    """``plan``'s structure with every frequency times (1 + e), one plan per error e."""
    return [plan if e == 0 else with_stiffness_scaled(plan, (1.0 + float(e)) ** 2) for e in errors]

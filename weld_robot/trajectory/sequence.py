"""Laws one after another: rest-to-rest laws joined end to end, with rests between them, as one
law (plain numpy).

A weld program's motions follow each other with the robot at rest between them (an air move, the
wait before the approach, the approach); along a joined path
(:class:`weld_robot.trajectory.joint_path.JoinedPath`) one :class:`Sequence` times them all.  A
law delayed by a rest first (:func:`delayed`) is the same motion later: a batch of laws delayed so
that they all end at one instant leaves every candidate's state at its own stop at that instant.
"""
from __future__ import annotations

import numpy as np

from weld_robot.trajectory.profile import PiecewiseProfile


class Sequence(PiecewiseProfile):
    """The laws in turn, each shifted in position to start where the last ended and in time to
    start after it and the rest before it.

    Args:
        laws: rest-to-rest laws (v0 = v1 = 0).
        rests: s, the rest before each law (default none); a rest of 0 joins two laws directly.
    Raises:
        ValueError: no laws, a law that does not start and end at rest, a negative rest or one
            rest too many or too few.
    """

    def __init__(self, laws: list[PiecewiseProfile], rests=None) -> None:
        if not laws:
            raise ValueError("a sequence needs at least one law")
        rests = np.zeros(len(laws)) if rests is None else np.asarray(rests, float)
        if rests.shape != (len(laws),) or not np.all(np.isfinite(rests)) or np.any(rests < 0):
            raise ValueError(f"rests = {rests.tolist()} s: one finite value >= 0 per law ({len(laws)}) expected")
        for k, law in enumerate(laws):
            if law.v0 != 0.0 or law.v1 != 0.0:
                raise ValueError(f"law {k} runs from {law.v0} to {law.v1}: a sequence joins rest-to-rest laws")
        degree = max(law.coeffs.shape[1] for law in laws)
        breaks, coeffs = [0.0], []
        q = float(laws[0].q0)
        for law, rest in zip(laws, rests):
            if rest > 0:
                coeffs.append(np.r_[q, np.zeros(degree - 1)])
                breaks.append(breaks[-1] + rest)
            shift = q - law.q0
            t0 = breaks[-1] - law.breaks[0]
            for c, b in zip(law.coeffs, law.breaks[1:]):
                if b - law.breaks[0] <= 0 and len(law.coeffs) > 1:
                    continue
                row = np.zeros(degree)
                row[:len(c)] = c
                row[0] += shift
                coeffs.append(row)
                breaks.append(t0 + b)
            q = float(law.q1 + shift)
        self.laws = list(laws)
        self.q0, self.q1, self.v0, self.v1 = float(laws[0].q0), q, 0.0, 0.0
        self.breaks, self.coeffs = np.array(breaks), np.array(coeffs)


def delayed(law: PiecewiseProfile, delay: float) -> PiecewiseProfile:
    """``law`` after a rest of ``delay`` s (the law itself when the delay is 0)."""
    if not delay > 0:
        return law
    return Sequence([law], [delay])

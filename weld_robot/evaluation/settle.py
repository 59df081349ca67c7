"""When the torch is settled on a seam's start, and how far from it the arc strikes (plain numpy).

After an air move and the approach, the torch's position minus the seam's start is

    e(tau) = e_s + r_approach(tau) + r_air(tau + T_approach),   tau >= 0 from the approach's stop,

e_s the static error the compensation leaves at the start (the sag minus the commanded
correction), r the ringing each move leaves at its stop in closed form
(:class:`weld_robot.along_path.free_decay.FreeResponse`), the air move's frozen at the pose where it
stopped (the approach start, a few centimetres away: the structure barely changes over it; the
reference diagram checks the sum, :mod:`weld_robot.studies.program_reference`).

* The **settle wait** is the settling time of |e| to the weld's tolerance
  (:func:`weld_robot.evaluation.weld_quality.settling_time`'s definition: from the approach's stop to the
  last instant |e| exceeds it), on a 1 ms grid up to the instant from which a bound on |e| (the
  static error plus each mode's amplitude decaying at its own rate) stays within the tolerance,
  linearly interpolated between samples.  Infinite when the static error alone exceeds it.
* The **arc-on error** is the largest |e| over the window after the arc strikes (one period of
  the first mode, or the dwell at the start when longer): the ringing's envelope there, whatever
  its phase.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np

from weld_robot.along_path.free_decay import FreeResponse

STEP = 1e-3          # s, the grid |e| is evaluated on
HORIZON = 30.0       # s: a wait longer than this counts as never settling


@dc.dataclass(frozen=True)
class Settle:
    """Per candidate: the wait (N,) s from the approach's stop until the torch stays within the
    tolerance (inf: it does not within ``HORIZON``), the arc-on error (N,) mm, and |e| (N, K) mm
    on the grid ``tau`` (K,) s that found them."""
    wait: np.ndarray
    arc_on_mm: np.ndarray
    tau: np.ndarray
    distance_mm: np.ndarray


def settle(static: np.ndarray, responses: list[tuple[FreeResponse, float]], tolerance_mm: float,
           window: float, step: float = STEP, horizon: float = HORIZON) -> Settle:
    """The settle wait and arc-on error (module docstring) of e = ``static`` (3,) m plus each
    response at its time offset (s; a response of one candidate is shared by all).  ``window``
    (s): the arc-on error's window after the arc strikes."""
    tol = tolerance_mm * 1e-3
    count = max(r.count for r, _ in responses)
    static = np.asarray(static, float)
    floor = float(np.linalg.norm(static))
    if floor >= tol:
        inf = np.full(count, np.inf)
        return Settle(inf, inf, np.zeros(0), np.zeros((count, 0)))
    coarse = np.linspace(0.0, horizon, 601)
    bound = floor + sum(np.broadcast_to(r.bound(coarse + offset), (count, len(coarse))) for r, offset in responses)
    inside = bound < tol
    settled = inside.any(axis=1)
    first = np.where(settled, np.argmax(inside, axis=1), len(coarse) - 1)
    reach = float(coarse[first].max()) + window + step
    tau = np.arange(0.0, reach + step, step)
    e = static + sum(np.broadcast_to(r.at(tau + offset), (count, len(tau), 3)) for r, offset in responses)
    d = np.linalg.norm(e, axis=2) * 1e3                                  # (N, K) mm
    over = d > tolerance_mm
    anywhere = over.any(axis=1)
    k = np.where(anywhere, len(tau) - 1 - np.argmax(over[:, ::-1], axis=1), -1)   # the last sample above
    wait = np.zeros(count)
    rows = np.flatnonzero(anywhere)
    kk = np.minimum(k[rows], len(tau) - 2)
    d0, d1 = d[rows, kk], d[rows, kk + 1]
    wait[rows] = tau[kk] + (d0 - tolerance_mm) / np.where(d0 > d1, d0 - d1, 1.0) * step
    wait[~settled] = np.inf
    span = int(round(window / step))
    arc_on = np.full(count, np.inf)
    for c in np.flatnonzero(settled):
        start = k[c] + 1
        arc_on[c] = max(float(d[c, start:start + span + 1].max()) if start < len(tau) else 0.0,
                        tolerance_mm if anywhere[c] else 0.0)
    return Settle(wait, arc_on, tau, d)

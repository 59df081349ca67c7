"""Modes measured at a configuration, and their pairing with a model's modes as a hammer test at
the torch sees them.

A table of frequencies is paired in ascending order with the modes whose torch translation is at
least 5 % of the largest (:func:`weld_robot.flex.modal.pair_modes`).  When the measurement gives
each mode's direction at the torch (a recording does), the pairing is the assignment
(``scipy.optimize.linear_sum_assignment``) among those modes that minimises
``sum |ln(f_measured / f_model)| + (1 - MAC)``, MAC the squared cosine between the measured
direction and the model's torch translation in the sensor's axes; a mode missing from the
measurement then costs nothing.  The fit (weld_robot.flex.linear_form) re-makes the pairs at every
evaluation.
"""
from __future__ import annotations

import dataclasses as dc

import numpy as np
from scipy.optimize import linear_sum_assignment

from weld_robot.flex.modal import VISIBLE, pair_modes


@dc.dataclass(frozen=True, eq=False)
class MeasuredModes:
    """Modes measured at one configuration.

    ``label``: where they come from (``modes[0]``, ``recordings[1]``), mode k is ``label`` /
    ``k``; ``q`` (n,) rad; ``frequencies_hz`` (k,) Hz, increasing when there are no directions;
    ``fitted`` (k,) bool: in the fit, else only predicted; ``damping_ratios`` (k,) or None;
    ``directions`` (k, 3) unit vectors of each mode's acceleration at the torch in the sensor's
    axes, or None; ``sensor_rotation`` (3, 3): the sensor's axes in the world frame (columns).
    """
    label: str
    q: np.ndarray
    frequencies_hz: np.ndarray
    fitted: np.ndarray
    damping_ratios: np.ndarray | None = None
    directions: np.ndarray | None = None
    sensor_rotation: np.ndarray = dc.field(default_factory=lambda: np.eye(3))

    def __post_init__(self) -> None:
        f = np.asarray(self.frequencies_hz, float)
        object.__setattr__(self, "q", np.asarray(self.q, float))
        object.__setattr__(self, "frequencies_hz", f)
        object.__setattr__(self, "fitted", np.broadcast_to(np.asarray(self.fitted, bool), f.shape).copy())
        if self.directions is not None:
            d = np.asarray(self.directions, float).reshape(f.size, 3)
            object.__setattr__(self, "directions", d / np.linalg.norm(d, axis=1, keepdims=True))
        if not (f.ndim == 1 and f.size and np.all(f > 0)):
            raise ValueError(f"{self.label}: frequencies {f.tolist()} Hz; one or more, each > 0, expected")
        if self.directions is None and np.any(np.diff(f) <= 0):
            raise ValueError(f"{self.label}: frequencies {f.tolist()} Hz must increase (they are paired "
                             "in order with the modes the torch sees)")


def pair_measured(freqs: np.ndarray, participation: np.ndarray, shapes: np.ndarray,
                  m: MeasuredModes) -> tuple[list[int], np.ndarray | None]:
    """The model mode paired with each measured mode, and the MAC of each pair (None without
    directions).  ``freqs`` (k,) Hz, ``participation`` (k,), ``shapes`` (3, k): each mode's
    torch translation in the sensor's axes.  See the module docstring."""
    if m.directions is None:
        return pair_modes(freqs, participation, m.frequencies_hz), None
    seen = [int(i) for i in np.argsort(freqs) if participation[i] >= VISIBLE]
    if len(seen) < m.frequencies_hz.size:
        raise ValueError(f"only {len(seen)} of the modes are seen at the torch; {m.frequencies_hz.size} measured")
    u = shapes[:, seen]
    mac = (m.directions @ u) ** 2 / np.maximum((u * u).sum(axis=0), np.finfo(float).tiny)
    cost = np.abs(np.log(m.frequencies_hz[:, None] / np.maximum(freqs[seen][None, :], 1e-12))) + (1.0 - mac)
    rows, cols = linear_sum_assignment(cost)
    idx = [seen[c] for _, c in sorted(zip(rows, cols))]
    return idx, np.array([mac[r, c] for r, c in sorted(zip(rows, cols))])

"""The hypervolume by brute force, for tests: independent of pymoo's and moocore's algorithms."""
import itertools

import numpy as np


def dominated_volume(F: np.ndarray, ref: np.ndarray) -> float:
    """The volume of the region that the points F (m, d) dominate up to the reference point ref
    (d,) (minimisation), by cutting the box into the cells that the points' coordinates define
    and counting each cell whose lower corner a point dominates.  O(m^d) cells: small fronts."""
    F = np.atleast_2d(np.asarray(F, float))
    ref = np.asarray(ref, float)
    F = F[np.all(F < ref, axis=1)]
    if len(F) == 0:
        return 0.0
    axes = [np.unique(np.r_[F[:, k], ref[k]]) for k in range(len(ref))]
    vol = 0.0
    for idx in itertools.product(*(range(len(a) - 1) for a in axes)):
        corner = np.array([a[i] for a, i in zip(axes, idx)])
        if np.any(np.all(F <= corner, axis=1)):
            vol += float(np.prod([a[i + 1] - a[i] for a, i in zip(axes, idx)]))
    return vol


def frame_hypervolume(F: np.ndarray, ideal, nadir, reference: float = 1.1) -> float:
    """The hypervolume of F in a frame: scaled to [0, 1] between ideal and nadir (an objective of
    no range scaled by 1), reference point ``reference`` in every objective."""
    lo, hi = np.asarray(ideal, float), np.asarray(nadir, float)
    hi = np.where(hi > lo, hi, lo + 1.0)
    return dominated_volume((np.atleast_2d(F) - lo) / (hi - lo), np.full(len(lo), reference))

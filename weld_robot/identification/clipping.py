"""Clipping: a recording whose sensor or amplifier saturated is refused, not read.

A clipped axis holds its extreme value, exactly, on runs of consecutive samples (flat tops): the
converter's full-scale code.  An axis is clipped when ``CLIP_RUN`` or more consecutive samples sit
at its largest or smallest value (to ``FLAT`` of its range) and that value lies well away from
the axis's median (``AWAY`` of the range: a quiet stretch before the tap is not a flat top).
A free decay's peaks never repeat so: between two samples a sinusoid sampled at rate fs moves by
about 1 - cos(2 pi f / fs) of its amplitude near a peak, far above a 16-bit converter's step.
"""
from __future__ import annotations

import numpy as np

CLIP_RUN = 3          # consecutive samples at the extreme value that make a flat top
FLAT = 1e-9           # of the axis's range: "at" the extreme value
AWAY = 0.25           # of the axis's range: how far from the median a flat top must be


def clipped_axes(acc: np.ndarray) -> list[tuple[int, float, int]]:
    """(axis, the clipped value m/s^2, samples at it) of every clipped axis of acc (m, 3)."""
    out = []
    for c in range(acc.shape[1]):
        x = acc[:, c]
        span = float(x.max() - x.min())
        if not span > 0:
            continue
        med = float(np.median(x))
        for v in (float(x.max()), float(x.min())):
            at = np.abs(x - v) <= FLAT * span
            if abs(v - med) < AWAY * span or at.sum() < CLIP_RUN:
                continue
            edges = np.flatnonzero(np.diff(np.r_[0, at.astype(int), 0]))
            run = edges[1::2] - edges[::2]                 # lengths of the runs at the extreme value
            if run.size and run.max() >= CLIP_RUN:
                out.append((c, v, int(at.sum())))
    return out


def check_clipping(acc: np.ndarray, source: str = "the recording") -> None:
    """ValueError in one line when any axis of acc (m, 3) is clipped (module docstring)."""
    bad = clipped_axes(np.asarray(acc, float))
    if bad:
        c, v, n = bad[0]
        axes = "xyz"
        raise ValueError(f"{source} is clipped: axis {axes[c]} holds {n} samples at {v:.4g} m/s^2 (flat tops: the "
                         "sensor or its amplifier saturated), so its modes cannot be read; record again with a "
                         "larger range or a softer tap")

"""Grids along the weld path and the piecewise-linear tables on them (plain numpy).

Every table along the path is linear in s between grid points; :func:`segments` stores a table
as its segments' start values and their change over the segment, so that one gather and one
product per table evaluate a batch of path positions (:func:`weighted`).
"""
from __future__ import annotations

import numpy as np


class Grid:
    """A sorted grid of points, located fast when uniform (every grid here is a linspace)."""

    def __init__(self, points: np.ndarray) -> None:
        g = np.asarray(points, float)
        self.points, self.k = g, len(g)
        self.lo, self.hi = float(g[0]), float(g[-1])
        self.dx = (self.hi - self.lo) / (self.k - 1)
        self.uniform = bool(np.allclose(np.diff(g), self.dx, rtol=1e-9, atol=0))

    def locate(self, x) -> tuple[np.ndarray, np.ndarray]:
        """Segment indices (N,) and weights (N,) of points x (N,), clamped to the ends."""
        x = np.minimum(np.maximum(np.asarray(x, float), self.lo), self.hi)
        g = self.points
        if self.uniform:
            i = np.minimum(((x - self.lo) / self.dx).astype(np.intp), self.k - 2)
        else:
            i = np.minimum(np.maximum(np.searchsorted(g, x, side="right") - 1, 0), self.k - 2)
        return i, (x - g[i]) / (g[i + 1] - g[i])


def locate(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Segment indices (N,) and weights (N,) of points x (N,) in a sorted grid, clamped to its ends."""
    return Grid(grid).locate(x)


def lerp(grid: np.ndarray, table: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Linear interpolation of table (k, ...) at x (N,) along its first axis: (N, ...)."""
    i, w = locate(grid, np.atleast_1d(x))
    w = w.reshape(w.shape + (1,) * (table.ndim - 1))
    return (1 - w) * table[i] + w * table[i + 1]


def segments(table: np.ndarray, axis: int) -> np.ndarray:
    """A table (k, ...) along a grid as its k - 1 segments' start values and their change over
    the segment, side by side along ``axis``: the value at weight w in segment i is the start
    part plus w times the change part."""
    return np.concatenate([table[:-1], np.diff(table, axis=0)], axis=axis)


def weighted(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    """[u, w u] (N, 2p) of rows u (N, p) and segment weights w (N,): what a :func:`segments`
    table is multiplied by."""
    return np.concatenate([u, w[:, None] * u], axis=1)

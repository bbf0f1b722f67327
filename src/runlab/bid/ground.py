"""The ground of :mod:`runlab.bid.terrain` as a table for compiled code: the sorted step
edges along x and the height between each two (:class:`~runlab.bid.terrain.Steps`; the
paper's :class:`~runlab.bid.terrain.Flat` floor is one height and no edge).

The kernels repeat :meth:`Steps.height_at`, :meth:`Steps.margin` and :meth:`Steps.project`
operation for operation, so the compiled world loop finds the same numbers.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from runlab._jit import jit_inline
from runlab.bid.terrain import Flat, Steps


class GroundTable(NamedTuple):
    """A ground along x: ``heights[i]`` [m] between ``edges[i - 1]`` and ``edges[i]`` [m];
    ``projectable``: whether a foothold may be held on its floor (a :class:`Steps` map has
    :meth:`Steps.project`, the flat floor not)."""

    edges: np.ndarray
    heights: np.ndarray
    projectable: bool


def ground_table(terrain) -> GroundTable | None:
    """The table of a :class:`Flat` or :class:`Steps` ground; None for any other."""
    if isinstance(terrain, Flat):
        return GroundTable(np.zeros(0), np.array([float(terrain.height)]), False)
    if isinstance(terrain, Steps):
        return GroundTable(np.array(terrain.edges, dtype=float),
                           np.array(terrain.heights, dtype=float), True)  # fmt: skip
    return None


@jit_inline
def ground_height(edges: np.ndarray, heights: np.ndarray, x: float) -> float:
    """Ground height [m] at ``x`` [m] (:meth:`Steps.height_at`)."""
    i = 0
    while i < edges.size and x >= edges[i]:
        i += 1
    return heights[i]


@jit_inline
def ground_margin(edges: np.ndarray, x: float) -> float:
    """Distance along x [m] to the nearest edge (:meth:`Steps.margin`; inf: none)."""
    best = math.inf
    for e in edges:
        best = min(best, abs(x - e))
    return best


@jit_inline
def ground_project(edges: np.ndarray, heights: np.ndarray, x: float, height: float,
                   inset: float) -> float:  # fmt: skip
    """The x [m] nearest ``x`` on ground of ``height`` [m], ``inset`` [m] from its edges
    (:meth:`Steps.project`; ``x`` itself where no such ground exists)."""
    best = math.nan
    found = False
    for j in range(heights.size):
        a = -math.inf if j == 0 else edges[j - 1]
        b = math.inf if j == edges.size else edges[j]
        if abs(heights[j] - height) > 1e-12 or b - a <= 2.0 * inset:
            continue
        px = min(max(x, a + inset), b - inset)
        if not found or abs(px - x) < abs(best - x):
            best = px
            found = True
    return best if found else x

"""The ground of :mod:`runlab.bid.terrain` as a table for compiled code: the sorted step
edges along x and the height between each two (:class:`~runlab.bid.terrain.Steps`; the
paper's :class:`~runlab.bid.terrain.Flat` floor is one height and no edge), or the stones of
a :class:`~runlab.bid.terrain.SteppingStones` course (no edge, the pit's one height).

The kernels repeat :meth:`Steps.height_at`, :meth:`Steps.margin`, :meth:`Steps.project`
and :class:`SteppingStones`' ``height_at``/``heights_at`` operation for operation, so the
compiled world loop finds the same numbers.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from runlab._jit import jit_inline
from runlab.bid.terrain import Flat, SteppingStones, Steps
from runlab.layout import layout

#: Columns of a stone's row: centre, top, half-width, and the index of the first stone
#: that is the same object (``SteppingStones.stone_under(...) is planned(k)``).
STONE = layout("Stone", x=1, y=1, height=1, half=1, ident=1)


class GroundTable(NamedTuple):
    """A ground along x: ``heights[i]`` [m] between ``edges[i - 1]`` and ``edges[i]`` [m];
    ``projectable``: whether a foothold may be held on its floor (a :class:`Steps` map has
    :meth:`Steps.project`, the flat floor not); ``stones`` (n, :data:`STONE`): a course's
    stones (n = 0: none), whose pit is ``heights[0]``."""

    edges: np.ndarray
    heights: np.ndarray
    projectable: bool
    stones: np.ndarray


def ground_table(terrain) -> GroundTable | None:
    """The table of a :class:`Flat`, :class:`Steps` or :class:`SteppingStones` ground; None
    for any other."""
    none = np.zeros((0, STONE.size))
    if isinstance(terrain, Flat):
        return GroundTable(np.zeros(0), np.array([float(terrain.height)]), False, none)
    if isinstance(terrain, Steps):
        return GroundTable(np.array(terrain.edges, dtype=float),
                           np.array(terrain.heights, dtype=float), True, none)  # fmt: skip
    if isinstance(terrain, SteppingStones):
        st = terrain.stones
        ident = [next(j for j in range(len(st)) if st[j] is s) for s in st]
        rows = np.array([(s.x, s.y, s.height, s.half, ident[i]) for i, s in enumerate(st)],
                        dtype=float)  # fmt: skip
        return GroundTable(np.zeros(0), np.array([float(terrain.pit)]), False, rows)
    return None


@jit_inline
def stone_under(stones: np.ndarray, x: float, y: float) -> int:
    """Index of the first stone whose top holds ``(x, y)`` [m], or -1
    (:meth:`SteppingStones.stone_under`)."""
    for j in range(stones.shape[0]):
        if (abs(x - stones[j, STONE.x]) <= stones[j, STONE.half]
                and abs(y - stones[j, STONE.y]) <= stones[j, STONE.half]):  # fmt: skip
            return j
    return -1


@jit_inline
def ground_height(edges: np.ndarray, heights: np.ndarray, stones: np.ndarray, x: float,
                  y: float) -> float:  # fmt: skip
    """Ground height [m] at ``(x, y)`` [m] (:meth:`Steps.height_at`; on stones
    :meth:`SteppingStones.height_at`: the first stone holding it, else the pit)."""
    if stones.shape[0] > 0:
        j = stone_under(stones, x, y)
        return heights[0] if j < 0 else stones[j, STONE.height]
    i = 0
    while i < edges.size and x >= edges[i]:
        i += 1
    return heights[i]


@jit_inline
def ground_margin(edges: np.ndarray, x: float, y: float) -> float:
    """Distance along x [m] from ``(x, y)`` [m] to the nearest edge (:meth:`Steps.margin`;
    inf: none)."""
    best = math.inf
    for e in edges:
        best = min(best, abs(x - e))
    return best


@jit_inline
def ground_project(edges: np.ndarray, heights: np.ndarray, x: float, y: float, height: float,
                   inset: float) -> tuple[float, float]:  # fmt: skip
    """The point [m] nearest ``(x, y)`` on ground of ``height`` [m], ``inset`` [m] from its
    edges (:meth:`Steps.project`: the same ``y``; ``(x, y)`` itself where no such ground
    exists)."""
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
    return (best, y) if found else (x, y)


@jit_inline
def ground_heights(edges: np.ndarray, heights: np.ndarray, stones: np.ndarray, x: float,
                   y: float) -> float:  # fmt: skip
    """Ground height [m] at ``(x, y)`` as the terrain's ``heights_at`` (the swing's clearance
    samples): :func:`ground_height`, but on stones the highest stone holding it, at least the
    pit (:meth:`SteppingStones.heights_at`)."""
    if stones.shape[0] == 0:
        return ground_height(edges, heights, stones, x, y)
    best = heights[0]
    for j in range(stones.shape[0]):
        if (max(abs(x - stones[j, STONE.x]), abs(y - stones[j, STONE.y]))
                <= stones[j, STONE.half]):  # fmt: skip
            best = max(best, stones[j, STONE.height])
    return best

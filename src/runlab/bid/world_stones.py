"""Compiled stepping-stone decisions of the world controller: the stone each stance is
planned onto, and the CoM targets that put the feet there.

A course is a :mod:`runlab.bid.ground` table of stones (rows :data:`~runlab.bid.ground.STONE`);
stance ``k`` goes onto stone ``k`` and, past the course's end, onto the virtual stones that
continue it (:meth:`runlab.bid.terrain.SteppingStones.planned`). The feet are affine in the
CoM targets at TD2 and TD3, so the base preview and two shifted ones (one metre on the TD2
target, one on the TD3 target) give the exact slopes, and :func:`stone_targets` solves for
the targets (:func:`runlab.bid.world_plan.plan_from` with ``stones``).
"""

from __future__ import annotations

from runlab._jit import jit_inline
from runlab.bid.ground import STONE


@jit_inline
def planned_stone(stones, k):
    """``(x, y, height, half)`` [m] of the stone stance ``k`` is planned onto: stone ``k``,
    or past the course's end a virtual one (the last spacing along x, the sides alternating,
    the last height; :meth:`SteppingStones.planned`)."""
    n = stones.shape[0]
    if k < n:
        return (stones[k, STONE.x], stones[k, STONE.y], stones[k, STONE.height],
                stones[k, STONE.half])  # fmt: skip
    last = n - 1
    step = stones[last, STONE.x] - stones[n - 2, STONE.x] if n > 1 else 0.0
    side = n - 2 + (k - n) % 2 if n > 1 else last
    return (stones[last, STONE.x] + (k - n + 1) * step, stones[side, STONE.y],
            stones[last, STONE.height], stones[last, STONE.half])  # fmt: skip


@jit_inline
def on_planned_stone(stones, k, x, y, j):
    """Whether the foot at ``(x, y)`` [m], over stone ``j`` (-1: none,
    :func:`runlab.bid.ground.stone_under`), is on stance ``k``'s stone (a virtual one never
    holds a foot)."""
    return j >= 0 and k < stones.shape[0] and stones[j, STONE.ident] == stones[k, STONE.ident]


@jit_inline
def stone_targets(stones, k, base, f0, d2, d3, held, f1x, f1y):
    """CoM targets ``(t2x, t2y, t3x, t3y)`` [m] at TD2 and TD3 onto the stones of stances
    ``k, k + 1, k + 2`` (``S0, S1, S2``), from the base preview's targets ``base`` (4,) and
    feet ``f0`` (4,) and the feet's slopes ``d2``, ``d3`` (4,) per metre of each target.

    The TD3 target repeats the CoM-to-foot offset for the stone after: scaled by the step
    ratio ``(S2 - S1) / (S1 - S0)`` along x, mirrored along y (``t3 = c + sig t2``). With
    ``held`` the TD2 target puts stance 1's mean CMP at ``(f1x, f1y)``; else stance 2's foot
    target goes onto ``S1``."""
    s0x, _, _, _ = planned_stone(stones, k)
    s1x, s1y, _, _ = planned_stone(stones, k + 1)
    s2x, s2y, _, _ = planned_stone(stones, k + 2)
    r = (s2x - s1x) / (s1x - s0x) if abs(s1x - s0x) > 1e-6 else 1.0
    sgx, sgy = r, -1.0
    cx = s2x - sgx * s1x
    cy = s2y - sgy * s1y
    if held:
        t2x = base[0] + (f1x - f0[0]) / d2[0]
        t2y = base[1] + (f1y - f0[1]) / d2[1]
    else:
        t2x = (s1x - f0[2] + d2[2] * base[0] - d3[2] * (cx - base[2])) / (d2[2] + sgx * d3[2])
        t2y = (s1y - f0[3] + d2[3] * base[1] - d3[3] * (cy - base[3])) / (d2[3] + sgy * d3[3])
    return t2x, t2y, cx + sgx * t2x, cy + sgy * t2y

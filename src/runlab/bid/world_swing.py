"""The swing feet of the world loop (:mod:`runlab.bid.world_loop`) beyond the paper: feet
that get to their footholds by swinging, clear the ground they know of and meet the ground
they do not.

The paper's feet are massless points placed at the plan's mean CMP at touchdown
(:mod:`runlab.bid.swing`); the world loop keeps them so on the paper's flat floor, where it
reproduces :func:`runlab.bid.simulate`. On any other ground, or with leg limits, a foot is a
point that moves continuously:

- **Re-planned swing.** Each foot carries a quintic (:func:`runlab.bid.swing.min_jerk`) from
  its position, velocity and acceleration to rest at its target at the previewed touchdown
  time; when the controller moves the target the foot re-plans from where it is. With a
  fixed target this is the paper's smoothstep. Its height is the quintic between the
  lift-off and the target floors plus the paper's bump (:func:`runlab.bid.swing.swing_bump`,
  ``clearance`` at mid-swing).
- **Clearance over a known map.** Where the ground along the path (sampled ahead, and kept
  behind) rises above that profile, the foot goes over it: its height is at least
  ``max_j (g_j + min(margin, bump_j) - v |t - t_j|)`` over the samples ``j`` at times
  ``t_j`` with ground ``g_j``: ``CLEARANCE_MARGIN`` over the ground, rising to it and
  coming down from it at ``CLEARANCE_SPEED``. On flat ground this never exceeds the
  paper's bump (its slope is far below the speed), so it changes nothing there.
- **Leg limits.** A swing foot stays within ``LegLimits.max_length`` of the CoM (the leg
  holds it) and moves at most ``LegLimits.max_swing_speed``; a foot held back re-plans
  from where it is. Each held tick is counted.

The world loop asks :func:`foot_at` where a foot is inside a tick (contact with the
ground, touchdown), and :func:`feet_advance` moves every swinging foot to the next tick.

A foot's state is a row of ``ft`` (layout :data:`FT`); the path samples ahead of a foot
(``ahead``: (2, 2, AHEAD_MAX), times and clearance heights) and the ground it passed
(``past``: (2, 2, capacity), a ring of the last ``_BEHIND`` seconds) are arrays beside it.
The known ground is a table of :mod:`runlab.bid.ground` (``know`` False: none, the plain
profile). ``lim`` is ``(max_length, max_swing_speed)`` [m, m/s] (``inf``: no limits).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from runlab._jit import jit, jit_inline
from runlab.bid.ground import ground_height, ground_heights
from runlab.bid.swing import min_jerk, swing_bump, swing_phase
from runlab.layout import layout

#: Least height [m] of a swing foot over ground it knows of, away from its own footholds.
CLEARANCE_MARGIN = 0.03
#: Vertical speed [m/s] at which a swing foot rises to, and comes down from, that clearance.
CLEARANCE_SPEED = 3.0
#: Spacing [s] of the samples of the path ahead (between two, the clearance can sag by
#: at most half of it times ``CLEARANCE_SPEED``: 7.5 mm), and how long [s] passed ground
#: counts.
_SAMPLE_DT = 0.005
_BEHIND = 0.25
#: The path ahead is sampled again when the target moved more than this [m] or its time
#: more than this [s] since it was last sampled (well inside the margin).
_RESAMPLE = (1e-3, 2e-3)

#: Per foot: position; quintic state (pos, vel, acc rows of x, y, floor line); its time; the
#: target and arrival; the lift-off time (the phase); flags; the attached offset; the
#: (target, arrival) the path ahead was sampled for; the counts of samples; the highest
#: sample ahead and behind (a bound that lets the envelope skip the samples too low).
FT = layout("SwingFoot", pos=3, q=9, t_state=1, target=3, t_arrive=1, t_lift=1, swinging=1,
            attached=1, offset=3, sampled=1, s_target=3, s_arrive=1, n_ahead=1, past_head=1,
            past_n=1, h_ahead=1, h_past=1)  # fmt: skip
#: Most samples of the path ahead.
AHEAD_MAX = 1000


class Swing(NamedTuple):
    """The swing feet (:mod:`runlab.bid.world_swing`): whether they know the ground, their
    clearance [m], ``lim`` (longest leg [m], top speed [m/s]), the feet ``ft``, the path
    ahead and the ground behind."""

    know: bool
    clearance: float
    lim: tuple
    ft: np.ndarray
    ahead: np.ndarray
    past: np.ndarray


def past_capacity(dt: float) -> int:
    """Ring size of the passed ground: one sample per tick over ``_BEHIND`` seconds."""
    return int(_BEHIND / dt) + 4


@jit_inline
def foot_rest(ft, i, x, y, z, t):
    """Foot ``i`` rests at ``(x, y, z)`` [m] from ``t`` [s]."""
    f = ft[i]
    f[FT.pos] = x
    f[FT.pos + 1] = y
    f[FT.pos + 2] = z
    for j in range(9):
        f[FT.q + j] = 0.0
    f[FT.q] = x
    f[FT.q + 1] = y
    f[FT.q + 2] = z
    f[FT.t_state] = t
    f[FT.t_lift] = t
    f[FT.target] = x
    f[FT.target + 1] = y
    f[FT.target + 2] = z
    f[FT.t_arrive] = t
    f[FT.attached] = 0.0
    f[FT.past_head] = 0.0
    f[FT.past_n] = 0.0
    f[FT.n_ahead] = 0.0
    f[FT.sampled] = 0.0
    f[FT.h_ahead] = -math.inf
    f[FT.h_past] = -math.inf


@jit_inline
def foot_lift(ft, i, t):
    """Foot ``i`` lifts off at ``t`` [s] from where it stands."""
    foot_rest(ft, i, ft[i, FT.pos], ft[i, FT.pos + 1], ft[i, FT.pos + 2], t)
    ft[i, FT.swinging] = 1.0


@jit_inline
def foot_plant(ft, i, x, y, z):
    """Foot ``i`` touches down at ``(x, y, z)`` [m]."""
    ft[i, FT.pos] = x
    ft[i, FT.pos + 1] = y
    ft[i, FT.pos + 2] = z
    ft[i, FT.swinging] = 0.0
    ft[i, FT.attached] = 0.0


@jit_inline
def foot_attach(ft, i, ox, oy, oz):
    """Swing foot ``i`` falls on with the CoM at the offset ``(ox, oy, oz)`` [m]."""
    ft[i, FT.attached] = 1.0
    ft[i, FT.offset] = ox
    ft[i, FT.offset + 1] = oy
    ft[i, FT.offset + 2] = oz


@jit_inline
def _quintic(f, t, min_time, j):
    """Position, velocity, acceleration of axis ``j`` of foot row ``f`` at ``t`` [s]."""
    T = max(f[FT.t_arrive] - f[FT.t_state], min_time)
    return min_jerk(f[FT.q + j], f[FT.q + 3 + j], f[FT.q + 6 + j], f[FT.target + j], T,
                    t - f[FT.t_state])  # fmt: skip


@jit_inline
def _margin(f, tj, clearance):
    """Clearance sample height over the ground at ``tj`` [s]."""
    tau = min(max((tj - f[FT.t_lift]) / max(f[FT.t_arrive] - f[FT.t_lift], 1e-9), 0.0), 1.0)
    bump = 16.0 * clearance * (tau * tau) * ((1.0 - tau) * (1.0 - tau))
    return min(CLEARANCE_MARGIN, bump)


@jit
def _sample_ahead(sw, ground, i, min_time):
    """Sample the path ahead of foot ``i`` over ``ground`` (a :mod:`runlab.bid.ground`
    table)."""
    _, clearance, _, ft, ahead, _ = sw
    edges, heights, _, stones = ground
    f = ft[i]
    t0 = f[FT.t_state]
    t1 = f[FT.t_arrive]
    f[FT.h_ahead] = -math.inf
    if not t1 > t0:
        f[FT.n_ahead] = 0.0
        return
    n = min(math.ceil((t1 - t0) / _SAMPLE_DT), AHEAD_MAX)
    for j in range(n):
        tj = t0 + (t1 - t0) * ((j + 1) / n)
        x = _quintic(f, tj, min_time, 0)[0]
        y = _quintic(f, tj, min_time, 1)[0] if stones.shape[0] > 0 else 0.0  # steps: x only
        ahead[i, 0, j] = tj
        ahead[i, 1, j] = ground_heights(edges, heights, stones, x, y) + _margin(f, tj, clearance)
        f[FT.h_ahead] = max(f[FT.h_ahead], ahead[i, 1, j])
    f[FT.n_ahead] = n


@jit
def foot_set_target(sw, ground, i, tx, ty, tz, t_arrive, min_time):
    """Aim foot ``i`` of the feet ``sw`` (:class:`Swing`) at ``(tx, ty, tz)`` [m] at
    ``t_arrive`` [s], over ``ground``."""
    know = sw.know
    f = sw.ft[i]
    tau = swing_phase(f[FT.t_lift], f[FT.t_arrive], f[FT.t_state])
    swinging = f[FT.swinging] != 0.0
    if swinging and 0.0 < tau < 0.99 and t_arrive != f[FT.t_arrive]:
        f[FT.t_lift] = (f[FT.t_state] - tau * t_arrive) / (1.0 - tau)
    f[FT.target] = tx
    f[FT.target + 1] = ty
    f[FT.target + 2] = tz
    f[FT.t_arrive] = t_arrive
    if not know or not swinging:
        return
    moved = 0.0
    for j in range(3):
        moved = max(moved, abs(f[FT.target + j] - f[FT.s_target + j]))
    if (f[FT.sampled] == 0.0 or abs(t_arrive - f[FT.s_arrive]) > _RESAMPLE[1]
            or moved > _RESAMPLE[0]):  # fmt: skip
        _sample_ahead(sw, ground, i, min_time)
        f[FT.sampled] = 1.0
        for j in range(3):
            f[FT.s_target + j] = f[FT.target + j]
        f[FT.s_arrive] = t_arrive


@jit_inline
def _over_envelope(f, ahead, past, i, t, rz):
    """``max(rz, max_j (h_j - v |t - t_j|))`` over the samples ahead and behind.

    A sample is at most its height ``h_j``, so those farther than ``(h_max - rz) / v`` in
    time from ``t`` lie below ``rz`` (by far more than rounding) and cannot change the
    result: only the samples inside that window are visited (both sample sets are in time
    order), which gives the same number as visiting all."""
    hmax = max(f[FT.h_ahead], f[FT.h_past])
    if hmax < rz:  # every sample lies below rz
        return rz
    w = (hmax - rz + 1e-9) / CLEARANCE_SPEED
    if not math.isfinite(w):  # visit every sample
        w = math.inf
    env = -math.inf
    n = int(f[FT.n_ahead])
    lo = 0
    hi = n
    while lo < hi:  # the first sample ahead at or after t - w
        mid = (lo + hi) // 2
        if ahead[i, 0, mid] < t - w:
            lo = mid + 1
        else:
            hi = mid
    for j in range(lo, n):
        if ahead[i, 0, j] > t + w:
            break
        env = max(env, ahead[i, 1, j] - CLEARANCE_SPEED * abs(t - ahead[i, 0, j]))
    cap = past.shape[2]
    head = int(f[FT.past_head])
    for j in range(int(f[FT.past_n]) - 1, -1, -1):  # newest first
        m = (head + j) % cap
        if past[i, 0, m] < t - w:
            break
        if past[i, 0, m] <= t + w:
            env = max(env, past[i, 1, m] - CLEARANCE_SPEED * abs(t - past[i, 0, m]))
    return max(rz, env)


@jit
def foot_at(sw, i, t, cx, cy, cz, min_time):
    """Where foot ``i`` of the feet ``sw`` (:class:`Swing`) is at ``t`` [s] with the CoM at
    ``(cx, cy, cz)``: ``(x, y, z, speed_held, reach_held)``."""
    know, clearance, lim, ft, ahead, past = sw
    f = ft[i]
    if f[FT.swinging] == 0.0:
        return f[FT.pos], f[FT.pos + 1], f[FT.pos + 2], False, False
    if f[FT.attached] != 0.0:
        return cx + f[FT.offset], cy + f[FT.offset + 1], cz + f[FT.offset + 2], False, False
    rx = _quintic(f, t, min_time, 0)[0]
    ry = _quintic(f, t, min_time, 1)[0]
    rz = _quintic(f, t, min_time, 2)[0]
    tau = swing_phase(f[FT.t_lift], f[FT.t_arrive], t)
    rz = rz + swing_bump(tau, clearance)
    if know:
        rz = _over_envelope(f, ahead, past, i, t, rz)
    max_length, top_speed = lim
    if max_length == math.inf:
        return rx, ry, rz, False, False
    reach = False
    lx = rx - cx
    ly = ry - cy
    lz = rz - cz
    n = math.sqrt(lx * lx + ly * ly + lz * lz)
    if n > max_length:  # the leg holds the foot on its sphere
        r = max_length / n
        rx = cx + lx * r
        ry = cy + ly * r
        rz = cz + lz * r
        reach = True
    sx = rx - f[FT.pos]
    sy = ry - f[FT.pos + 1]
    sz = rz - f[FT.pos + 2]
    top = top_speed * (t - f[FT.t_state])
    if math.sqrt(sx * sx + sy * sy + sz * sz) <= top:
        return rx, ry, rz, False, reach
    # at the top speed the foot keeps to its height first, sideways with what is left
    dz = min(max(sz, -top), top)
    left = math.sqrt(max(top * top - dz * dz, 0.0))
    dxy = math.sqrt(sx * sx + sy * sy)
    k = min(1.0, left / dxy) if dxy > 0.0 else 0.0
    return f[FT.pos] + sx * k, f[FT.pos + 1] + sy * k, f[FT.pos + 2] + dz, True, reach


@jit
def feet_advance(sw, ground, t, cx, cy, cz, min_time, counts, n_capped, n_reach):
    """Move every swinging foot of ``sw`` (:class:`Swing`) to the tick ``t`` [s] over
    ``ground``; the held ticks are counted in ``counts[n_capped]``, ``counts[n_reach]``."""
    know, clearance, _, ft, _, past = sw
    edges, heights, _, stones = ground
    for i in range(2):
        f = ft[i]
        if f[FT.swinging] == 0.0 or t <= f[FT.t_state]:
            continue
        x, y, z, held, reach = foot_at(sw, i, t, cx, cy, cz, min_time)
        counts[n_capped] += int(held)
        counts[n_reach] += int(reach)
        s = t - f[FT.t_state]
        if held or reach or f[FT.attached] != 0.0:  # re-plan from where it is, at its speed
            tau = swing_phase(f[FT.t_lift], f[FT.t_arrive], t)
            q0 = (x, y, z - swing_bump(tau, clearance))
            v0 = ((x - f[FT.pos]) / s, (y - f[FT.pos + 1]) / s, (z - f[FT.pos + 2]) / s)
            for j in range(3):
                f[FT.q + j] = q0[j]
                f[FT.q + 3 + j] = v0[j]
                f[FT.q + 6 + j] = 0.0
        else:
            for j in range(3):
                p, v, a = _quintic(f, t, min_time, j)
                f[FT.q + j] = p
                f[FT.q + 3 + j] = v
                f[FT.q + 6 + j] = a
        if know:  # the ground passed under the foot, kept _BEHIND seconds
            cap = past.shape[2]
            head = int(f[FT.past_head])
            n = int(f[FT.past_n])
            while n > 0 and not past[i, 0, head] > t - _BEHIND:
                head = (head + 1) % cap
                n -= 1
            m = (head + n) % cap
            past[i, 0, m] = t
            past[i, 1, m] = ground_height(edges, heights, stones, x, y) + _margin(f, t, clearance)
            f[FT.h_past] = max(f[FT.h_past], past[i, 1, m])
            f[FT.past_head] = head
            f[FT.past_n] = n + 1
        f[FT.pos] = x
        f[FT.pos + 1] = y
        f[FT.pos + 2] = z
        f[FT.t_state] = t

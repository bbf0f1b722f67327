"""Compiled BID controller of the world loop beyond the flat floor: per-stance floors, the
foothold held on its known floor, and stances planned around the foot where it landed.

The kernels are the BID controller's decisions beyond the flat floor, taken at its control
ticks and at touchdown, on the controller state ``cs`` of :mod:`runlab.bid.controller` plus
the world's part ``wc`` (layout :data:`WC`), around the compiled planner
(:func:`runlab.bid.planner.preview_general`: the floors ``Floors``, the known force
``f_hat`` as an acceleration, explicit CoM targets at TD2 and TD3). The map the controller
knows is a :mod:`runlab.bid.ground` table; on unforeseen ground (``know`` False) it believes
the floor of its last stance.
"""

from __future__ import annotations

from runlab._jit import jit, jit_inline
from runlab.bid.controller import (
    CP,
    CS,
    STANCE,
    feedback_force,
    gait_of,
    start_stance,
)
from runlab.bid.flight import touchdown_height
from runlab.bid.ground import ground_height, ground_margin, ground_project
from runlab.bid.planner import (
    PV,
    Accel,
    Command,
    CoMState,
    Floors,
    Targets,
    preview_general,
    retarget,
)
from runlab.bid.world_stones import planned_stone, stone_targets
from runlab.layout import layout

#: How far from a known floor's edges [m] a coming foot target is held.
FLOOR_INSET = 0.02

#: The world's controller state: the floors of both foot targets, the floor under the
#: stance, the believed ground (unforeseen terrain), the held floor of the coming landing
#: (and whether there is one), the index of the next stance, the held flight ticks.
WC = layout("WorldControl", target_z=2, floor=1, belief=1, next_floor=1, has_next=1, k=1,
            held=1)  # fmt: skip


@jit_inline
def _run(cs, cp, s, t, at_td, z1, z2, z3, explicit, tx2, ty2, tx3, ty3):
    """One preview from ``s`` on the floors ``z1, z2, z3`` (from the last control tick): the
    joystick extrapolated from the last tick at its held input."""
    m = cp[CP.m]
    ax = cs[CS.fhat] / m
    ay = cs[CS.fhat + 1] / m
    az = cs[CS.fhat + 2] / m
    t0 = cs[CS.tick]
    kk = t - t0
    nx, ny, vx, vy = cs[CS.tick + 1], cs[CS.tick + 2], cs[CS.tick + 3], cs[CS.tick + 4]
    phi, yaw = cs[CS.tick + 5], cs[CS.tick + 6]
    side = 1.0 if cs[CS.leg] == 0.0 else -1.0
    return preview_general(
        CoMState(t, s[0], s[1], s[2], s[3], s[4], s[5], at_td),
        Command(nx + vx * kk, ny + vy * kk, vx, vy, phi + yaw * kk, yaw, side), gait_of(cp),
        Floors(z1, z2, z3), Accel(ax, ay, az), Targets(explicit, tx2, ty2, tx3, ty3),
        cs[CS.pv : CS.pv + PV.size],
    )  # fmt: skip


@jit_inline
def _retarget(cs, cp, z1, z2, tx2, ty2, tx3, ty3):
    """The last preview toward explicit CoM targets at TD2 and TD3
    (:func:`runlab.bid.planner.retarget`: its vertical plan kept)."""
    m = cp[CP.m]
    return retarget(cs[CS.pv : CS.pv + PV.size], gait_of(cp), Floors(z1, z2, z2),
                    Accel(cs[CS.fhat] / m, cs[CS.fhat + 1] / m, cs[CS.fhat + 2] / m), tx2, ty2,
                    tx3, ty3)  # fmt: skip


@jit
def plan_from(cs, cp, s, t, at_td, z1, z2, z3, held, f1x, f1y, stones, k):
    """Preview on the floors ``z1, z2, z3``; then re-targeted (the feet are affine in the
    CoM targets at TD2 and TD3, so two extra plans give the exact slopes): with ``held`` so
    that stance 1's mean CMP is at ``(f1x, f1y)`` [m]; on a course (``stones`` not empty)
    onto the stones of stances ``k`` on (:func:`runlab.bid.world_stones.stone_targets`)."""
    status = _run(cs, cp, s, t, at_td, z1, z2, z3, False, 0.0, 0.0, 0.0, 0.0)
    onto = stones.shape[0] > 0
    if status or not (held or onto):
        return status
    pv = cs[CS.pv : CS.pv + PV.size]
    b0, b1, b2, b3 = pv[PV.target2], pv[PV.target2 + 1], pv[PV.target3], pv[PV.target3 + 1]
    f0 = (pv[PV.foot1], pv[PV.foot1 + 1], pv[PV.foot1 + 2], pv[PV.foot1 + 3])
    # the vertical plan does not depend on the targets: only its horizontal half re-runs
    status = _retarget(cs, cp, z1, z2, b0 + 1.0, b1 + 1.0, b2 + 0.0, b3 + 0.0)
    if status:
        return status
    d2 = (pv[PV.foot1] - f0[0], pv[PV.foot1 + 1] - f0[1], pv[PV.foot1 + 2] - f0[2],
          pv[PV.foot1 + 3] - f0[3])  # fmt: skip
    status = _retarget(cs, cp, z1, z2, b0 + 0.0, b1 + 0.0, b2 + 1.0, b3 + 1.0)
    if status:
        return status
    if onto:
        d3 = (pv[PV.foot1] - f0[0], pv[PV.foot1 + 1] - f0[1], pv[PV.foot1 + 2] - f0[2],
              pv[PV.foot1 + 3] - f0[3])  # fmt: skip
        t2x, t2y, t3x, t3y = stone_targets(stones, k, (b0, b1, b2, b3), f0, d2, d3, held, f1x,
                                           f1y)  # fmt: skip
        return _retarget(cs, cp, z1, z2, t2x, t2y, t3x, t3y)
    return _retarget(cs, cp, z1, z2, b0 + (f1x - f0[0]) / d2[0], b1 + (f1y - f0[1]) / d2[1],
                     b2, b3)  # fmt: skip


@jit_inline
def _floors(cs, wc, know, ground):
    """Floors under stance 1, stance 2 and at TD3, as the controller knows them (on a
    course: the planned stones' tops)."""
    edges, heights, _, stones = ground
    if stones.shape[0] > 0:
        k = int(wc[WC.k])
        return (planned_stone(stones, k)[2], planned_stone(stones, k + 1)[2],
                planned_stone(stones, k + 2)[2])  # fmt: skip
    if not know:
        b = wc[WC.belief]
        return b, b, b
    leg = int(cs[CS.leg])
    other = 1 - leg
    if wc[WC.has_next] != 0.0:  # chosen when the last stance was planned, held for the flight
        z1 = wc[WC.next_floor]
    else:
        z1 = ground_height(edges, heights, stones, cs[CS.target + 2 * leg],
                           cs[CS.target + 2 * leg + 1])
    if cs[CS.phase] == STANCE:
        z1 = wc[WC.floor]
    return (z1, ground_height(edges, heights, stones, cs[CS.target + 2 * other],
                              cs[CS.target + 2 * other + 1]),
            ground_height(edges, heights, stones, cs[CS.pv + PV.target3],
                          cs[CS.pv + PV.target3 + 1]))  # fmt: skip


@jit_inline
def _set_targets(cs, t):
    leg = int(cs[CS.leg])
    other = 1 - leg
    cs[CS.target + 2 * leg] = cs[CS.pv + PV.foot1]
    cs[CS.target + 2 * leg + 1] = cs[CS.pv + PV.foot1 + 1]
    cs[CS.target + 2 * other] = cs[CS.pv + PV.foot2]
    cs[CS.target + 2 * other + 1] = cs[CS.pv + PV.foot2 + 1]
    cs[CS.t_arrive + leg] = t + cs[CS.pv + PV.dt_td1]
    cs[CS.t_arrive + other] = cs[CS.pv + PV.t_td2]


@jit_inline
def _aim(cs, wc, t, leg, z1, z2):
    """Both foot targets from the last preview, on the floors ``z1`` (the coming stance's)
    and ``z2`` [m]."""
    _set_targets(cs, t)
    wc[WC.target_z + leg] = z1
    wc[WC.target_z + 1 - leg] = z2


@jit
def world_control(cs, wc, cp, t, s, know, ground):
    """A control tick at ``t`` [s]: in flight re-plan on the floors of the known map (looked
    up at the previewed feet, iterated to a fixed point, at most four plans) and hold the
    coming foot target on its floor, ``FLOOR_INSET`` from its edges; on a course re-plan
    onto the stones, the foot target after next on its stone; in stance sample the stance
    feedback. Returns the status."""
    edges, heights, projectable, stones = ground
    leg = int(cs[CS.leg])
    if cs[CS.phase] == STANCE:
        pv = cs[CS.plan : CS.plan + 17]
        fx, fy, fz = feedback_force(cs[CS.ts], pv[0:5], pv[5:11], pv[11:17], s, cp[CP.m],
                                    cp[CP.kp], cp[CP.kd])  # fmt: skip
        cs[CS.fb] = fx
        cs[CS.fb + 1] = fy
        cs[CS.fb + 2] = fz
        return 0
    for i in range(3):
        cs[CS.fb + i] = 0.0
    z1, z2, z3 = _floors(cs, wc, know, ground)
    if stones.shape[0] > 0:
        status = plan_from(cs, cp, s, t, False, z1, z2, z3, False, 0.0, 0.0, stones,
                           int(wc[WC.k]))  # fmt: skip
        if status:
            return status
        _aim(cs, wc, t, leg, z1, z2)
        return 0
    status = 0
    for _ in range(4):
        status = plan_from(cs, cp, s, t, False, z1, z2, z3, False, 0.0, 0.0, stones, 0)
        if status or not know:
            break
        _set_targets(cs, t)
        n1, n2, n3 = _floors(cs, wc, know, ground)
        if n1 == z1 and n2 == z2 and n3 == z3:
            break
        z1, z2, z3 = n1, n2, n3
    if status == 0 and know and projectable:
        fx, fy = cs[CS.pv + PV.foot1], cs[CS.pv + PV.foot1 + 1]
        if not (abs(ground_height(edges, heights, stones, fx, fy) - z1) <= 1e-12
                and ground_margin(edges, fx, fy) >= FLOOR_INSET):  # fmt: skip
            gx, gy = ground_project(edges, heights, fx, fy, z1, FLOOR_INSET)
            # numpy.allclose(g, f, atol=0): the held point differs from the foot target
            if not (abs(gx - fx) <= 0.0 + 1e-05 * abs(fx)
                    and abs(gy - fy) <= 0.0 + 1e-05 * abs(fy)):  # fmt: skip
                wc[WC.held] += 1.0
                status = plan_from(cs, cp, s, t, False, z1, z2, z3, True, gx, gy, stones, 0)
    if status:
        return status
    _aim(cs, wc, t, leg, z1, z2)
    return 0


@jit_inline
def world_guard(cs, wc, cp, s):
    """Touchdown height [m] of the flight guard (Eq. 7 on stance 1's floor, under the
    effective gravity ``g - f_hat_z / m``)."""
    zf = wc[WC.target_z + int(cs[CS.leg])]
    ge = cp[CP.g] - cs[CS.fhat + 2] / cp[CP.m]
    return zf + touchdown_height(s[2], s[5], zf, cp[CP.dz_td], cp[CP.d_min], ge)


@jit
def world_touchdown(cs, wc, cp, t, s, floor, fx, fy, know, ground):
    """Start stance at ``t`` [s] on ``floor`` [m] with the foot where it landed, ``(fx, fy)``
    [m]: the stance is planned around it (on a course, stance 2's foot target on the next
    stone as well). Returns the planner's status."""
    edges, heights, _, stones = ground
    if not know:
        wc[WC.belief] = floor
        z2 = z3 = floor
    else:
        _, z2, z3 = _floors(cs, wc, know, ground)
    status = plan_from(cs, cp, s, t, True, floor, z2, z3, True, fx, fy, stones, int(wc[WC.k]))
    if status:
        return status
    leg = int(cs[CS.leg])
    other = 1 - leg
    if know and stones.shape[0] == 0:
        wc[WC.next_floor] = ground_height(edges, heights, stones, cs[CS.target + 2 * other],
                                          cs[CS.target + 2 * other + 1])  # fmt: skip
        wc[WC.has_next] = 1.0
    start_stance(cs, fx, fy, floor)
    wc[WC.floor] = floor
    wc[WC.target_z + other] = z2
    return 0

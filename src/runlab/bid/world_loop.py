"""The one BID loop: every run of :func:`runlab.bid.simulate` and
:func:`runlab.bid.world.simulate_world`, controller and plant at the control ticks.

It runs with one of two foot models (:class:`Mode`). **The paper's feet** (``paper``): the
controller of :mod:`runlab.bid.controller` (Sec. III-A: re-plan in flight, the touchdown at
the guard of Eq. 7, the stance foot put at the plan's mean CMP, Eq. 28's force), on the
paper's flat floor; the observer, its noise, the stance feedback, a push and a stop after
some stances are its inputs. **Swinging feet** (the world's): contact with the real ground,
known and unforeseen terrain, stepping stones and the leg's limits, on the decisions of
:mod:`runlab.bid.world_plan` and the feet of :mod:`runlab.bid.world_swing`:

- a tick moves the swing feet to it, samples the observer, re-plans in flight (the feet
  re-aim), records, and fails on a stubbed swing foot or an implausible tick;
- in flight a step ends at the planned touchdown (the guard on the planned floor), or at the
  landing foot's first contact with the real ground (a bisection: an early touchdown, or a
  stub into a step's face); a foot still above the ground there falls on with the body (a
  late touchdown);
- in stance one RK4 step of the leg force (the leg's limits included) per tick, for both
  foot models.

The plant is :mod:`runlab.bid.plant`'s; the records are :mod:`runlab.bid.records`'.

It is compiled over a ground table of :mod:`runlab.bid.ground`. On a ground of another type
(a user's: any object with ``height_at(x, y)`` and ``heights_at(xs, ys)``, and for a known
map that holds footholds off its edges ``margin(x, y)`` and ``project(x, y, height,
inset)``, as :class:`~runlab.bid.terrain.Steps`) :func:`ground_twin` runs the same code as
Python, with the ground's methods in place of the table's kernels.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from runlab._jit import jit, jit_inline, python_twin
from runlab.bid.controller import (
    CP,
    CS,
    STANCE,
    commanded_leg_force,
    controller_advance,
    controller_tick,
    controller_touchdown,
    guard_height,
    hold_tick,
)
from runlab.bid.ground import (
    ground_height,
    ground_heights,
    ground_margin,
    ground_project,
    stone_under,
)
from runlab.bid.observer import OB, observe_tick
from runlab.bid.plant import flight_advance, stance_rk4, touchdown_within
from runlab.bid.plausibility import plausibility_status
from runlab.bid.records import (
    ST,
    R,
    _copy_stance,
    _record_apex,
    _record_leg_force,
    _record_tick,
    _record_touchdown,
    tick_records,
)
from runlab.bid.world_plan import WC, world_control, world_guard, world_touchdown
from runlab.bid.world_status import (
    COM_BELOW_GROUND,
    CONTACT_TOL,
    MISSED_STONE,
    NON_FINITE,
    RISER_DEPTH,
    STUBBED,
)
from runlab.bid.world_stones import on_planned_stone, planned_stone
from runlab.bid.world_swing import (
    FT,
    feet_advance,
    foot_at,
    foot_attach,
    foot_lift,
    foot_plant,
    foot_set_target,
)
from runlab.layout import codes, layout

#: Touchdown kinds (``WorldRun.touchdowns["kind"]``).
KIND = codes("TouchdownKind", "expected", "early", "late", "pit")
KIND_NAMES = ("expected", "early", "late", "over the pit")
#: Per touchdown: time, leg, foot (3), kind.
TD = layout("Touchdown", t=1, leg=1, foot=3, kind=1)
#: Counts of the world's events, in ``WorldRun.events``' order.
EV = codes("WorldEvents", "early", "late", "force_capped", "leg_overstretched", "swing_capped",
           "swing_reach_held", "foothold_held")  # fmt: skip
#: Detail of a failure: which (1 a swing foot stubbed at a tick, 2 the landing foot stubbed,
#: 3 a landing foot over the pit, 4 one off its stone), the foot, where, how deep.
DETAIL = layout("StubDetail", which=1, foot=1, pos=3, depth=1)


@jit_inline
def _ballistic(s, tau, fe, m, g):
    """CoM position ``tau`` [s] into a flight step from ``s`` (6,) under the external force
    ``fe`` [N]."""
    ax = fe[0] / m - 0.0
    ay = fe[1] / m - 0.0
    az = fe[2] / m - g
    return (s[0] + s[3] * tau + 0.5 * ax * tau * tau, s[1] + s[4] * tau + 0.5 * ay * tau * tau,
            s[2] + s[5] * tau + 0.5 * az * tau * tau)  # fmt: skip


@jit
def _gap(sw, ground, leg, t, tau, s, fe, m, g, dt):
    """Height [m] of the landing foot over the ground ``tau`` [s] into a flight step."""
    cx, cy, cz = _ballistic(s, tau, fe, m, g)
    x, y, z, _, _ = foot_at(sw, leg, t + tau, cx, cy, cz, dt)
    return z - ground_height(ground.edges, ground.heights, ground.stones, x, y)


@jit
def _first_contact(sw, ground, leg, t, h, s, fe, m, g, dt):
    """Earliest ``tau`` in ``(0, h]`` at which the landing foot meets the ground, and how
    deep under it it is just after (a bisection): ``(-1, 0)``: none."""
    gp = _gap(sw, ground, leg, t, h, s, fe, m, g, dt)
    if gp >= -CONTACT_TOL:
        return -1.0, 0.0
    lo = 0.0
    hi = h
    for _ in range(48):
        mid = 0.5 * (lo + hi)
        gm = _gap(sw, ground, leg, t, mid, s, fe, m, g, dt)
        if gm >= -CONTACT_TOL:
            lo = mid
        else:
            hi = mid
            gp = gm
    return hi, -gp


class Control(NamedTuple):
    """The controller's state ``cs`` and parameters ``cp`` (:mod:`runlab.bid.controller`),
    the world's part of its state ``wc`` (:data:`~runlab.bid.world_plan.WC`)."""

    cs: np.ndarray
    wc: np.ndarray
    cp: np.ndarray


class Observer(NamedTuple):
    """The disturbance observer's state (``runlab.bid.observer.OB``), its time constant
    [s] (0: none) and the noise on its samples (N + 1, 3) [m/s] ((0, 3): exact)."""

    state: np.ndarray
    tau: float
    noise: np.ndarray


class Records(NamedTuple):
    """Where the loop records: ticks ``rec`` (:data:`~runlab.bid.records.R`), stances ``st``
    (:data:`~runlab.bid.records.ST`), touchdowns ``tds`` (:data:`TD`), apexes ``ap``, event
    counts (:data:`EV`), and the state and :data:`DETAIL` of a failure."""

    rec: np.ndarray
    st: np.ndarray
    tds: np.ndarray
    ap: np.ndarray
    counts: np.ndarray
    fail_state: np.ndarray
    detail: np.ndarray


def new_records(n: int, duration: float, T_s: float) -> Records:
    """Zeroed :class:`Records` for ``n`` ticks of a run of ``duration`` [s] whose stances last
    ``T_s`` [s] (room for every stance, touchdown and apex it can have)."""
    ms = int(duration / T_s) + 4
    return Records(tick_records(n), np.zeros((ms, ST.size)), np.zeros((ms + 1, TD.size)),
                   np.zeros((ms + 2, 4)), np.zeros(len(EV), np.int64), np.zeros(6),
                   np.zeros(DETAIL.size))  # fmt: skip


def complete_stances(st: np.ndarray, ns: int) -> int:
    """How many of the ``ns`` stances recorded in ``st`` took off (the last may not have)."""
    return ns - int(ns > 0 and st[ns - 1, ST.t_to] == 0.0)


class Mode(NamedTuple):
    """How the loop runs: with the paper's feet (``paper``: put at the stance plan's mean CMP
    at touchdown, the touchdown at the guard, the controller of
    :mod:`runlab.bid.controller`) or swinging ones (the world's: contact with the ground,
    :mod:`runlab.bid.world_plan`'s decisions); with the paper's feet ``record_aim`` records in
    stance the stance foot's last flight target (the world's records, see
    :class:`runlab.bid.simulate.WorldInputs`); a stop after ``max_stances`` take-offs (0:
    none)."""

    paper: bool
    record_aim: bool
    max_stances: int


@jit
def world_loop(s, dt, nsteps, series, control, plant, ground, swing, observer, bounds, mode,
               out):  # fmt: skip
    """Run BID over ``nsteps`` ticks from the CoM state ``s`` (6,) at ``dt`` [s]: ``series``
    (:class:`~runlab.bid.simulate.Series`), ``control`` (:class:`Control`), ``plant``
    (:class:`~runlab.bid.simulate.PlantParams`), ``ground`` (a
    :class:`~runlab.bid.ground.GroundTable`), ``swing`` (:class:`Swing`; unused with the
    paper's feet), ``observer`` (:class:`Observer`), the plausibility ``bounds`` and ``mode``
    (:class:`Mode`), recording into ``out`` (:class:`Records`).

    Returns ``(recorded ticks, stances, touchdowns, apexes, status, t_fail, value)``: the
    stances recorded, the last one complete once it took off; ``out.fail_state`` and
    ``out.detail`` describe a failure."""
    nom, cmd, phi, fext = series
    cs, wc, cp = control
    m, g, z_floor, projection, limits = plant
    edges, heights, _, stones = ground
    know, ft = swing.know, swing.ft
    ob, tau_ob, noise = observer
    paper, record_aim, max_stances = mode
    rec, st, tds, ap, counts, fail_state, detail = out
    mc = cp[CP.m]
    gc = cp[CP.g]
    work = np.zeros((5, 6))
    f_leg = np.zeros((3, 3))  # commanded leg force at the RK4 nodes
    # The stance plan and foot, copied from cs at each touchdown (they change only there):
    # private arrays, which the compiler knows no store to rec, s or st can alias, so their
    # entries stay in registers (reading them through cs cost ~15% of the loop).
    plan_buf = np.zeros(17)
    foot = np.zeros(3)
    _copy_stance(cs, plan_buf, foot)
    plan = (plan_buf[0:5], plan_buf[5:11], plan_buf[11:17])
    pz, px, py = plan
    impulse = np.zeros(3)  # commanded leg-force impulse over the last tick [N s]
    aim_x = aim_y = 0.0  # the stance leg's foot target at its last flight tick
    ns = 0  # stances recorded (the last one complete once it took off)
    ntd = 0
    na = 0
    kk = 0
    for k in range(nsteps + 1):
        t = k * dt
        if not paper:  # the swing feet move to the tick
            feet_advance(swing, ground, t, s[0], s[1], s[2], dt, counts, EV.swing_capped,
                         EV.swing_reach_held)  # fmt: skip
            for i in range(2):
                for j in range(3):
                    cs[CS.feet + 3 * i + j] = ft[i, FT.pos + j]
        if tau_ob > 0.0:  # the observer samples the velocity at the tick
            observe_tick(ob, s, noise, k, mc, gc, tau_ob, dt, impulse)
            for i in range(3):
                cs[CS.fhat + i] = ob[OB.f_hat + i]
        if paper:
            status = controller_tick(cs, cp, t, s, nom[k, 0], nom[k, 1], cmd[k, 0], cmd[k, 1],
                                     phi[k], cmd[k, 2])  # fmt: skip
        else:
            hold_tick(cs, t, nom[k, 0], nom[k, 1], cmd[k, 0], cmd[k, 1], phi[k], cmd[k, 2])
            status = world_control(cs, wc, cp, t, s, know, ground)
        if status != 0:
            fail_state[:] = s
            return kk, ns, ntd, na, status, t, math.nan
        stance = cs[CS.phase] == STANCE
        leg = int(cs[CS.leg])
        if not stance and not paper:
            for i in range(2):
                foot_set_target(swing, ground, i, cs[CS.target + 2 * i],
                                cs[CS.target + 2 * i + 1], wc[WC.target_z + i],
                                cs[CS.t_arrive + i], dt)  # fmt: skip
        # The known force and the stance feedback change only at the ticks.
        fh = (cs[CS.fhat], cs[CS.fhat + 1], cs[CS.fhat + 2])
        fb = (cs[CS.fb], cs[CS.fb + 1], cs[CS.fb + 2])
        # ---- record
        _record_tick(rec, k, s, cs)
        for i in range(3):
            rec[k, R.fhat + i] = cs[CS.fhat + i]
        fax = fay = faz = 0.0
        if stance:
            # At a vanishing force the CMP recorded is the limit of the plan's (the paper's),
            # the stance foot's last flight target (the world's records of the paper's
            # feet), or the stance leg's target (swinging feet)
            if paper and record_aim:
                rec[k, R.targets + 2 * leg] = aim_x
                rec[k, R.targets + 2 * leg + 1] = aim_y
            if not paper:
                aim_x = cs[CS.target + 2 * leg]
                aim_y = cs[CS.target + 2 * leg + 1]
            _record_leg_force(rec, k, s, cs[CS.ts], cp, plan, foot, m, g,
                              z_floor if paper else wc[WC.floor], projection, fh, fb, limits,
                              record_aim or not paper, (aim_x, aim_y))  # fmt: skip
            fax, fay, faz = rec[k, R.fapp], rec[k, R.fapp + 1], rec[k, R.fapp + 2]
        kk = k + 1
        # ---- a stubbed swing foot, an implausible tick
        for i in range(2):
            if paper or ft[i, FT.swinging] == 0.0 or ft[i, FT.attached] != 0.0:
                continue
            depth = (ground_height(edges, heights, stones, ft[i, FT.pos], ft[i, FT.pos + 1])
                     - ft[i, FT.pos + 2])  # fmt: skip
            if depth > CONTACT_TOL:
                fail_state[:] = s
                detail[DETAIL.which] = 1.0
                detail[DETAIL.foot] = i
                for j in range(3):
                    detail[DETAIL.pos + j] = ft[i, FT.pos + j]
                detail[DETAIL.depth] = depth
                return kk, ns, ntd, na, STUBBED, t, math.nan
        rx, ry = nom[k, 0], nom[k, 1]
        if stones.shape[0] > 0:  # the plan is the course: the stone of the coming stance
            rx, ry, _, _ = planned_stone(stones, int(wc[WC.k]))
        status, bad = plausibility_status(s[0], s[1], s[2], cs, CS.feet, fax, fay, faz, rx, ry,
                                          bounds)  # fmt: skip
        if status != 0:
            fail_state[:] = s
            return kk, ns, ntd, na, status, t, bad
        if k == nsteps:
            break
        # ---- plant over [t, t + dt]
        fe = fext[k]
        impulse[:] = 0.0
        rem = dt
        tt = t
        while rem > 1e-14:
            if cs[CS.phase] != STANCE:
                leg = int(cs[CS.leg])
                az = fe[2] / m - g
                kind = KIND.expected
                if paper:
                    tau = touchdown_within(s[2], s[5], az, guard_height(cs, cp, s), rem)
                elif ft[leg, FT.attached] != 0.0:  # falling on with the body
                    ox, oy, oz = ft[leg, FT.offset], ft[leg, FT.offset + 1], ft[leg, FT.offset + 2]
                    gz = ground_height(edges, heights, stones, s[0] + ox, s[1] + oy)
                    tau = touchdown_within(s[2], s[5], az, gz - oz, rem)
                    kind = KIND.late
                else:
                    tau = touchdown_within(s[2], s[5], az, world_guard(cs, wc, cp, s), rem)
                    tc, depth = _first_contact(swing, ground, leg, tt,
                                               rem if tau < 0.0 else tau, s, fe, m, g,
                                               dt)  # fmt: skip
                    if not (tc < 0.0 or (tau >= 0.0 and tc >= tau - 1e-9)):
                        if depth <= RISER_DEPTH:  # down onto higher ground: stance there
                            tau = tc
                            kind = KIND.early
                        else:  # into the face of a step
                            cx, cy, cz = _ballistic(s, tc, fe, m, g)
                            x, y, z, _, _ = foot_at(swing, leg, tt + tc, cx, cy, cz, dt)
                            fail_state[:] = s
                            detail[DETAIL.which] = 2.0
                            detail[DETAIL.foot] = leg
                            detail[DETAIL.pos] = x
                            detail[DETAIL.pos + 1] = y
                            detail[DETAIL.pos + 2] = z
                            detail[DETAIL.depth] = depth
                            return kk, ns, ntd, na, STUBBED, tt + tc, math.nan
                h = rem if tau < 0.0 else tau
                na = _record_apex(ap, na, tt, s, fe, m, g, h)
                flight_advance(s, h, fe, m, g)
                tt += h
                rem -= h
                if tau < 0.0:
                    break
                landed = True
                if paper:  # the foot put at the plan's mean CMP
                    aim_x = cs[CS.target + 2 * leg]
                    aim_y = cs[CS.target + 2 * leg + 1]
                    status = controller_touchdown(cs, cp, tt, s)
                    if status != 0:
                        fail_state[:] = s
                        return kk, ns, ntd, na, status, tt, math.nan
                    x, y, gz = cs[CS.foot], cs[CS.foot + 1], cs[CS.foot + 2]
                    _touchdown_row(tds[ntd], tt, leg, x, y, gz, kind)
                    ntd += 1
                else:  # the landing foot: a touchdown where it is, or on down with the body
                    x, y, z, _, _ = foot_at(swing, leg, tt, s[0], s[1], s[2], dt)
                    gz = ground_height(edges, heights, stones, x, y)
                    course = stones.shape[0] > 0
                    over_pit = course and gz <= heights[0]
                    landed = not (z - gz > CONTACT_TOL and not over_pit)
                    if not landed:
                        foot_attach(ft, leg, x - s[0], y - s[1], z - s[2])
                    else:
                        row = tds[ntd]
                        _touchdown_row(row, tt, leg, x, y, gz, kind)
                        ntd += 1
                        missed = 0.0
                        if course and z - gz > CONTACT_TOL:  # still above the pit: a fall
                            row[TD.kind] = KIND.pit
                            missed = 3.0
                        elif course and not on_planned_stone(
                                stones, int(wc[WC.k]), x, y, stone_under(stones, x, y)):
                            missed = 4.0
                        if missed != 0.0:
                            fail_state[:] = s
                            detail[DETAIL.which] = missed
                            detail[DETAIL.foot] = leg
                            detail[DETAIL.pos] = x
                            detail[DETAIL.pos + 1] = y
                            detail[DETAIL.pos + 2] = gz
                            return kk, ns, ntd, na, MISSED_STONE, tt, math.nan
                        if kind == KIND.early:
                            counts[EV.early] += 1
                        elif kind == KIND.late:
                            counts[EV.late] += 1
                        foot_plant(ft, leg, x, y, gz)
                        status = world_touchdown(cs, wc, cp, tt, s, gz, x, y, know, ground)
                        if status != 0:
                            fail_state[:] = s
                            return kk, ns, ntd, na, status, tt, math.nan
                        other = 1 - leg
                        foot_set_target(swing, ground, other, cs[CS.target + 2 * other],
                                        cs[CS.target + 2 * other + 1], wc[WC.target_z + other],
                                        cs[CS.t_arrive + other], dt)  # fmt: skip
                if landed:  # the stance starts: its record, its plan and foot
                    _copy_stance(cs, plan_buf, foot)
                    r = st[ns]
                    _record_touchdown(r, tt, s, cs)
                    r[ST.floor] = gz
                    r[ST.kind] = kind
                    r[ST.maxleg] = 0.0
                    ns += 1
            else:
                ts = cs[CS.ts]
                h = min(rem, cp[CP.t_s] - ts)
                for j in range(3):  # nodes ts, ts + 0.5 h, ts + h: (0.5 j) h is exact
                    fx, fy, fz = commanded_leg_force(ts + 0.5 * j * h, pz, px, py, mc, gc, fh,
                                                     fb)  # fmt: skip
                    f_leg[j, 0] = fx
                    f_leg[j, 1] = fy
                    f_leg[j, 2] = fz
                over, capped = stance_rk4(s, h, f_leg, foot, fe, m, g, projection, work, limits)
                counts[EV.leg_overstretched] += int(over)
                counts[EV.force_capped] += int(capped)
                for i in range(3):  # Simpson's rule: exact for Eq. 28's polynomial
                    impulse[i] += h * (f_leg[0, i] + 4.0 * f_leg[1, i] + f_leg[2, i]) / 6.0
                tt += h
                rem -= h
                r = st[ns - 1]
                d = math.sqrt((s[0] - foot[0]) ** 2 + (s[1] - foot[1]) ** 2
                              + (s[2] - foot[2]) ** 2)  # fmt: skip
                r[ST.maxleg] = max(r[ST.maxleg], d)
                if controller_advance(cs, cp, tt, h):
                    wc[WC.k] += 1.0
                    r[ST.t_to] = tt
                    for j in range(6):
                        r[ST.to + j] = s[j]
                    if not paper:
                        foot_lift(ft, 1 - int(cs[CS.leg]), tt)
            finite = True
            for i in range(6):
                finite = finite and math.isfinite(s[i])
            if not finite:
                fail_state[:] = s
                return kk, ns, ntd, na, NON_FINITE, tt, math.nan
            if s[2] <= ground_height(edges, heights, stones, s[0], s[1]):
                fail_state[:] = s
                return kk, ns, ntd, na, COM_BELOW_GROUND, tt, math.nan
        if max_stances > 0 and wc[WC.k] >= max_stances:
            break
    return kk, ns, ntd, na, 0, math.nan, math.nan


@jit_inline
def _touchdown_row(row, t, leg, x, y, z, kind):
    row[TD.t] = t
    row[TD.leg] = leg
    row[TD.foot] = x
    row[TD.foot + 1] = y
    row[TD.foot + 2] = z
    row[TD.kind] = kind


def ground_twin(ground):
    """:func:`world_loop` as Python (:func:`runlab._jit.python_twin`: its own code and its
    callees' on the way to the ground), with ``ground``'s methods in place of the ground
    table's kernels: the loop on a ground that has no table. Called as :func:`world_loop`,
    with an empty table (no edges, no stones, ``heights[0]`` the start's floor)."""
    project = getattr(ground, "project", None)
    many = getattr(ground, "heights_at", None)

    def height(edges, heights, stones, x, y):
        return float(ground.height_at(x, y))

    def heights_(edges, heights, stones, x, y):
        if many is None:
            return float(ground.height_at(x, y))
        return float(many(np.array([x]), np.array([y]))[0])

    def margin(edges, x, y):
        return float(ground.margin(x, y))

    def proj(edges, heights, x, y, height, inset):
        gx, gy = project(x, y, height, inset)
        return float(gx), float(gy)

    return python_twin(world_loop, {ground_height: height, ground_heights: heights_,
                                    ground_margin: margin, ground_project: proj})  # fmt: skip

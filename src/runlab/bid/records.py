"""The records of the BID loop (:func:`runlab.bid.world_loop.world_loop`): the columns of
its per-tick (:data:`R`) and per-stance (:data:`ST`) records, its inputs at the ticks
(:class:`Series`) and the plant's parameters (:class:`PlantParams`), and the kernels that
write a tick, a stance's leg force, an apex and a touchdown."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from runlab._jit import jit_inline
from runlab.bid.controller import (
    CP,
    CS,
    commanded_leg_force,
)
from runlab.bid.horizontal import cmp_limit
from runlab.bid.planner import PV
from runlab.bid.plant import limited_leg_force
from runlab.layout import layout

#: Columns of the per-tick record: the CoM state (6), phase, leg, feet (2 x 3), foot targets
#: (2 x 2), commanded and applied leg force (3 each), CMP (2), and the known external force
#: f_hat (3: the observer's estimate; zero without).
R = layout("TickRecord", state=6, phase=1, leg=1, feet=6, targets=4, fcmd=3, fapp=3, cmp=2,
           fhat=3)  # fmt: skip
#: Columns of the per-stance record (a row is written at touchdown, complete at take-off):
#: touchdown and take-off times, leg, foot (3), plan (17), the states at touchdown and at
#: take-off (6 each), the planned CoM at TD2 (2), the longest leg, the floor under the
#: stance [m] and the touchdown's kind (:data:`runlab.bid.world_loop.KIND`).
ST = layout("StanceRecord", t_td=1, t_to=1, leg=1, foot=3, plan=17, td=6, to=6, target2=2,
            maxleg=1, floor=1, kind=1)  # fmt: skip


class Series(NamedTuple):
    """The run's inputs at the ticks: the joystick's nominal CoM (N + 1, 2) [m], its input
    (N + 1, 3) [m/s, m/s, rad/s], the heading (N + 1,) [rad] and the external force
    (N + 1, 3) [N]."""

    nom: np.ndarray
    cmd: np.ndarray
    phi: np.ndarray
    fext: np.ndarray


class PlantParams(NamedTuple):
    """The point-mass plant: mass [kg], gravity [m/s^2], the floor [m], Eq. (29)'s force
    projection (bool) and the leg's limits ``(max_length, max_force)`` [m, N]
    (:func:`runlab.bid.plant.limited_leg_force`; ``inf``: none)."""

    m: float
    g: float
    z_floor: float
    projection: bool
    limits: tuple


def tick_records(n: int) -> np.ndarray:
    """Zeroed per-tick records (at least ``n + 1`` ticks, ``R.size`` columns) for the loop.

    Column-major storage behind a (tick, column) view: the loop writes ``rec[k, c]`` and
    every time series of a run is a view of contiguous columns, not a copy (copies cost ~20%
    of a run). One spare tick keeps the array column-major only: a one-tick array would be
    row-major as well, a second type the loop would be compiled for anew (tens of seconds).
    """
    return np.zeros((R.size, n + 2)).T


@jit_inline
def _record_tick(rec, k, s, cs):
    """Record the state and the controller's outputs at tick ``k``; in flight the CMP column
    holds the next foot target."""
    for i in range(6):
        rec[k, R.state + i] = s[i]
    rec[k, R.phase] = cs[CS.phase]
    rec[k, R.leg] = cs[CS.leg]
    for i in range(6):
        rec[k, R.feet + i] = cs[CS.feet + i]
    for i in range(4):
        rec[k, R.targets + i] = cs[CS.target + i]
    leg = int(cs[CS.leg])
    rec[k, R.cmp] = cs[CS.target + 2 * leg]
    rec[k, R.cmp + 1] = cs[CS.target + 2 * leg + 1]


@jit_inline
def _record_leg_force(rec, k, s, ts, cp, plan, foot, m, g, z_floor, projection, fh, fb, limits,
                      use_aim, aim):  # fmt: skip
    """Record the commanded and the applied leg force, and the CMP of the latter, in stance.
    At a vanishing force the CMP is the limit of the plan's (Eq. 21), or the ``aim``."""
    pz, px, py = plan
    fdx, fdy, fdz = commanded_leg_force(ts, pz, px, py, cp[CP.m], cp[CP.g], fh, fb)
    fax, fay, faz, _, _ = limited_leg_force(fdx, fdy, fdz, s[0], s[1], s[2], foot, projection,
                                            limits[0], limits[1])  # fmt: skip
    rec[k, R.fcmd] = fdx
    rec[k, R.fcmd + 1] = fdy
    rec[k, R.fcmd + 2] = fdz
    rec[k, R.fapp] = fax
    rec[k, R.fapp + 1] = fay
    rec[k, R.fapp + 2] = faz
    if faz > 1e-9 * m * g:  # CMP of the applied force
        h = (s[2] - z_floor) / faz
        rec[k, R.cmp] = s[0] - fax * h
        rec[k, R.cmp + 1] = s[1] - fay * h
    elif use_aim:
        rec[k, R.cmp] = aim[0]
        rec[k, R.cmp + 1] = aim[1]
    else:  # force vanishes at TD and TO: the limit of the plan's CMP (Eq. 21)
        rec[k, R.cmp] = cmp_limit(ts, cp[CP.t_s], px, pz, z_floor)
        rec[k, R.cmp + 1] = cmp_limit(ts, cp[CP.t_s], py, pz, z_floor)


@jit_inline
def _record_apex(ap, na, t, s, fe, m, g, h):
    """Record the apex of the flight step ``[t, t + h]`` if it lies inside; return the count."""
    az = fe[2] / m - g
    vz0 = s[5]
    if vz0 > 0.0 and vz0 + az * h <= 0.0 and na < ap.shape[0]:
        ta = -vz0 / az
        ap[na, 0] = t + ta
        ap[na, 1] = s[0] + s[3] * ta + 0.5 * fe[0] / m * ta * ta
        ap[na, 2] = s[1] + s[4] * ta + 0.5 * fe[1] / m * ta * ta
        ap[na, 3] = s[2] + vz0 * ta + 0.5 * az * ta * ta
        na += 1
    return na


@jit_inline
def _record_touchdown(row, t, s, cs):
    """Record a touchdown at ``t``: leg, foot, plan, state and the planned CoM at TD2."""
    row[ST.t_td] = t
    row[ST.leg] = cs[CS.leg]
    for j in range(3):
        row[ST.foot + j] = cs[CS.foot + j]
    for j in range(17):
        row[ST.plan + j] = cs[CS.plan + j]
    for j in range(6):
        row[ST.td + j] = s[j]
    row[ST.target2] = cs[CS.pv + PV.target2]
    row[ST.target2 + 1] = cs[CS.pv + PV.target2 + 1]


@jit_inline
def _copy_stance(cs, plan, foot):
    """Copy the controller's stance plan (17,) and stance foot (3,) out of ``cs``."""
    for j in range(17):
        plan[j] = cs[CS.plan + j]
    for j in range(3):
        foot[j] = cs[CS.foot + j]

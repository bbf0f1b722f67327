"""The records of the BID loop (:func:`runlab.bid.world_loop.world_loop`): the columns of
its per-tick (``R_*``) and per-stance (``ST_*``) records, its inputs at the ticks
(:class:`Series`) and the plant's parameters (:class:`PlantParams`), and the kernels that
write a tick, a stance's leg force, an apex and a touchdown."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from runlab._jit import jit_inline
from runlab.bid.controller import (
    CP_G,
    CP_M,
    CP_T_S,
    CS_FEET,
    CS_FOOT,
    CS_LEG,
    CS_PHASE,
    CS_PLAN,
    CS_PV,
    CS_TARGET,
    commanded_leg_force,
)
from runlab.bid.horizontal import cmp_limit
from runlab.bid.planner import PV_TARGET2
from runlab.bid.plant import limited_leg_force

# Columns of the per-tick record (prefix R_).
R_STATE = 0  # 6
R_PHASE = 6
R_LEG = 7
R_FEET = 8  # 2 x 3
R_TARGETS = 14  # 2 x 2
R_FCMD = 18  # 3
R_FAPP = 21  # 3
R_CMP = 24  # 2
R_FHAT = 26  # 3: the known external force f_hat (the observer's estimate; zero without)
R_SIZE = 29
# Columns of the per-stance record (prefix ST_; a row is written at touchdown, complete at
# take-off).
ST_T_TD = 0
ST_T_TO = 1
ST_LEG = 2
ST_FOOT = 3  # 3
ST_PLAN = 6  # 17
ST_TD = 23  # 6
ST_TO = 29  # 6
ST_TARGET2 = 35  # 2
ST_MAXLEG = 37
ST_FLOOR = 38  # the floor under the stance [m]
ST_KIND = 39  # the touchdown's kind (runlab.bid.world_loop.KIND)
ST_SIZE = 40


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
    """Zeroed per-tick records (at least ``n + 1`` ticks, ``R_SIZE`` columns) for the loop.

    Column-major storage behind a (tick, column) view: the loop writes ``rec[k, c]`` and
    every time series of a run is a view of contiguous columns, not a copy (copies cost ~20%
    of a run). One spare tick keeps the array column-major only: a one-tick array would be
    row-major as well, a second type the loop would be compiled for anew (tens of seconds).
    """
    return np.zeros((R_SIZE, n + 2)).T


@jit_inline
def _record_tick(rec, k, s, cs):
    """Record the state and the controller's outputs at tick ``k``; in flight the CMP column
    holds the next foot target."""
    for i in range(6):
        rec[k, R_STATE + i] = s[i]
    rec[k, R_PHASE] = cs[CS_PHASE]
    rec[k, R_LEG] = cs[CS_LEG]
    for i in range(6):
        rec[k, R_FEET + i] = cs[CS_FEET + i]
    for i in range(4):
        rec[k, R_TARGETS + i] = cs[CS_TARGET + i]
    leg = int(cs[CS_LEG])
    rec[k, R_CMP] = cs[CS_TARGET + 2 * leg]
    rec[k, R_CMP + 1] = cs[CS_TARGET + 2 * leg + 1]


@jit_inline
def _record_leg_force(rec, k, s, ts, cp, plan, foot, m, g, z_floor, projection, fh, fb, limits,
                      use_aim, aim):  # fmt: skip
    """Record the commanded and the applied leg force, and the CMP of the latter, in stance.
    At a vanishing force the CMP is the limit of the plan's (Eq. 21), or the ``aim``."""
    pz, px, py = plan
    fdx, fdy, fdz = commanded_leg_force(ts, pz, px, py, cp[CP_M], cp[CP_G], fh, fb)
    fax, fay, faz, _, _ = limited_leg_force(fdx, fdy, fdz, s[0], s[1], s[2], foot, projection,
                                            limits[0], limits[1])  # fmt: skip
    rec[k, R_FCMD] = fdx
    rec[k, R_FCMD + 1] = fdy
    rec[k, R_FCMD + 2] = fdz
    rec[k, R_FAPP] = fax
    rec[k, R_FAPP + 1] = fay
    rec[k, R_FAPP + 2] = faz
    if faz > 1e-9 * m * g:  # CMP of the applied force
        h = (s[2] - z_floor) / faz
        rec[k, R_CMP] = s[0] - fax * h
        rec[k, R_CMP + 1] = s[1] - fay * h
    elif use_aim:
        rec[k, R_CMP] = aim[0]
        rec[k, R_CMP + 1] = aim[1]
    else:  # force vanishes at TD and TO: the limit of the plan's CMP (Eq. 21)
        rec[k, R_CMP] = cmp_limit(ts, cp[CP_T_S], px, pz, z_floor)
        rec[k, R_CMP + 1] = cmp_limit(ts, cp[CP_T_S], py, pz, z_floor)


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
    row[ST_T_TD] = t
    row[ST_LEG] = cs[CS_LEG]
    for j in range(3):
        row[ST_FOOT + j] = cs[CS_FOOT + j]
    for j in range(17):
        row[ST_PLAN + j] = cs[CS_PLAN + j]
    for j in range(6):
        row[ST_TD + j] = s[j]
    row[ST_TARGET2] = cs[CS_PV + PV_TARGET2]
    row[ST_TARGET2 + 1] = cs[CS_PV + PV_TARGET2 + 1]


@jit_inline
def _copy_stance(cs, plan, foot):
    """Copy the controller's stance plan (17,) and stance foot (3,) out of ``cs``."""
    for j in range(17):
        plan[j] = cs[CS_PLAN + j]
    for j in range(3):
        foot[j] = cs[CS_FOOT + j]

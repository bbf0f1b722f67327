"""Closed-loop simulation of the point-mass biped under BID control: controller + plant.

The loop only connects :mod:`runlab.bid.controller` (the state machine of Sec. III-A) to
:mod:`runlab.bid.plant` (the point mass) and records. The controller runs at a fixed sampling
time ``dt`` (1 ms by default). In flight the plant is ballistic, so the guard crossing (CoM
below the controller's ``z_TD`` with ``zdot < 0``) is located exactly inside the tick; there
the controller plans the stance from the touchdown state. In stance the plant integrates the
controller's force law (28) through the point-foot leg (29) with one RK4 step per tick; the
controller takes off exactly ``T_s`` after touchdown. External forces are held constant over
each tick.

A failure (CoM at or below the floor, a touchdown height at or below the floor, a plan that
does not exist, a non-finite state, or a run that has left the physical: a leg, a leg force
or a CoM offset from the joystick's plan beyond :class:`~runlab.bid.plausibility.Plausibility`,
checked at every tick) stops the run: the result carries a
:class:`~runlab.hybrid.failure.Failure` with the reason, a message (naming the offending
value), the time and the state; no NaN is produced.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from runlab._jit import jit, jit_inline
from runlab.bid import plant
from runlab.bid.controller import (
    CP_G,
    CP_M,
    CP_T_S,
    CS_FB,
    CS_FEET,
    CS_FHAT,
    CS_FOOT,
    CS_LEG,
    CS_PHASE,
    CS_PLAN,
    CS_PV,
    CS_TARGET,
    CS_TS,
    STANCE,
    BIDController,
    commanded_leg_force,
    controller_advance,
    controller_tick,
    controller_touchdown,
    guard_height,
)
from runlab.bid.horizontal import cmp_limit
from runlab.bid.observer import OB_F_HAT, OB_SIZE, observe_tick
from runlab.bid.params import BIDParams
from runlab.bid.planner import PV_TARGET2, STATUS_MESSAGES, STATUS_REASONS
from runlab.bid.plant import (
    NO_LIMITS,
    flight_advance,
    limited_leg_force,
    sample_force,
    stance_rk4,
    state_status,
    touchdown_within,
)
from runlab.bid.plausibility import STATUS_REASONS as PLAUSIBILITY_REASONS
from runlab.bid.plausibility import Plausibility, plausibility_status
from runlab.bid.steering import integrate_joystick, sample_joystick
from runlab.bid.vertical import INPUT_LIMIT
from runlab.errors import InvalidParameter
from runlab.hybrid.failure import Failure, HasFailure
from runlab.parameters import real, vector

REASONS = {**STATUS_REASONS, **plant.STATUS_REASONS, **PLAUSIBILITY_REASONS}
MESSAGES = {**STATUS_MESSAGES, **plant.STATUS_MESSAGES}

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
ST_SIZE = 38
# Counts of the limit events (prefix N_).
N_OVERSTRETCHED = 0  # stance steps with the leg beyond its longest
N_FORCE_CAPPED = 1  # stance steps with the leg force at its cap
N_SIZE = 2


class WorldInputs(NamedTuple):
    """The loop's inputs beyond the paper (:class:`runlab.bid.world.WorldOptions` on the
    flat floor); :data:`PAPER` is the paper's BID.

    Attributes
    ----------
    observer : numpy.ndarray
        State (``runlab.bid.observer.OB_*``) of the momentum observer.
    observer_tau : float
        Its time constant [s]; 0: no observer (``f_hat`` stays zero).
    noise : numpy.ndarray
        (N + 1, 3): the noise [m/s] on the observer's velocity sample at each tick; (0, 3):
        exact samples.
    limits : tuple of float
        ``(max_length, max_force)`` [m, N] of the leg (:func:`runlab.bid.plant.
        limited_leg_force`); ``(inf, inf)``: none.
    max_stances : int
        Stop at the take-off of that many stances; 0: run for the duration.
    record_aim : bool
        Record in stance the stance leg's foot target where it was aimed at the last flight
        tick, and that aim as the CMP of a vanishing leg force (the world's records), instead
        of the foot the touchdown plan put and the limit of Eq. (21) (the paper's).
    """

    observer: np.ndarray
    observer_tau: float
    noise: np.ndarray
    limits: tuple[float, float]
    max_stances: int
    record_aim: bool


class Series(NamedTuple):
    """The run's inputs at the ticks: the joystick's nominal CoM (N + 1, 2) [m], its input
    (N + 1, 3) [m/s, m/s, rad/s], the heading (N + 1,) [rad] and the external force
    (N + 1, 3) [N]."""

    nom: np.ndarray
    cmd: np.ndarray
    phi: np.ndarray
    fext: np.ndarray


class PlantParams(NamedTuple):
    """The point-mass plant: mass [kg], gravity [m/s^2], the floor [m] and Eq. (28)'s force
    projection (bool)."""

    m: float
    g: float
    z_floor: float
    projection: bool


class LoopRecords(NamedTuple):
    """Where :func:`_loop` records: ticks ``rec`` (``R_*``), stances ``st`` (``ST_*``),
    apexes ``ap`` (t, x, y, z) and the limit events ``counts`` (``N_*``)."""

    rec: np.ndarray
    st: np.ndarray
    ap: np.ndarray
    counts: np.ndarray


def paper_inputs() -> WorldInputs:
    """The inputs of the paper's BID: no observer, no limits, no stop."""
    return WorldInputs(np.zeros(OB_SIZE), 0.0, np.zeros((0, 3)), NO_LIMITS, 0, False)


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


@jit
def _loop(s, dt, nsteps, series, cs, cp, plant, out, bounds, world):
    """Run controller and plant over ``nsteps`` ticks from the CoM state ``s`` (6,) at
    ``dt`` [s]: the inputs ``series`` (:class:`Series`), the controller's state ``cs`` and
    parameters ``cp``, the plant (:class:`PlantParams`), recording into ``out``
    (:class:`LoopRecords`), with the plausibility ``bounds`` and the inputs beyond the paper
    ``world`` (:class:`WorldInputs`).

    Returns ``(k, stances, apexes, status, t_fail, value)``: ``k`` the last tick (one past it
    when the plant failed inside it or a recorded tick was implausible), the counts of
    recorded stances and apexes, and the offending value of a plausibility failure.
    """
    nom, cmd, phi, fext = series
    m, g, z_floor, projection = plant
    rec, st, ap, counts = out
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
    mc = cp[CP_M]
    gc = cp[CP_G]
    ob = world.observer
    tau_ob = world.observer_tau
    noise = world.noise
    limits = world.limits
    impulse = np.zeros(3)  # commanded leg-force impulse over the last tick [N s]
    aim_x = aim_y = 0.0  # the stance leg's foot target at its last flight tick
    ns = 0
    na = 0
    n_to = 0  # take-offs
    status = 0
    t_fail = math.nan
    maxleg = 0.0
    k = 0
    for k in range(nsteps + 1):
        t = k * dt
        if tau_ob > 0.0:  # the observer samples the velocity at the tick
            observe_tick(ob, s, noise, k, mc, gc, tau_ob, dt, impulse)
            for i in range(3):
                cs[CS_FHAT + i] = ob[OB_F_HAT + i]
                rec[k, R_FHAT + i] = ob[OB_F_HAT + i]
        status = controller_tick(cs, cp, t, s, nom[k, 0], nom[k, 1], cmd[k, 0], cmd[k, 1],
                                 phi[k], cmd[k, 2])  # fmt: skip
        if status != 0:
            t_fail = t
            break
        # The known force and the stance feedback change only at the ticks.
        fh = (cs[CS_FHAT], cs[CS_FHAT + 1], cs[CS_FHAT + 2])
        fb = (cs[CS_FB], cs[CS_FB + 1], cs[CS_FB + 2])
        _record_tick(rec, k, s, cs)
        fx = fy = fz = 0.0
        if cs[CS_PHASE] == STANCE:
            if world.record_aim:
                leg = int(cs[CS_LEG])
                rec[k, R_TARGETS + 2 * leg] = aim_x
                rec[k, R_TARGETS + 2 * leg + 1] = aim_y
            _record_leg_force(rec, k, s, cs[CS_TS], cp, plan, foot, m, g, z_floor, projection,
                              fh, fb, limits, world.record_aim, (aim_x, aim_y))  # fmt: skip
            fx, fy, fz = rec[k, R_FAPP], rec[k, R_FAPP + 1], rec[k, R_FAPP + 2]
        status, bad = plausibility_status(s[0], s[1], s[2], cs, CS_FEET, fx, fy, fz, nom[k, 0],
                                          nom[k, 1], bounds)  # fmt: skip
        if status != 0:
            return k + 1, ns, na, status, t, bad
        if k == nsteps:
            break
        # ---------------- plant over [t, t + dt]
        fe = fext[k]
        rem = dt
        tt = t
        impulse[:] = 0.0
        while rem > 1e-14 and status == 0:
            if cs[CS_PHASE] != STANCE:
                z_td = guard_height(cs, cp, s)
                tau = touchdown_within(s[2], s[5], fe[2] / m - g, z_td, rem)
                h = rem if tau < 0.0 else tau
                na = _record_apex(ap, na, tt, s, fe, m, g, h)
                flight_advance(s, h, fe, m, g)
                tt += h
                rem -= h
                if tau < 0.0:
                    break
                leg = int(cs[CS_LEG])
                aim_x = cs[CS_TARGET + 2 * leg]
                aim_y = cs[CS_TARGET + 2 * leg + 1]
                status = controller_touchdown(cs, cp, tt, s)
                if status != 0:
                    break
                _copy_stance(cs, plan_buf, foot)
                maxleg = 0.0
                if ns < st.shape[0]:
                    _record_touchdown(st[ns], tt, s, cs)
            else:
                ts = cs[CS_TS]
                h = min(rem, cp[CP_T_S] - ts)
                for j in range(3):  # nodes ts, ts + 0.5 h, ts + h: (0.5 j) h is exact
                    fx, fy, fz = commanded_leg_force(ts + 0.5 * j * h, pz, px, py, mc, gc, fh,
                                                     fb)  # fmt: skip
                    f_leg[j, 0] = fx
                    f_leg[j, 1] = fy
                    f_leg[j, 2] = fz
                over, capped = stance_rk4(s, h, f_leg, foot, fe, m, g, projection, work, limits)
                counts[N_OVERSTRETCHED] += int(over)
                counts[N_FORCE_CAPPED] += int(capped)
                for i in range(3):  # Simpson's rule: exact for Eq. 28's polynomial
                    impulse[i] += h * (f_leg[0, i] + 4.0 * f_leg[1, i] + f_leg[2, i]) / 6.0
                tt += h
                rem -= h
                d = math.sqrt((s[0] - foot[0]) ** 2 + (s[1] - foot[1]) ** 2
                              + (s[2] - foot[2]) ** 2)  # fmt: skip
                maxleg = max(maxleg, d)
                took_off = controller_advance(cs, cp, tt, h)
                if took_off:
                    n_to += 1
                if took_off and ns < st.shape[0]:
                    st[ns, ST_T_TO] = tt
                    st[ns, ST_MAXLEG] = maxleg
                    for j in range(6):
                        st[ns, ST_TO + j] = s[j]
                    ns += 1
            status = state_status(s, z_floor)
        if status != 0:
            return k + 1, ns, na, status, tt, math.nan
        if world.max_stances > 0 and n_to >= world.max_stances:
            return k, ns, na, 0, math.nan, math.nan
    return min(k, nsteps), ns, na, status, t_fail, math.nan


@dataclass
class BIDRun(HasFailure):
    """Time series and events of a closed-loop BID run.

    Per control tick ``k`` (time ``t[k]``, state at the start of the tick and the commands
    computed there):

    Attributes
    ----------
    t : (N,) ndarray
        Time [s].
    pos, vel : (N, 3) ndarray
        CoM position [m] and velocity [m/s].
    phase : (N,) ndarray of int
        0 flight, 1 stance.
    leg : (N,) ndarray of int
        Stance leg in stance, next stance leg in flight (0 left, 1 right).
    feet : (N, 2, 3) ndarray
        Foot positions [m] (left, right).
    foot_targets : (N, 2, 2) ndarray
        Current foot targets (mean CMPs of the previewed stances) [m].
    force_cmd : (N, 3) ndarray
        Desired leg force ``F_leg,des`` of Eq. (28) [N] (zero in flight).
    force_leg : (N, 3) ndarray
        Applied leg force [N] (after Eq. 29 when ``projection``).
    force_ext : (N, 3) ndarray
        External force [N].
    cmp : (N, 2) ndarray
        CMP of the applied leg force [m] in stance; in flight the next foot target.
    ref_pos : (N, 2) ndarray
        Joystick's nominal (sway-free) CoM position [m].
    ref_heading : (N,) ndarray
        Nominal heading [rad].
    joystick : (N, 3) ndarray
        Joystick input ``(xdot, ydot, yaw rate)``.
    stances : dict of ndarray
        Per stance: ``t_td``, ``t_to``, ``leg``, ``foot`` (3), ``plan`` (17: pz, px, py),
        ``td_state`` (6), ``to_state`` (6), ``target2`` (2, the desired CoM at the next
        touchdown), ``max_leg_length``.
    apexes : dict of ndarray
        ``t`` and ``pos`` (3) of every flight apex.
    failure : runlab.hybrid.failure.Failure or None
        Why, when [s] and in which CoM state (6,) the run stopped early; ``None`` if it did
        not (then :attr:`fell` is False).
    wall_time_s : float
    """

    params: BIDParams
    dt: float
    t: np.ndarray
    pos: np.ndarray
    vel: np.ndarray
    phase: np.ndarray
    leg: np.ndarray
    feet: np.ndarray
    foot_targets: np.ndarray
    force_cmd: np.ndarray
    force_leg: np.ndarray
    force_ext: np.ndarray
    cmp: np.ndarray
    ref_pos: np.ndarray
    ref_heading: np.ndarray
    joystick: np.ndarray
    stances: dict = field(default_factory=dict)
    apexes: dict = field(default_factory=dict)
    failure: Failure | None = None
    wall_time_s: float = 0.0

    @property
    def control_steps(self) -> int:
        """Number of control ticks executed."""
        return max(self.t.size - 1, 0)

    @property
    def sim_time_s(self) -> float:
        """Simulated time [s]."""
        return float(self.failure.time if self.fell else (self.t[-1] if self.t.size else 0.0))

    def summary(self) -> dict:
        """JSON-ready common summary: fell, failure, times, steps."""
        f = self.failure
        return {
            "fell": self.fell,
            "failure_reason": None if f is None else f.reason,
            "failure_time_s": None if f is None else f.time,
            "failure_state": None if f is None else [float(v) for v in f.state],
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "control_steps": self.control_steps,
            "stances": int(self.stances["t_td"].size) if self.stances else 0,
        }


def _failure(status: int, t: float, state: np.ndarray, value: float = math.nan,
             bounds: Plausibility | None = None) -> Failure:  # fmt: skip
    """The failure record: the reason, and a message naming the value (a plausibility bound
    passed), the time and the CoM state."""
    x, y, z = state[:3]
    what = MESSAGES.get(status)
    if what is None:  # a plausibility bound
        b = bounds.as_array()[status - min(PLAUSIBILITY_REASONS)]
        what = Plausibility.message(status, value, float(b))
    u, v, w = state[3:6]
    message = (f"{what}, at t = {t:.6g} s with the CoM at ({x:.4g}, {y:.4g}, {z:.4g}) m, "
               f"velocity ({u:.4g}, {v:.4g}, {w:.4g}) m/s")
    return Failure(REASONS[status], message, float(t), state.copy())


#: Longest simulated run [s] (an hour of running; the time series grow with it).
MAX_DURATION = 3600.0


@dataclass
class LoopOutput:
    """What :func:`run_loop` returns: the raw records of the compiled loop, cut to the ticks
    and stances that were recorded.

    Attributes
    ----------
    t, nom, phi, cmd, fext : ndarray
        Tick times [s], the joystick's nominal CoM (N, 2) [m] and heading [rad], its input
        (N, 3) and the external force (N, 3) [N], all ticks of the duration.
    rec : (K, R_SIZE) ndarray
        Per recorded tick (columns ``R_*``).
    st : (M, ST_SIZE) ndarray
        Per touchdown (columns ``ST_*``); the first ``stances`` rows are complete.
    stances : int
        Completed stances.
    in_stance : bool
        Whether the run ended in stance (then row ``stances`` is its touchdown).
    apexes : (A, 4) ndarray
        ``t, x, y, z`` per apex.
    counts : ndarray
        Limit events (``N_*``).
    status, t_fail, value
        The failure (0: none), its time [s] and the offending value of a plausibility bound.
    state : ndarray
        The CoM state (6,) at the end.
    wall_time_s : float
    """

    t: np.ndarray
    nom: np.ndarray
    phi: np.ndarray
    cmd: np.ndarray
    fext: np.ndarray
    rec: np.ndarray
    st: np.ndarray
    stances: int
    in_stance: bool
    apexes: np.ndarray
    counts: np.ndarray
    status: int
    t_fail: float
    value: float
    state: np.ndarray
    wall_time_s: float


def run_loop(p: BIDParams, ctrl: BIDController, s: np.ndarray, duration: float, dt: float,
             joystick, external_force, bounds: Plausibility,
             world: WorldInputs | None = None) -> LoopOutput:  # fmt: skip
    """Run the compiled loop from the CoM state ``s`` (6,) (validated; overwritten) with the
    controller ``ctrl`` (not yet started) over ``duration`` [s] at ``dt`` [s]; ``world``: the
    inputs beyond the paper (None: :func:`paper_inputs`)."""
    world = paper_inputs() if world is None else world
    n = round(duration / dt)
    t = np.arange(n + 1) * dt
    cmd = sample_joystick(joystick, t)
    nom, phi = integrate_joystick(cmd, dt, s[:2], ctrl.heading0)
    fext = sample_force(external_force, t)
    ms = int(duration / p.T_s) + 2
    # Column-major storage behind a (tick, column) view: the loop writes rec[k, c] and every
    # time series below is a view of contiguous columns, not a copy (copies cost ~20% of a run).
    rec = np.zeros((R_SIZE, n + 1)).T
    st = np.zeros((ms, ST_SIZE))
    ap = np.zeros((ms + 2, 4))
    counts = np.zeros(N_SIZE, np.int64)
    ctrl.start(0.0, s)
    t0 = time.perf_counter()
    k, ns, na, status, t_fail, bad = _loop(
        s, dt, n, Series(nom, cmd, phi, fext), ctrl.cs, ctrl.cp,
        PlantParams(float(p.m), float(p.g), float(p.z_floor), bool(p.projection)),
        LoopRecords(rec, st, ap, counts), bounds.as_array(), world)  # fmt: skip
    wall = time.perf_counter() - t0
    kk = k + 1 if status == 0 else k  # samples recorded
    return LoopOutput(t, nom, phi, cmd, fext, rec[:kk], st, ns, ctrl.phase == STANCE, ap[:na],
                      counts, status, t_fail, bad, s, wall)  # fmt: skip


def simulate(
    p: BIDParams | None = None,
    duration: float = 5.0,
    dt: float = 1e-3,
    joystick=None,
    external_force=None,
    pos0=None,
    vel0=(0.0, 0.0, 0.0),
    heading0: float = 0.0,
    first_leg: int = 0,
    touchdown_guard: str = "predicted",
    bounds: Plausibility | None = None,
) -> BIDRun:
    """Simulate the point-mass biped under BID control.

    Parameters
    ----------
    p
        Design and plant parameters (``p.projection`` selects Eq. 29); default paper values.
    duration
        Simulated time [s].
    dt
        Control sampling time [s].
    joystick
        ``t -> (xdot, ydot, yaw rate)`` [m/s, m/s, rad/s] (e.g.
        :func:`runlab.bid.steering.constant`); ``None`` stands still.
    external_force
        ``None``, a constant 3-vector [N], or a callable ``t -> (fx, fy, fz)``
        (:class:`~runlab.bid.plant.ConstantForce`, :class:`~runlab.bid.plant.WindowForce`).
    pos0, vel0
        Initial CoM state, in flight [m], [m/s]; default: at rest at the apex height
        ``(0, 0, z_floor + dz_apex)``.
    heading0
        Initial nominal heading [rad].
    first_leg
        Leg of the first stance: 0 left, 1 right.
    touchdown_guard
        ``"predicted"`` (default): touchdown when the CoM descends below the touchdown
        height that the planner previews from the current state, Eq. (7), so that the plant
        and the preview agree when Eq. (7) lowers it. ``"desired"``: below the fixed
        ``z_floor + dz_TD`` (Sec. III-A read literally); then a flight whose apex is below
        ``dz_TD`` touches down at the start of the first tick after its apex.
    bounds
        Where the run has left the physical and fails (:class:`Plausibility`; ``None``: its
        defaults, far beyond every test of the paper).

    Returns
    -------
    BIDRun
        The time series up to the end or to the failure.
    """
    p = BIDParams() if p is None else p
    if not isinstance(p, BIDParams):
        raise TypeError(f"p must be a BIDParams or None, got {type(p).__name__}")
    bounds = Plausibility() if bounds is None else bounds
    if not isinstance(bounds, Plausibility):
        raise TypeError(f"bounds must be a Plausibility or None, got {type(bounds).__name__}")
    duration = real("duration", duration, 0.0, MAX_DURATION)
    dt = real("dt", dt, 1e-5, 0.05)
    if not duration > 0:
        raise InvalidParameter("duration", duration, f"in (0, {MAX_DURATION:g}] [s]")
    ctrl = BIDController(p, joystick, first_leg=first_leg, heading0=heading0, dt=dt,
                         touchdown_guard=touchdown_guard)  # fmt: skip
    pos0 = (0.0, 0.0, p.z_floor + p.dz_apex) if pos0 is None else pos0
    pos0 = vector("pos0", pos0, 3, -INPUT_LIMIT, INPUT_LIMIT, "m")
    vel0 = vector("vel0", vel0, 3, -INPUT_LIMIT, INPUT_LIMIT, "m/s")
    if not pos0[2] > p.z_floor:
        raise InvalidParameter("pos0[2]", pos0[2], f"> z_floor = {p.z_floor:g} [m]")
    out = run_loop(p, ctrl, np.concatenate([pos0, vel0]), duration, dt, joystick,
                   external_force, bounds)  # fmt: skip
    return loop_result(p, dt, out, bounds)


def stance_table(st: np.ndarray, ns: int) -> dict:
    """The per-stance dict of a :class:`BIDRun` from the first ``ns`` rows of ``st``."""
    stcol = lambda a, w: np.ascontiguousarray(st[:ns, a : a + w])  # noqa: E731
    return {
        "t_td": st[:ns, ST_T_TD].copy(), "leg": st[:ns, ST_LEG].astype(np.int8),
        "foot": stcol(ST_FOOT, 3), "plan": stcol(ST_PLAN, 17), "td_state": stcol(ST_TD, 6),
        "to_state": stcol(ST_TO, 6), "t_to": st[:ns, ST_T_TO].copy(),
        "target2": stcol(ST_TARGET2, 2), "max_leg_length": st[:ns, ST_MAXLEG].copy(),
    }  # fmt: skip


def loop_series(p: BIDParams, dt: float, out: LoopOutput) -> dict:
    """The time series of a :class:`BIDRun` (keyword arguments) from the loop's records."""
    rec = out.rec
    kk = rec.shape[0]
    col = lambda a, w: rec[:, a : a + w]  # noqa: E731
    return dict(
        params=p, dt=dt, t=out.t[:kk], pos=col(R_STATE, 3), vel=col(R_STATE + 3, 3),
        phase=rec[:, R_PHASE].astype(np.int8), leg=rec[:, R_LEG].astype(np.int8),
        feet=col(R_FEET, 6).reshape(kk, 2, 3), foot_targets=col(R_TARGETS, 4).reshape(kk, 2, 2),
        force_cmd=col(R_FCMD, 3), force_leg=col(R_FAPP, 3), force_ext=out.fext[:kk],
        cmp=col(R_CMP, 2), ref_pos=out.nom[:kk], ref_heading=out.phi[:kk],
        joystick=out.cmd[:kk], stances=stance_table(out.st, out.stances),
        apexes={"t": out.apexes[:, 0].copy(), "pos": out.apexes[:, 1:4].copy()},
        wall_time_s=out.wall_time_s,
    )  # fmt: skip


def loop_result(p: BIDParams, dt: float, out: LoopOutput, bounds: Plausibility) -> BIDRun:
    """The :class:`BIDRun` of a :func:`run_loop`."""
    fail = _failure(out.status, out.t_fail, out.state, out.value, bounds) if out.status else None
    return BIDRun(**loop_series(p, dt, out), failure=fail)

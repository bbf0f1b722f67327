"""Closed-loop simulation of the point-mass biped under BID control (Sec. III-A state machine).

The controller runs at a fixed sampling time ``dt`` (1 ms by default). At every flight tick it
re-plans both previewed stances from the measured CoM state (Sec. III-F) and moves the swing
feet toward the foot targets. Touchdown (CoM below ``z_TD`` with ``zdot < 0``) is located
exactly inside the tick (flight is ballistic); at touchdown the stance plan is made from the
touchdown state and the foot is put on the floor at its target (the plan's mean CMP).
During stance the plan is fixed and its force law (28)-(29) is evaluated inside the plant
integration (RK4, one step per tick); take-off happens exactly ``T_s`` after touchdown.
External forces are held constant over each tick.

A failure (CoM at or below the floor, a touchdown height at or below the floor, a plan that
does not exist, a non-finite state) stops the run: the result carries the reason, the time
and the state; no NaN is produced.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from runlab.bid._jit import jit
from runlab.bid.flight import touchdown_height
from runlab.bid.horizontal import cmp_limit
from runlab.bid.params import BIDParams
from runlab.bid.planner import (
    PV_FOOT1,
    PV_FOOT2,
    PV_PX1,
    PV_PY1,
    PV_PZ1,
    PV_SIZE,
    PV_T_TD2,
    PV_TARGET2,
    STATUS_REASONS,
    preview_kernel,
)
from runlab.bid.plant import (
    applied_leg_force,
    desired_leg_force,
    flight_advance,
    sample_force,
    stance_rk4,
    touchdown_within,
)
from runlab.bid.steering import integrate_joystick, sample_joystick
from runlab.errors import InvalidParameter

COM_BELOW_FLOOR = 4
NON_FINITE_STATE = 5
REASONS = {**STATUS_REASONS, COM_BELOW_FLOOR: "com_below_floor",
           NON_FINITE_STATE: "non_finite_state"}  # fmt: skip
SWING_CLEARANCE = 0.1  # [m] apex height of the swing-foot reference above the floor


@jit
def _swing(lo, t0, target, t1, t, z_floor, out):
    """Swing-foot reference: quintic smoothstep in x, y and a quartic bump in z (Sec. III-E)."""
    tau = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
    tau = min(max(tau, 0.0), 1.0)
    s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
    out[0] = lo[0] + (target[0] - lo[0]) * s
    out[1] = lo[1] + (target[1] - lo[1]) * s
    out[2] = z_floor + 16.0 * SWING_CLEARANCE * tau * tau * (1.0 - tau) * (1.0 - tau)


@jit
def _loop(
    s, leg, dt, nsteps, nom, cmd, phi, fext,
    m, g, T_s, z_floor, dz_apex, dz_TD, d_min, sway, n_cmp, projection,
    o_state, o_phase, o_leg, o_feet, o_fcmd, o_fapp, o_cmp, o_targets,
    st_t, st_leg, st_foot, st_plan, st_td, st_to, st_tto, st_target2, st_maxleg,
    ap_t, ap_pos, fail_state, guard_desired,
):  # fmt: skip
    pv = np.zeros(PV_SIZE)
    work = np.zeros((5, 6))
    plan = np.zeros(17)
    foot = np.zeros(3)  # stance foot
    feet = np.zeros((2, 3))
    lo = np.zeros((2, 2))  # lift-off positions of the feet
    lo_t = np.zeros(2)
    target = np.zeros((2, 2))  # foot targets, per leg
    t_arrive = np.zeros(2)
    for i in range(2):
        lo[i, 0] = s[0]
        lo[i, 1] = s[1]
        feet[i, 0] = s[0]
        feet[i, 1] = s[1]
        feet[i, 2] = z_floor
        target[i, 0] = s[0]
        target[i, 1] = s[1]
    phase = 0
    ts = 0.0
    t_td = 0.0
    ns = 0
    na = 0
    status = 0
    t_fail = math.nan
    maxleg = 0.0
    for k in range(nsteps + 1):
        t = k * dt
        side = 1.0 if leg == 0 else -1.0
        # ---------------- controller at tick k
        if phase == 0:
            status = preview_kernel(
                s[0], s[1], s[2], s[3], s[4], s[5], t, False, nom[k, 0], nom[k, 1],
                cmd[k, 0], cmd[k, 1], phi[k], cmd[k, 2], side, T_s, g, z_floor, dz_apex, dz_TD,
                d_min, sway, n_cmp, pv,
            )  # fmt: skip
            if status != 0:
                t_fail = t
                break
            other = 1 - leg
            target[leg, 0] = pv[PV_FOOT1]
            target[leg, 1] = pv[PV_FOOT1 + 1]
            t_arrive[leg] = t + pv[1]
            target[other, 0] = pv[PV_FOOT2]
            target[other, 1] = pv[PV_FOOT2 + 1]
            t_arrive[other] = pv[PV_T_TD2]
            for i in range(2):
                _swing(lo[i], lo_t[i], target[i], t_arrive[i], t, z_floor, feet[i])
            fdx = fdy = fdz = fax = fay = faz = 0.0
            cx = target[leg, 0]
            cy = target[leg, 1]
        else:
            other = 1 - leg
            _swing(lo[other], lo_t[other], target[other], t_arrive[other], t, z_floor,
                   feet[other])  # fmt: skip
            fdx, fdy, fdz = desired_leg_force(ts, plan, m, g)
            fax, fay, faz = applied_leg_force(ts, s[0], s[1], s[2], foot, plan, m, g, projection)
            if faz > 1e-9 * m * g:
                h = (s[2] - z_floor) / faz
                cx = s[0] - fax * h
                cy = s[1] - fay * h
            else:  # force vanishes at TD and TO: the limit of the plan's CMP (Eq. 21)
                cx = cmp_limit(ts, T_s, plan[5:11], plan[0:5], z_floor)
                cy = cmp_limit(ts, T_s, plan[11:17], plan[0:5], z_floor)
        # ---------------- record tick k
        for i in range(6):
            o_state[k, i] = s[i]
        o_phase[k] = phase
        o_leg[k] = leg
        for i in range(2):
            for j in range(3):
                o_feet[k, i, j] = feet[i, j]
            o_targets[k, i, 0] = target[i, 0]
            o_targets[k, i, 1] = target[i, 1]
        o_fcmd[k, 0] = fdx
        o_fcmd[k, 1] = fdy
        o_fcmd[k, 2] = fdz
        o_fapp[k, 0] = fax
        o_fapp[k, 1] = fay
        o_fapp[k, 2] = faz
        o_cmp[k, 0] = cx
        o_cmp[k, 1] = cy
        if k == nsteps:
            break
        # ---------------- plant over [t, t + dt]
        fe = fext[k]
        rem = dt
        tt = t
        while rem > 1e-14 and status == 0:
            if phase == 0:
                if guard_desired:  # Sec. III-A read literally: z_TD = z_floor + dz_TD,des
                    z_td = z_floor + dz_TD
                else:  # the touchdown height that the planner previews, Eq. (7)
                    z_td = z_floor + touchdown_height(s[2], s[5], z_floor, dz_TD, d_min, g)
                az = fe[2] / m - g
                vz0 = s[5]
                tau = touchdown_within(s[2], s[5], az, z_td, rem)
                h = rem if tau < 0.0 else tau
                if vz0 > 0.0 and vz0 + az * h <= 0.0 and na < ap_t.size:  # apex inside
                    ta = -vz0 / az
                    ap_t[na] = tt + ta
                    ap_pos[na, 0] = s[0] + s[3] * ta + 0.5 * fe[0] / m * ta * ta
                    ap_pos[na, 1] = s[1] + s[4] * ta + 0.5 * fe[1] / m * ta * ta
                    ap_pos[na, 2] = s[2] + vz0 * ta + 0.5 * az * ta * ta
                    na += 1
                flight_advance(s, h, fe, m, g)
                tt += h
                rem -= h
                if tau < 0.0:
                    break
                # ---- touchdown: plan stance 1 from the touchdown state, place the foot.
                if not z_td > z_floor:
                    status = 3
                    break
                kk = tt - t
                sd = 1.0 if leg == 0 else -1.0
                status = preview_kernel(
                    s[0], s[1], s[2], s[3], s[4], s[5], tt, True,
                    nom[k, 0] + cmd[k, 0] * kk, nom[k, 1] + cmd[k, 1] * kk,
                    cmd[k, 0], cmd[k, 1], phi[k] + cmd[k, 2] * kk, cmd[k, 2], sd,
                    T_s, g, z_floor, dz_apex, dz_TD, d_min, sway, n_cmp, pv,
                )  # fmt: skip
                if status != 0:
                    break
                for i in range(5):
                    plan[i] = pv[PV_PZ1 + i]
                for i in range(6):
                    plan[5 + i] = pv[PV_PX1 + i]
                    plan[11 + i] = pv[PV_PY1 + i]
                foot[0] = pv[PV_FOOT1]
                foot[1] = pv[PV_FOOT1 + 1]
                foot[2] = z_floor
                other = 1 - leg
                target[leg, 0] = foot[0]
                target[leg, 1] = foot[1]
                target[other, 0] = pv[PV_FOOT2]
                target[other, 1] = pv[PV_FOOT2 + 1]
                t_arrive[other] = pv[PV_T_TD2]
                for j in range(3):
                    feet[leg, j] = foot[j]
                phase = 1
                ts = 0.0
                t_td = tt
                maxleg = 0.0
                if ns < st_t.size:
                    st_t[ns] = tt
                    st_leg[ns] = leg
                    for j in range(3):
                        st_foot[ns, j] = foot[j]
                    for j in range(17):
                        st_plan[ns, j] = plan[j]
                    for j in range(6):
                        st_td[ns, j] = s[j]
                    st_target2[ns, 0] = pv[PV_TARGET2]
                    st_target2[ns, 1] = pv[PV_TARGET2 + 1]
            else:
                h = min(rem, T_s - ts)
                stance_rk4(ts, s, h, foot, plan, fe, m, g, projection, work)
                ts += h
                tt += h
                rem -= h
                d = math.sqrt((s[0] - foot[0]) ** 2 + (s[1] - foot[1]) ** 2
                              + (s[2] - foot[2]) ** 2)  # fmt: skip
                maxleg = max(maxleg, d)
                if ts >= T_s - 1e-12:  # ---- take-off
                    if ns < st_t.size:
                        st_tto[ns] = tt
                        st_maxleg[ns] = maxleg
                        for j in range(6):
                            st_to[ns, j] = s[j]
                        ns += 1
                    phase = 0
                    lo[leg, 0] = foot[0]
                    lo[leg, 1] = foot[1]
                    lo_t[leg] = tt
                    leg = 1 - leg
            ok = True
            for i in range(6):
                if not math.isfinite(s[i]):
                    ok = False
            if not ok:
                status = NON_FINITE_STATE
            elif s[2] <= z_floor:
                status = COM_BELOW_FLOOR
        if status != 0:
            t_fail = tt
            for i in range(6):
                fail_state[i] = s[i]
            return k + 1, ns, na, status, t_fail, t_td
    if status != 0:
        for i in range(6):
            fail_state[i] = s[i]
    return min(k, nsteps), ns, na, status, t_fail, t_td


@dataclass
class BIDRun:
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
    failure_reason : str or None
    failure_time : float or None
    failure_state : ndarray or None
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
    failure_reason: str | None = None
    failure_time: float | None = None
    failure_state: np.ndarray | None = None
    wall_time_s: float = 0.0

    @property
    def fell(self) -> bool:
        """Whether the run stopped on a failure."""
        return self.failure_reason is not None

    @property
    def control_steps(self) -> int:
        """Number of control ticks executed."""
        return max(self.t.size - 1, 0)

    @property
    def sim_time_s(self) -> float:
        """Simulated time [s]."""
        return float(self.failure_time if self.fell else (self.t[-1] if self.t.size else 0.0))

    def summary(self) -> dict:
        """JSON-ready common summary: fell, failure, times, steps."""
        return {
            "fell": self.fell,
            "failure_reason": self.failure_reason,
            "failure_time_s": self.failure_time,
            "failure_state": None if self.failure_state is None else
            [float(v) for v in self.failure_state],
            "sim_time_s": self.sim_time_s,
            "wall_time_s": self.wall_time_s,
            "control_steps": self.control_steps,
            "stances": int(self.stances["t_td"].size) if self.stances else 0,
        }  # fmt: skip


def _vec(name, v, n):
    a = np.asarray(v, dtype=float)
    if a.shape != (n,) or not np.all(np.isfinite(a)):
        raise InvalidParameter(name, v, f"a finite vector of length {n}")
    return a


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
        ``dz_TD`` touches down at the apex.

    Returns
    -------
    BIDRun
        The time series up to the end or to the failure.
    """
    p = BIDParams() if p is None else p
    if not (math.isfinite(duration) and duration > 0):
        raise InvalidParameter("duration", duration, "a finite number > 0 [s]")
    if not (math.isfinite(dt) and 0 < dt <= p.T_s):
        raise InvalidParameter("dt", dt, f"a finite number in (0, T_s = {p.T_s:g}] [s]")
    if touchdown_guard not in ("predicted", "desired"):
        raise InvalidParameter("touchdown_guard", touchdown_guard, "'predicted' or 'desired'")
    if first_leg not in (0, 1):
        raise InvalidParameter("first_leg", first_leg, "0 (left) or 1 (right)")
    pos0 = (0.0, 0.0, p.z_floor + p.dz_apex) if pos0 is None else pos0
    pos0 = _vec("pos0", pos0, 3)
    vel0 = _vec("vel0", vel0, 3)
    if not pos0[2] > p.z_floor:
        raise InvalidParameter("pos0[2]", pos0[2], f"> z_floor = {p.z_floor:g} [m]")
    if not math.isfinite(heading0):
        raise InvalidParameter("heading0", heading0, "a finite number [rad]")
    n = round(duration / dt)
    t = np.arange(n + 1) * dt
    cmd = sample_joystick(joystick, t)
    nom, phi = integrate_joystick(cmd, dt, pos0[:2], heading0)
    fext = sample_force(external_force, t)
    ms = int(duration / p.T_s) + 2
    o = {
        "state": np.zeros((n + 1, 6)), "phase": np.zeros(n + 1, np.int8),
        "leg": np.zeros(n + 1, np.int8), "feet": np.zeros((n + 1, 2, 3)),
        "fcmd": np.zeros((n + 1, 3)), "fapp": np.zeros((n + 1, 3)), "cmp": np.zeros((n + 1, 2)),
        "targets": np.zeros((n + 1, 2, 2)),
    }  # fmt: skip
    st = {
        "t_td": np.zeros(ms), "leg": np.zeros(ms, np.int8), "foot": np.zeros((ms, 3)),
        "plan": np.zeros((ms, 17)), "td_state": np.zeros((ms, 6)),
        "to_state": np.zeros((ms, 6)), "t_to": np.zeros(ms), "target2": np.zeros((ms, 2)),
        "max_leg_length": np.zeros(ms),
    }  # fmt: skip
    ap = {"t": np.zeros(ms + 2), "pos": np.zeros((ms + 2, 3))}
    fail_state = np.zeros(6)
    s = np.concatenate([pos0, vel0])
    t0 = time.perf_counter()
    k, ns, na, status, t_fail, _ = _loop(
        s, first_leg, dt, n, nom, cmd, phi, fext,
        p.m, p.g, p.T_s, p.z_floor, p.dz_apex, p.dz_TD, p.d_apex_TD_min, p.dx_com_TD,
        p.n_cmp, p.projection,
        o["state"], o["phase"], o["leg"], o["feet"], o["fcmd"], o["fapp"], o["cmp"],
        o["targets"], st["t_td"], st["leg"], st["foot"], st["plan"], st["td_state"],
        st["to_state"], st["t_to"], st["target2"], st["max_leg_length"],
        ap["t"], ap["pos"], fail_state, touchdown_guard == "desired",
    )  # fmt: skip
    wall = time.perf_counter() - t0
    kk = k + 1 if status == 0 else k  # samples recorded
    stances = {key: v[:ns] for key, v in st.items()}
    return BIDRun(
        params=p, dt=dt, t=t[:kk], pos=o["state"][:kk, :3], vel=o["state"][:kk, 3:],
        phase=o["phase"][:kk], leg=o["leg"][:kk], feet=o["feet"][:kk],
        foot_targets=o["targets"][:kk], force_cmd=o["fcmd"][:kk], force_leg=o["fapp"][:kk],
        force_ext=fext[:kk], cmp=o["cmp"][:kk], ref_pos=nom[:kk], ref_heading=phi[:kk],
        joystick=cmd[:kk], stances=stances, apexes={"t": ap["t"][:na], "pos": ap["pos"][:na]},
        failure_reason=REASONS.get(status) if status else None,
        failure_time=float(t_fail) if status else None,
        failure_state=fail_state.copy() if status else None, wall_time_s=wall,
    )  # fmt: skip

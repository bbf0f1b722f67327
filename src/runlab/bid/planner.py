"""Two-stance preview planner (Englsberger et al., Secs. III-B to III-F, Fig. 4 and 5).

From the measured CoM state the planner predicts the next touchdown (TD1, Eqs. 5-7), plans
stance 1 (vertical Eqs. 8-17, horizontal Eqs. 18-27) with its end condition the desired CoM at
TD2, predicts the flight to TD2, and plans stance 2 toward the desired CoM at TD3. The two foot
targets are the mean CMPs of the two stances (Sec. III-E). Re-planning at every control tick of
the flight phase from the measured state is the state feedback of Sec. III-F.

The desired TD2 and TD3 CoM positions come from the joystick (Sec. III-G,
:mod:`runlab.bid.steering`): the nominal CoM and heading are extrapolated at constant joystick
input to the previewed touchdown times, and offset by ``dx_com_TD`` to the side of the
stance leg (left ``+1``, right ``-1``, alternating).

The kernel :func:`preview_kernel` writes its result into a flat array (layout :data:`PV`), so
that the closed loop can call it from compiled code; :func:`plan_preview` wraps it in a
:class:`Preview`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from runlab._jit import jit, jit_inline
from runlab.bid.flight import predict_touchdown
from runlab.bid.horizontal import chi_takeoff, horizontal_coefficients
from runlab.bid.params import BIDParams
from runlab.bid.vertical import _finite, takeoff_state, vertical_coefficients
from runlab.errors import InvalidParameter
from runlab.layout import layout

# Layout of the preview array.
#: The preview's output ``pv``: status; time to TD1 [s]; CoM position and velocity at TD1;
#: stance 1's plan (pz 5, px 6, py 6) and the flight after it; stance 2's plan and flight;
#: the feet of stances 1 and 2 (x, y) [m]; the desired CoM at TD2 and TD3 (x, y) [m]; the
#: times of TD2 and TD3 [s]; stance 1's RMS CMP deviation in x, y [m].
PV = layout("Preview", status=1, dt_td1=1, x_td1=3, v_td1=3, pz1=5, px1=6, py1=6, tf1=1,
            pz2=5, px2=6, py2=6, tf2=1, foot1=2, foot2=2, target2=2, target3=2, t_td2=1,
            t_td3=1, rms1=2)  # fmt: skip

#: Status codes of the kernels (also the failure reasons of the closed loop).
OK = 0
INFEASIBLE_VERTICAL = 1
UNDEFINED_CMP = 2
TOUCHDOWN_BELOW_FLOOR = 3
STATUS_REASONS = {
    INFEASIBLE_VERTICAL: "infeasible_vertical_plan",
    UNDEFINED_CMP: "undefined_cmp",
    TOUCHDOWN_BELOW_FLOOR: "touchdown_below_floor",
}
#: Human-readable explanation of each status code.
STATUS_MESSAGES = {
    INFEASIBLE_VERTICAL: "no vertical stance plan reaches the apex height with a positive "
    "take-off velocity (Eq. 17)",
    UNDEFINED_CMP: "the planned vertical leg force is not positive inside the stance, so the "
    "CMP (Eq. 21) is undefined",
    TOUCHDOWN_BELOW_FLOOR: "the touchdown height (Eq. 7) is at or below the floor",
}


class CoMState(NamedTuple):
    """The measured CoM state the planner starts from: time, position, velocity."""

    t: float  # [s] now
    x: float  # [m]
    y: float
    z: float
    vx: float  # [m/s]
    vy: float
    vz: float
    at_td: bool  # the state is the touchdown state itself (no flight prediction)


class Command(NamedTuple):
    """The joystick's nominal motion at the state's time (Sec. III-G) and the coming side."""

    x: float  # [m] nominal (sway-free) CoM
    y: float
    vx: float  # [m/s] held joystick velocity
    vy: float
    phi: float  # [rad] nominal heading
    yaw: float  # [rad/s] held yaw rate
    side: float  # side of the next stance leg: +1 left, -1 right


class Gait(NamedTuple):
    """The planner's fixed parameters (:class:`~runlab.bid.params.BIDParams`)."""

    T_s: float  # [s] stance time
    g: float  # [m/s^2]
    dz_apex: float  # [m] apex above the floor (Eq. 15)
    dz_TD: float  # [m] touchdown height above the floor (Eq. 7)
    d_min: float  # [m] least apex-to-touchdown drop
    sway: float  # [m] the CoM's sideways offset at touchdown (``dx_com_TD``)
    n: int  # CMP samples per stance (``n_cmp``)


class Floors(NamedTuple):
    """The floors [m] under stance 1 (TD1), stance 2 (TD2) and at TD3."""

    z1: float
    z2: float
    z3: float


class Accel(NamedTuple):
    """A known constant external acceleration [m/s^2] (a force estimate over the mass)."""

    x: float
    y: float
    z: float


class Targets(NamedTuple):
    """Explicit CoM targets [m] at TD2 and TD3 (``explicit`` false: the joystick's)."""

    explicit: bool
    x2: float
    y2: float
    x3: float
    y3: float


def gait(p: BIDParams) -> Gait:
    """The planner's fixed parameters of ``p``."""
    return Gait(p.T_s, p.g, p.dz_apex, p.dz_TD, p.d_apex_TD_min, p.dx_com_TD, p.n_cmp)


@jit
def sway_target(px, py, vx, vy, phi, yaw, dt, side, sway):
    """Nominal CoM extrapolated by ``dt`` at constant joystick input, plus the sway offset.

    The offset is ``side * sway`` along the left normal ``[-sin phi, cos phi]`` of the
    extrapolated heading ``phi + yaw dt`` (Sec. III-G).
    """
    h = phi + yaw * dt
    return (px + vx * dt - side * sway * math.sin(h), py + vy * dt + side * sway * math.cos(h))


@jit_inline
def _failed(pv, status):
    """Mark the preview ``pv`` failed with ``status``; return the status."""
    pv[PV.status] = status
    return status


@jit_inline
def _stance_then_flight(T_s, g, z_td, vz_td, z_apex, z_floor, dz_TD, d_min, pz):
    """Vertical plan of one stance (Eqs. 8-17) into ``pz``, then the flight after it (5-7).

    Returns ``(ok, z_TD, T_f, zdot_TD)``: whether the plan exists, and the next touchdown
    height [m], the flight time [s] and the vertical velocity at the next touchdown [m/s].
    """
    if vertical_coefficients(T_s, g, z_td, vz_td, z_apex, pz):
        return False, 0.0, 0.0, 0.0
    zto, vzto = takeoff_state(T_s, pz)
    z_next, tf, vz_next = predict_touchdown(zto, vzto, z_floor, dz_TD, d_min, g)
    return True, z_next, tf, vz_next


@jit
def preview_kernel(s, cmd, gp, z_floor, pv):
    """Plan both previewed stances from the CoM state; write into ``pv``; return the status.

    ``s`` (:class:`CoMState`): ``at_td`` true means the state is the touchdown state itself
    (the plan that the stance then executes); otherwise it is a flight state and TD1 is
    predicted by Eqs. (5)-(7). ``cmd`` (:class:`Command`): the joystick's nominal CoM,
    velocity, heading and yaw rate at ``s.t``, and the side of the next stance leg (+1
    left, -1 right). ``gp``: :class:`Gait`. The paper's case of :func:`preview_general`:
    one flat floor ``z_floor``, no known external force, the joystick's targets.

    The three records may come as plain tuples in their fields' order: what a Python caller
    passes (numba types a plain tuple at each call faster than a named one).
    """
    s, cmd, gp = CoMState(*s), Command(*cmd), Gait(*gp)
    return preview_general(s, cmd, gp, Floors(z_floor, z_floor, z_floor),
                           Accel(0.0, 0.0, 0.0), Targets(False, 0.0, 0.0, 0.0, 0.0), pv)


@jit
def preview_general(s, cmd, gp, floors, acc, tgt, pv):
    """:func:`preview_kernel` on uneven ground, under a known force, toward given targets.

    - ``floors`` (:class:`Floors`) [m]: the floor under stance 1 (TD1), stance 2 (TD2) and
      at TD3. Each flight's apex target is ``dz_apex`` above the higher of the floors it leaves
      and lands on (Eq. 15), its touchdown height comes from the floor it lands on (Eq. 7),
      and each stance's CMP (Eq. 21) lies on its own floor.
    - ``acc`` (:class:`Accel`) [m/s^2]: a known constant external acceleration (a force
      estimate over the mass). Flights are ballistic under ``g`` plus it (Eqs. 3-7 with the
      effective gravity ``g - az`` and horizontal ``ax``, ``ay``), and the plans leave the leg
      force zero at touchdown and take-off.
    - ``tgt`` (:class:`Targets`): with ``explicit``, the CoM targets at TD2 and TD3 are
      ``(x2, y2)``, ``(x3, y3)`` [m] instead of the joystick's (stepping stones: targets
      that put the feet on stones).
    """
    x, y, z, vx, vy, vz, t_now, at_td = s.x, s.y, s.z, s.vx, s.vy, s.vz, s.t, s.at_td
    T_s, dz_apex, dz_TD, d_min = gp.T_s, gp.dz_apex, gp.dz_TD, gp.d_min
    zf1, zf2, zf3 = floors.z1, floors.z2, floors.z3
    ax, ay = acc.x, acc.y
    ge = gp.g - acc.z
    if at_td:
        z1, dt1, vz1 = z, 0.0, vz
    else:
        z1, dt1, vz1 = predict_touchdown(z, vz, zf1, dz_TD, d_min, ge)
        if not z1 > zf1:
            return _failed(pv, TOUCHDOWN_BELOW_FLOOR)
    pv[PV.dt_td1] = dt1
    x1 = x + vx * dt1 + 0.5 * ax * dt1 * dt1
    y1 = y + vy * dt1 + 0.5 * ay * dt1 * dt1
    vx1 = vx + ax * dt1
    vy1 = vy + ay * dt1
    pv[PV.x_td1] = x1
    pv[PV.x_td1 + 1] = y1
    pv[PV.x_td1 + 2] = z1
    pv[PV.v_td1] = vx1
    pv[PV.v_td1 + 1] = vy1
    pv[PV.v_td1 + 2] = vz1
    # Stance 1, vertical, and the flight to TD2; then stance 2 and the flight to TD3.
    pz1 = pv[PV.pz1 : PV.pz1 + 5]
    pz2 = pv[PV.pz2 : PV.pz2 + 5]
    # A flight's apex is dz_apex above the higher of its two floors: onto a platform above
    # the one it lands on, off one above the one it leaves (an apex below take-off has no
    # plan).
    ok, z2, tf1, vz2 = _stance_then_flight(T_s, ge, z1, vz1, max(zf1, zf2) + dz_apex, zf2,
                                           dz_TD, d_min, pz1)  # fmt: skip
    if not ok:
        return _failed(pv, INFEASIBLE_VERTICAL)
    pv[PV.tf1] = tf1
    ok, _, tf2, _ = _stance_then_flight(T_s, ge, z2, vz2, max(zf2, zf3) + dz_apex, zf3, dz_TD,
                                        d_min, pz2)  # fmt: skip
    if not ok:
        return _failed(pv, INFEASIBLE_VERTICAL)
    pv[PV.tf2] = tf2
    d2 = dt1 + T_s + tf1
    d3 = d2 + T_s + tf2
    pv[PV.t_td2] = t_now + d2
    pv[PV.t_td3] = t_now + d3
    if tgt.explicit:
        tx2, ty2, tx3, ty3 = tgt.x2, tgt.y2, tgt.x3, tgt.y3
    else:  # joystick targets at TD2 and TD3 (Sec. III-G)
        c = cmd
        tx2, ty2 = sway_target(c.x, c.y, c.vx, c.vy, c.phi, c.yaw, d2, -c.side, gp.sway)
        tx3, ty3 = sway_target(c.x, c.y, c.vx, c.vy, c.phi, c.yaw, d3, c.side, gp.sway)
    return retarget(pv, gp, floors, acc, tx2, ty2, tx3, ty3)


@jit_inline
def retarget(pv, gp, floors, acc, tx2, ty2, tx3, ty3):
    """The horizontal half of :func:`preview_general` toward the CoM targets ``(tx2, ty2)``
    and ``(tx3, ty3)`` [m] at TD2 and TD3, on the vertical plan already in ``pv`` (the
    touchdown state, both stances' vertical polynomials and flights: they do not depend on
    the targets, so a re-targeted preview need not plan them again): of the :class:`Gait`
    ``gp``, the :class:`Floors` ``floors`` (TD3's unused) and the known :class:`Accel`
    ``acc``. Returns the status."""
    T_s, n, zf1, zf2, ax, ay = gp.T_s, gp.n, floors.z1, floors.z2, acc.x, acc.y
    ge = gp.g - acc.z
    pv[PV.target2] = tx2
    pv[PV.target2 + 1] = ty2
    pv[PV.target3] = tx3
    pv[PV.target3 + 1] = ty3
    # Horizontal plans of both stances (Eqs. 18-27); foot targets = mean CMPs (Sec. III-E).
    px1 = pv[PV.px1 : PV.px1 + 6]
    py1 = pv[PV.py1 : PV.py1 + 6]
    px2 = pv[PV.px2 : PV.px2 + 6]
    py2 = pv[PV.py2 : PV.py2 + 6]
    tf1 = pv[PV.tf1]
    tf2 = pv[PV.tf2]
    pz1 = pv[PV.pz1 : PV.pz1 + 5]
    pz2 = pv[PV.pz2 : PV.pz2 + 5]
    x1, y1, vx1, vy1 = pv[PV.x_td1], pv[PV.x_td1 + 1], pv[PV.v_td1], pv[PV.v_td1 + 1]
    s, fx1, rx = horizontal_coefficients(T_s, tf1, x1, vx1, tx2, pz1, zf1, ge, ax, n, px1)
    if s:
        return _failed(pv, s)
    s, fy1, ry = horizontal_coefficients(T_s, tf1, y1, vy1, ty2, pz1, zf1, ge, ay, n, py1)
    _, vxto = chi_takeoff(T_s, px1)
    _, vyto = chi_takeoff(T_s, py1)
    s2, fx2, _ = horizontal_coefficients(T_s, tf2, tx2, vxto + ax * tf1, tx3, pz2, zf2, ge, ax,
                                         n, px2)  # fmt: skip
    s2, fy2, _ = horizontal_coefficients(T_s, tf2, ty2, vyto + ay * tf1, ty3, pz2, zf2, ge, ay,
                                         n, py2)  # fmt: skip
    if s2:
        return _failed(pv, s2)
    pv[PV.foot1] = fx1
    pv[PV.foot1 + 1] = fy1
    pv[PV.foot2] = fx2
    pv[PV.foot2 + 1] = fy2
    pv[PV.rms1] = rx
    pv[PV.rms1 + 1] = ry
    pv[PV.status] = OK
    return OK


@dataclass(frozen=True)
class Preview:
    """The two previewed stances (Fig. 4). Positions [m], velocities [m/s], times [s].

    Attributes
    ----------
    dt_td1 : float
        Time until the next touchdown (Eq. 6).
    x_td1, v_td1 : numpy.ndarray
        Predicted CoM position and velocity at TD1 (3,).
    pz1, px1, py1, pz2, px2, py2 : numpy.ndarray
        Stance plans, ascending powers of the time since that stance's touchdown.
    flight_time1, flight_time2 : float
        Flight times after stance 1 and stance 2.
    foot1, foot2 : numpy.ndarray
        Foot targets (2,), the mean CMPs of the stances (Sec. III-E).
    target2, target3 : numpy.ndarray
        Desired CoM at TD2 and TD3 (2,) from the joystick, sway included.
    """

    dt_td1: float
    x_td1: np.ndarray
    v_td1: np.ndarray
    pz1: np.ndarray
    px1: np.ndarray
    py1: np.ndarray
    flight_time1: float
    pz2: np.ndarray
    px2: np.ndarray
    py2: np.ndarray
    flight_time2: float
    foot1: np.ndarray
    foot2: np.ndarray
    target2: np.ndarray
    target3: np.ndarray

    @classmethod
    def from_array(cls, pv: np.ndarray) -> Preview:
        """Unpack the kernel's flat array."""
        sl = lambda a, k: pv[a : a + k].copy()  # noqa: E731
        return cls(
            float(pv[PV.dt_td1]), sl(PV.x_td1, 3), sl(PV.v_td1, 3), sl(PV.pz1, 5),
            sl(PV.px1, 6), sl(PV.py1, 6), float(pv[PV.tf1]), sl(PV.pz2, 5), sl(PV.px2, 6),
            sl(PV.py2, 6), float(pv[PV.tf2]), sl(PV.foot1, 2), sl(PV.foot2, 2),
            sl(PV.target2, 2), sl(PV.target3, 2),
        )  # fmt: skip


def plan_preview(
    p: BIDParams,
    pos,
    vel,
    nominal=(0.0, 0.0),
    joystick=(0.0, 0.0, 0.0),
    heading: float = 0.0,
    side: int = 1,
    at_touchdown: bool = False,
) -> Preview:
    """Plan the two coming stances from a CoM state (Python entry to :func:`preview_kernel`).

    Parameters
    ----------
    p
        Design parameters.
    pos, vel
        CoM position [m] and velocity [m/s] (3,), in flight (or at touchdown).
    nominal
        Joystick's nominal (sway-free) CoM position now [m] (2,).
    joystick
        ``(xdot, ydot, yaw rate)`` [m/s, m/s, rad/s], held constant for the extrapolation.
    heading
        Nominal heading now [rad].
    side
        Side of the next stance leg: +1 left, -1 right.
    at_touchdown
        The state is the touchdown state (no flight prediction).

    Raises
    ------
    InvalidParameter
        Non-finite inputs or a bad ``side``.
    InfeasiblePlan
        No plan exists from this state.
    """
    from runlab.bid.vertical import InfeasiblePlan

    if not isinstance(p, BIDParams):
        raise TypeError(f"p must be a BIDParams, got {type(p).__name__}")
    pos = [_finite(f"pos[{i}]", v) for i, v in enumerate(_sequence("pos", pos, 3))]
    vel = [_finite(f"vel[{i}]", v) for i, v in enumerate(_sequence("vel", vel, 3))]
    nom = [_finite(f"nominal[{i}]", v) for i, v in enumerate(_sequence("nominal", nominal, 2))]
    joy = [_finite(f"joystick[{i}]", v)
           for i, v in enumerate(_sequence("joystick", joystick, 3))]  # fmt: skip
    if side not in (1, -1):
        raise InvalidParameter("side", side, "+1 (left) or -1 (right)")
    pv = np.zeros(PV.size)
    # plain tuples in the records' order (CoMState, Command, Gait): typed faster per call
    status = preview_kernel(
        (0.0, *pos, *vel, bool(at_touchdown)),
        (nom[0], nom[1], joy[0], joy[1], _finite("heading", heading), joy[2], float(side)),
        (p.T_s, p.g, p.dz_apex, p.dz_TD, p.d_apex_TD_min, p.dx_com_TD, p.n_cmp), p.z_floor, pv,
    )  # fmt: skip
    if status:
        raise InfeasiblePlan(STATUS_REASONS[status],
                             f"{STATUS_MESSAGES[status]}: no preview plan from pos={pos}, "
                             f"vel={vel}")  # fmt: skip
    if not np.all(np.isfinite(pv)):
        raise InfeasiblePlan("non_finite_preview", f"the preview plan from pos={pos}, vel={vel} "
                             "is not finite")  # fmt: skip
    return Preview.from_array(pv)


def _sequence(name: str, value, n: int) -> list:
    """``value`` as a list of ``n`` entries: TypeError for a scalar or a string,
    :class:`InvalidParameter` for another length."""
    if isinstance(value, str | bytes) or not hasattr(value, "__len__"):
        raise TypeError(f"{name} must be a sequence of {n} numbers, got {type(value).__name__}")
    if len(value) != n:
        raise InvalidParameter(name, value, f"a sequence of {n} numbers")
    return list(value)

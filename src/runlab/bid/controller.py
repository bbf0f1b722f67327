"""The BID controller: the state machine of Sec. III-A around the preview planner.

Englsberger et al. run the controller at a fixed sampling time. Its state machine switches

- from flight to stance when the CoM is below the touchdown height ``z_TD`` with a negative
  vertical velocity (the *guard*; ``z_TD`` is Eq. 7's, or ``z_floor + dz_TD,des`` read
  literally): the stance plan is made from the touchdown state (Secs. III-C, III-D) and the
  foot is put on the floor at its target, the plan's mean CMP (Eq. 22, Sec. III-E);
- from stance to flight when the stance timer ``t_s`` reaches ``T_s``.

In flight it re-plans both previewed stances from the measured CoM state at every tick (the
state feedback of Sec. III-F) and moves the swing feet toward the foot targets
(:mod:`runlab.bid.swing`). In stance it commands the leg force of Eq. (28) with (1),
``F_leg,des(t_s) = m (acc_plan(t_s) + [0, 0, g])``, a function of ``t_s`` only.

The controller never integrates the plant. A simulator (``runlab.bid.simulate``, or the
user's own) integrates the CoM, locates the guard crossing and calls
:meth:`BIDController.touchdown`, samples :meth:`BIDController.leg_force` inside its stance
integration and reports the stance time it integrated with :meth:`BIDController.advance`;
a point-foot plant then applies Eq. (29) to the commanded force.

The compiled kernels (``controller_*``, :func:`guard_height`, :func:`stance_force`,
:func:`stance_plan` with :func:`desired_leg_force`) work on two flat arrays, so that compiled
loops call them too: the controller state ``cs`` (layout :data:`CS`) and the parameters ``cp``
(layout :data:`CP`, :func:`controller_params`). :class:`BIDController` wraps them for a Python
loop; ``tests/bid/test_controller.py`` drives it from a plain-Python simulator and
reproduces :func:`runlab.bid.simulate` exactly.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from runlab._jit import jit, jit_inline
from runlab.bid.flight import touchdown_height
from runlab.bid.params import BIDParams
from runlab.bid.planner import (
    PV,
    STATUS_MESSAGES,
    STATUS_REASONS,
    TOUCHDOWN_BELOW_FLOOR,
    Accel,
    Command,
    CoMState,
    Floors,
    Gait,
    Preview,
    Targets,
    preview_general,
)
from runlab.bid.poly import poly
from runlab.bid.steering import JoystickProfile, sample_joystick
from runlab.bid.swing import swing_reference
from runlab.bid.vertical import InfeasiblePlan
from runlab.errors import InvalidParameter
from runlab.layout import layout
from runlab.parameters import real

FLIGHT = 0
STANCE = 1
#: The contact mode of :class:`runlab.hybrid.protocols.Controller` in flight (in stance: the
#: stance leg, 0 left, 1 right), as the biped's.
MODE_FLIGHT = -1

# Legs: 0 left, 1 right.
#: The controller's state ``cs`` (one float array): phase (``FLIGHT`` or ``STANCE``); the
#: stance leg in stance, the next one in flight; the stance timer t_s [s]; the time of the
#: last touchdown [s]; the touchdown height of the last guard evaluation [m]; the last
#: control tick (t, nominal x, y, joystick xdot, ydot, heading, yaw rate); the stance foot
#: [m]; the stance plan (pz 5, px 6, py 6, ascending powers of t_s); each foot's lift-off
#: point (x, y) [m] and time [s]; each leg's foot target (x, y) [m] and previewed touchdown
#: time [s]; the foot positions (2 x 3) [m] (swing references; the stance foot on the
#: floor); the latest preview (:data:`runlab.bid.planner.PV`); the known external force
#: f_hat [N] (an observer's estimate); the stance feedback [N], sampled at the last tick and
#: held over it.
CS = layout("ControllerState", phase=1, leg=1, ts=1, t_td=1, z_guard=1, tick=7, foot=3,
            plan=17, liftoff=4, t_liftoff=2, target=4, t_arrive=2, feet=6, pv=PV.size,
            fhat=3, fb=3)  # fmt: skip
#: The controller's parameters ``cp``: mass [kg], gravity [m/s^2], the stance time [s], the
#: floor [m], the apex and touchdown heights [m], the least CoM-to-CMP distance [m], the
#: sway, the CMP samples, the guard (1: the desired one), the stance feedback gains
#: [1/s^2], [1/s] (0: none, the paper).
CP = layout("ControllerParams", m=1, g=1, t_s=1, z_floor=1, dz_apex=1, dz_td=1, d_min=1,
            sway=1, n_cmp=1, guard_desired=1, kp=1, kd=1)  # fmt: skip

GUARDS = ("predicted", "desired")


def controller_params(p: BIDParams, touchdown_guard: str = "predicted",
                      stance_gains: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """The parameter vector ``cp`` of the compiled kernels (layout :data:`CP`).

    ``stance_gains`` ``(kp, kd)`` [1/s^2, 1/s]: the stance feedback beyond the paper
    (:func:`stance_feedback`); ``(0, 0)``, none.
    """
    if touchdown_guard not in GUARDS:
        raise InvalidParameter("touchdown_guard", touchdown_guard, "'predicted' or 'desired'")
    cp = np.zeros(CP.size)
    cp[CP.m] = p.m
    cp[CP.g] = p.g
    cp[CP.t_s] = p.T_s
    cp[CP.z_floor] = p.z_floor
    cp[CP.dz_apex] = p.dz_apex
    cp[CP.dz_td] = p.dz_TD
    cp[CP.d_min] = p.d_apex_TD_min
    cp[CP.sway] = p.dx_com_TD
    cp[CP.n_cmp] = p.n_cmp
    cp[CP.guard_desired] = touchdown_guard == "desired"
    cp[CP.kp], cp[CP.kd] = stance_gains
    return cp


# ------------------------------------------------------------------ compiled kernels
@jit_inline
def desired_leg_force(ts: float, pz: np.ndarray, px: np.ndarray, py: np.ndarray, m: float,
                      g: float) -> tuple[float, float, float]:  # fmt: skip
    """Desired leg force ``F_leg,des(t_s)`` [N] of a stance plan, Eq. (28) with Eq. (1).

    ``m (acc_plan(t_s) + [0, 0, g])`` for the plan ``pz`` (5,), ``px``, ``py`` (6,) in
    ascending powers of the stance time ``ts`` [s]; ``m`` [kg], ``g`` [m/s^2].
    """
    ax = poly(px, ts, 2)
    ay = poly(py, ts, 2)
    az = poly(pz, ts, 2)
    return m * ax, m * ay, m * (az + g)


@jit
def stance_plan(cs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Views ``(pz, px, py)`` of the stance plan in ``cs`` (they follow every re-plan)."""
    plan = cs[CS.plan : CS.plan + 17]
    return plan[0:5], plan[5:11], plan[11:17]


@jit_inline
def commanded_leg_force(ts, pz, px, py, m, g, fh, fb):
    """The commanded leg force [N] at stance time ``ts`` [s]: Eq. (28) with (1), less the
    known external force ``fh`` (3,) [N], plus the held stance feedback ``fb`` (3,) [N] (both
    zero in the paper)."""
    fx, fy, fz = desired_leg_force(ts, pz, px, py, m, g)
    return fx - fh[0] + fb[0], fy - fh[1] + fb[1], fz - fh[2] + fb[2]


@jit_inline
def stance_force(cs: np.ndarray, cp: np.ndarray, ts: float) -> tuple[float, float, float]:
    """The commanded leg force [N] at stance time ``ts`` [s] of the current plan
    (:func:`commanded_leg_force`: Eq. 28, less ``f_hat``, plus the held feedback)."""
    pz, px, py = stance_plan(cs)
    return commanded_leg_force(ts, pz, px, py, cp[CP.m], cp[CP.g], cs[CS.fhat : CS.fhat + 3],
                               cs[CS.fb : CS.fb + 3])  # fmt: skip


@jit_inline
def feedback_force(ts, pz, px, py, s, m, kp, kd):
    """Stance feedback [N] beyond the paper (which re-plans in flight only): ``m (kp e + kd
    edot)`` on the tracking error of the plan ``pz``, ``px``, ``py`` at the stance time
    ``ts`` [s] from the measured state ``s`` (6,); ``(kp, kd)`` [1/s^2, 1/s]. Zero without
    gains."""
    if kp == 0.0 and kd == 0.0:
        return 0.0, 0.0, 0.0
    return (m * (kp * (poly(px, ts, 0) - s[0]) + kd * (poly(px, ts, 1) - s[3])),
            m * (kp * (poly(py, ts, 0) - s[1]) + kd * (poly(py, ts, 1) - s[4])),
            m * (kp * (poly(pz, ts, 0) - s[2]) + kd * (poly(pz, ts, 1) - s[5])))  # fmt: skip


@jit_inline
def stance_feedback(cs: np.ndarray, cp: np.ndarray, s: np.ndarray) -> None:
    """Sample the stance feedback (:func:`feedback_force`) of the current plan into ``cs``
    from the measured state ``s`` (6,); held until the next tick."""
    pz, px, py = stance_plan(cs)
    fx, fy, fz = feedback_force(cs[CS.ts], pz, px, py, s, cp[CP.m], cp[CP.kp], cp[CP.kd])
    cs[CS.fb] = fx
    cs[CS.fb + 1] = fy
    cs[CS.fb + 2] = fz


@jit_inline
def gait_of(cp: np.ndarray) -> Gait:
    """The planner's fixed parameters (:class:`~runlab.bid.planner.Gait`) in ``cp``."""
    return Gait(cp[CP.t_s], cp[CP.g], cp[CP.dz_apex], cp[CP.dz_td], cp[CP.d_min], cp[CP.sway],
                int(cp[CP.n_cmp]))  # fmt: skip


@jit_inline
def _preview(cs, cp, t, s, at_td, nom_x, nom_y, vx, vy, phi, yaw):
    """The preview on the flat floor under the known force ``f_hat`` (the planner's known
    acceleration ``f_hat / m``: zero in the paper, :func:`preview_kernel`'s case)."""
    side = 1.0 if cs[CS.leg] == 0.0 else -1.0
    m = cp[CP.m]
    zf = cp[CP.z_floor]
    return preview_general(
        CoMState(t, s[0], s[1], s[2], s[3], s[4], s[5], at_td),
        Command(nom_x, nom_y, vx, vy, phi, yaw, side), gait_of(cp), Floors(zf, zf, zf),
        Accel(cs[CS.fhat] / m, cs[CS.fhat + 1] / m, cs[CS.fhat + 2] / m),
        Targets(False, 0.0, 0.0, 0.0, 0.0), cs[CS.pv : CS.pv + PV.size],
    )  # fmt: skip


@jit_inline
def _set_target(cs, leg, x, y):
    cs[CS.target + 2 * leg] = x
    cs[CS.target + 2 * leg + 1] = y


@jit_inline
def _swing(cs, leg, t, z_floor):
    i = 2 * leg
    x, y, z = swing_reference(cs[CS.liftoff + i], cs[CS.liftoff + i + 1], cs[CS.t_liftoff + leg],
                              cs[CS.target + i], cs[CS.target + i + 1], cs[CS.t_arrive + leg], t,
                              z_floor)  # fmt: skip
    cs[CS.feet + 3 * leg] = x
    cs[CS.feet + 3 * leg + 1] = y
    cs[CS.feet + 3 * leg + 2] = z


@jit
def controller_start(cs: np.ndarray, cp: np.ndarray, t: float, s: np.ndarray, leg: int) -> None:
    """Reset ``cs`` to flight at time ``t`` [s], CoM state ``s`` (6,), next stance ``leg``.

    Both feet rest on the floor under the CoM, lifted off at ``t``.
    """
    cs[:] = 0.0
    cs[CS.leg] = leg
    cs[CS.tick] = t
    for i in range(2):
        cs[CS.liftoff + 2 * i] = s[0]
        cs[CS.liftoff + 2 * i + 1] = s[1]
        cs[CS.t_liftoff + i] = t
        _set_target(cs, i, s[0], s[1])
        cs[CS.t_arrive + i] = t
        cs[CS.feet + 3 * i] = s[0]
        cs[CS.feet + 3 * i + 1] = s[1]
        cs[CS.feet + 3 * i + 2] = cp[CP.z_floor]


@jit_inline
def hold_tick(cs, t, nom_x, nom_y, vx, vy, phi, yaw):
    """Keep the control tick ``t`` [s] and the joystick's nominal CoM, input and heading at
    it, from which a touchdown inside the tick extrapolates them."""
    cs[CS.tick] = t
    cs[CS.tick + 1] = nom_x
    cs[CS.tick + 2] = nom_y
    cs[CS.tick + 3] = vx
    cs[CS.tick + 4] = vy
    cs[CS.tick + 5] = phi
    cs[CS.tick + 6] = yaw


@jit_inline
def controller_tick(
    cs: np.ndarray, cp: np.ndarray, t: float, s: np.ndarray, nom_x: float, nom_y: float,
    vx: float, vy: float, phi: float, yaw: float,
) -> int:  # fmt: skip
    """The controller at a control tick ``t`` [s] with the measured CoM state ``s`` (6,).

    ``nom_x``, ``nom_y`` [m] and ``phi`` [rad] are the joystick's nominal CoM and heading at
    ``t``, ``(vx, vy, yaw)`` [m/s, m/s, rad/s] its input (held until the next tick). In flight:
    re-plan (Sec. III-F), update both foot targets and swing references. In stance: the swing
    reference of the other foot. Returns 0, or the planner's status code of a failed re-plan.
    """
    hold_tick(cs, t, nom_x, nom_y, vx, vy, phi, yaw)
    leg = int(cs[CS.leg])
    other = 1 - leg
    if cs[CS.phase] == STANCE:
        _swing(cs, other, t, cp[CP.z_floor])
        stance_feedback(cs, cp, s)
        return 0
    for i in range(3):
        cs[CS.fb + i] = 0.0
    status = _preview(cs, cp, t, s, False, nom_x, nom_y, vx, vy, phi, yaw)
    if status != 0:
        return status
    _set_target(cs, leg, cs[CS.pv + PV.foot1], cs[CS.pv + PV.foot1 + 1])
    cs[CS.t_arrive + leg] = t + cs[CS.pv + PV.dt_td1]
    _set_target(cs, other, cs[CS.pv + PV.foot2], cs[CS.pv + PV.foot2 + 1])
    cs[CS.t_arrive + other] = cs[CS.pv + PV.t_td2]
    for i in range(2):
        _swing(cs, i, t, cp[CP.z_floor])
    return 0


@jit_inline
def guard_height(cs: np.ndarray, cp: np.ndarray, s: np.ndarray) -> float:
    """Touchdown height ``z_TD`` [m] of the flight guard for the CoM state ``s`` (6,).

    Eq. (7) from the state (the touchdown that the preview plans for), or the fixed
    ``z_floor + dz_TD,des`` with the ``"desired"`` guard. Stored for
    :func:`controller_touchdown`.
    """
    zf = cp[CP.z_floor]
    if cp[CP.guard_desired] != 0.0:  # Sec. III-A read literally
        z_td = zf + cp[CP.dz_td]
    else:  # under the effective gravity g - f_hat_z / m (g in the paper)
        ge = cp[CP.g] - cs[CS.fhat + 2] / cp[CP.m]
        z_td = zf + touchdown_height(s[2], s[5], zf, cp[CP.dz_td], cp[CP.d_min], ge)
    cs[CS.z_guard] = z_td
    return z_td


@jit
def controller_touchdown(cs: np.ndarray, cp: np.ndarray, t: float, s: np.ndarray) -> int:
    """Switch to stance at time ``t`` [s] with the touchdown state ``s`` (6,).

    Plans stance 1 from the touchdown state (the joystick extrapolated from the last tick at
    its held input), puts the stance foot on the floor at the plan's mean CMP and starts the
    stance timer. Returns 0, or :data:`~runlab.bid.planner.TOUCHDOWN_BELOW_FLOOR` if the
    guard's touchdown height was not above the floor, or the planner's status code.
    """
    zf = cp[CP.z_floor]
    if not cs[CS.z_guard] > zf:
        return TOUCHDOWN_BELOW_FLOOR
    tick = cs[CS.tick : CS.tick + 7]
    kk = t - tick[0]
    status = _preview(cs, cp, t, s, True, tick[1] + tick[3] * kk, tick[2] + tick[4] * kk,
                      tick[3], tick[4], tick[5] + tick[6] * kk, tick[6])  # fmt: skip
    if status != 0:
        return status
    leg = int(cs[CS.leg])
    start_stance(cs, cs[CS.pv + PV.foot1], cs[CS.pv + PV.foot1 + 1], zf)
    _set_target(cs, leg, cs[CS.foot], cs[CS.foot + 1])
    cs[CS.t_td] = t
    return 0


@jit_inline
def start_stance(cs: np.ndarray, fx: float, fy: float, fz: float) -> None:
    """Start stance on the foot ``(fx, fy, fz)`` [m] from the preview in ``cs``: its stance
    1 becomes the stance plan, the other leg aims at its stance-2 foot at TD2, the stance
    foot's reference is the foot, and the stance timer starts."""
    for i in range(5):
        cs[CS.plan + i] = cs[CS.pv + PV.pz1 + i]
    for i in range(6):
        cs[CS.plan + 5 + i] = cs[CS.pv + PV.px1 + i]
        cs[CS.plan + 11 + i] = cs[CS.pv + PV.py1 + i]
    leg = int(cs[CS.leg])
    other = 1 - leg
    cs[CS.foot] = fx
    cs[CS.foot + 1] = fy
    cs[CS.foot + 2] = fz
    _set_target(cs, other, cs[CS.pv + PV.foot2], cs[CS.pv + PV.foot2 + 1])
    cs[CS.t_arrive + other] = cs[CS.pv + PV.t_td2]
    for j in range(3):
        cs[CS.feet + 3 * leg + j] = cs[CS.foot + j]
    cs[CS.phase] = STANCE
    cs[CS.ts] = 0.0


@jit_inline
def controller_advance(cs: np.ndarray, cp: np.ndarray, t: float, h: float) -> bool:
    """Advance the stance timer by ``h`` [s], the plant now at time ``t`` [s].

    At ``t_s >= T_s`` (to 1e-12 s) take off: the stance foot becomes the swing foot, lifted
    off at ``t``, and the other leg is next. Returns whether it took off.
    """
    cs[CS.ts] += h
    if not cs[CS.ts] >= cp[CP.t_s] - 1e-12:
        return False
    controller_liftoff(cs, t)
    return True


@jit_inline
def controller_liftoff(cs: np.ndarray, t: float) -> None:
    """Take off at time ``t`` [s]: the stance foot becomes the swing foot, lifted off at
    ``t``, and the other leg is next."""
    leg = int(cs[CS.leg])
    cs[CS.liftoff + 2 * leg] = cs[CS.foot]
    cs[CS.liftoff + 2 * leg + 1] = cs[CS.foot + 1]
    cs[CS.t_liftoff + leg] = t
    cs[CS.leg] = 1 - leg
    cs[CS.phase] = FLIGHT


# ------------------------------------------------------------------ Python interface
def _state(name: str, state) -> np.ndarray:
    s = np.array(state, dtype=float).reshape(-1)
    if s.shape != (6,) or not np.all(np.isfinite(s)):
        raise InvalidParameter(name, state, "a finite CoM state (x, y, z, xdot, ydot, zdot)")
    return s


class _Entry:
    """A read-only attribute that reads one entry of the controller state ``cs``."""

    def __init__(self, index: int, kind: type, doc: str) -> None:
        self.index = index
        self.kind = kind
        self.__doc__ = doc

    def __get__(self, obj, owner=None):
        return self if obj is None else self.kind(obj.cs[self.index])

    def __set__(self, obj, value) -> None:
        raise AttributeError("the controller state changes only through its methods")


class BIDCommand(NamedTuple):
    """The controller's output at a control tick.

    Attributes
    ----------
    phase : int
        ``FLIGHT`` (0) or ``STANCE`` (1).
    leg : int
        Stance leg in stance, next stance leg in flight (0 left, 1 right).
    force : numpy.ndarray
        Commanded leg force ``F_leg,des`` (3,) [N] at the tick, Eq. (28); zero in flight.
        Inside a stance step sample :meth:`BIDController.leg_force` instead.
    feet : numpy.ndarray
        Foot positions (2, 3) [m]: the stance foot on the floor, swing-foot references.
    foot_targets : numpy.ndarray
        Foot targets (2, 2) [m], the mean CMPs of the previewed stances (Eq. 22).
    """

    phase: int
    leg: int
    force: np.ndarray
    feet: np.ndarray
    foot_targets: np.ndarray


class BIDController:
    """The BID state machine for any simulator (Englsberger et al., Sec. III).

    Call :meth:`start` once, then per control tick ``t = t0 + k dt`` :meth:`control`. The
    simulator integrates the CoM between ticks:

    - in flight (:attr:`phase` 0) it watches the guard: the CoM below
      :meth:`touchdown_height` and descending; there it calls :meth:`touchdown`, which
      returns the stance foot;
    - in stance it applies the commanded force :meth:`leg_force` ``(t_s)`` (sampled at its
      integrator's nodes; a point-foot plant projects it, Eq. 29), integrates at most
      :attr:`stance_time_left` and reports each integrated stance time ``h`` with
      :meth:`advance`, which takes off at ``T_s``.

    Parameters
    ----------
    params
        Design parameters; default the paper's (Sec. IV).
    joystick
        ``t -> (xdot, ydot, yaw rate)`` [m/s, m/s, rad/s] (Sec. III-G), sampled at the ticks
        and held in between; ``None`` stands still.
    first_leg
        Leg of the first stance: 0 left, 1 right.
    heading0
        Initial nominal heading [rad].
    dt
        Control sampling time [s], in ``(0, T_s]``: the hold time of the joystick input.
    touchdown_guard
        ``"predicted"``: the guard height is Eq. (7)'s from the current state (the touchdown
        the preview plans for); ``"desired"``: the fixed ``z_floor + dz_TD,des``.
    stance_gains
        ``(kp, kd)`` [1/s^2, 1/s] of the stance feedback beyond the paper
        (:func:`stance_feedback`); ``(0, 0)``: none.

    Raises
    ------
    InvalidParameter
        A bad argument.

    Notes
    -----
    :func:`runlab.bid.simulate` runs the same compiled kernels inside its loop.

    Examples
    --------
    A user's loop with the step ``dt``, simplified to one phase per tick (``integrate`` and
    ``crossing`` are the user's plant: a point mass, and the time at which the CoM reaches
    a height; ``tests/bid/test_controller.py`` has the full loop, events inside ticks)::

        ctrl = BIDController(BIDParams(), constant(2.0), dt=dt)
        ctrl.start(0.0, s)
        for k in range(n):
            t = k * dt
            cmd = ctrl.control(t, s)               # feet, foot targets, force at t
            if ctrl.phase == FLIGHT:
                tau = crossing(s, ctrl.touchdown_height(s), dt)
                s = integrate(s, dt if tau is None else tau, leg_force=None)
                if tau is not None:
                    foot = ctrl.touchdown(t + tau, s)   # then stance for dt - tau
            else:
                h = min(dt, ctrl.stance_time_left)
                s = integrate(s, h, leg_force=ctrl.leg_force, t_s=ctrl.stance_time, foot=ctrl.foot)
                ctrl.advance(t + h, h)                  # may take off: flight for dt - h
    """

    def __init__(
        self,
        params: BIDParams | None = None,
        joystick: JoystickProfile | None = None,
        *,
        first_leg: int = 0,
        heading0: float = 0.0,
        dt: float = 1e-3,
        touchdown_guard: str = "predicted",
        stance_gains: tuple[float, float] = (0.0, 0.0),
    ) -> None:
        p = BIDParams() if params is None else params
        if not isinstance(p, BIDParams):
            raise TypeError(f"params must be a BIDParams or None, got {type(p).__name__}")
        dt = real("dt", dt)
        if not 0 < dt <= p.T_s:
            raise InvalidParameter("dt", dt, f"a finite number in (0, T_s = {p.T_s:g}] [s]")
        if first_leg not in (0, 1):
            raise InvalidParameter("first_leg", first_leg, "0 (left) or 1 (right)")
        self.params = p
        self.joystick = joystick
        self.first_leg = int(first_leg)
        self.heading0 = real("heading0", heading0)
        self.dt = dt
        self.touchdown_guard = touchdown_guard
        self.cp = controller_params(p, touchdown_guard, stance_gains)
        self.cs = np.zeros(CS.size)
        self._started = False

    # -------------------------------------------------------------- events and commands
    def start(self, t: float, q, v=None, record=None) -> None:
        """Start in flight at time ``t`` [s] from the CoM position ``q`` (3,) [m] and velocity
        ``v`` (3,) [m/s] (:class:`runlab.hybrid.protocols.Controller`), or from the CoM state
        ``q`` = ``(x, y, z, xdot, ydot, zdot)`` with ``v`` None.

        The joystick's nominal CoM starts at the CoM's ``(x, y)``, its heading at
        ``heading0``; both feet rest under the CoM. ``record(kind, value)``, if given,
        receives the controller's decisions: each touchdown's ``"foot"`` (3,) [m].
        """
        s = _state("state", q if v is None else np.concatenate([np.ravel(q), np.ravel(v)]))
        controller_start(self.cs, self.cp, float(t), s, self.first_leg)
        self._origin = s[:2].copy()
        self._integral = np.zeros(3)  # joystick integrated over the past ticks
        self._held = None
        self._t_last = float(t)
        self._guard_fresh = False
        self._record = record
        self._started = True

    def control(self, t: float, q, v=None, mode: int | None = None) -> BIDCommand:
        """The controller at the control tick ``t`` [s] with the measured CoM: position ``q``
        (3,) and velocity ``v`` (3,) (:class:`runlab.hybrid.protocols.Controller`; ``mode``,
        the contact mode the simulator sees, is not needed: the controller keeps its own,
        :attr:`mode`), or the CoM state ``q`` (6,) with ``v`` None.

        Samples the joystick at ``t`` and integrates it (zero-order hold, as
        :func:`runlab.bid.steering.integrate_joystick`) over the time since the last call;
        calls ``dt`` apart to 1e-9 relative (the ticks ``k dt`` of a loop) count as exactly
        ``dt``, as that integration does. In flight re-plans both stances (Sec. III-F) and
        moves the foot targets and swing references.

        Raises
        ------
        InfeasiblePlan
            No plan exists from this state (the run has failed).
        """
        self._require_started()
        s = _state("state", q if v is None else np.concatenate([np.ravel(q), np.ravel(v)]))
        t = float(t)
        cmd = sample_joystick(self.joystick, np.array([t]))[0]
        if self._held is not None:  # zero-order hold, as runlab.bid.steering.integrate_joystick
            h = t - self._t_last
            if abs(h - self.dt) <= 1e-9 * self.dt:  # the loop's ticks: k dt - (k - 1) dt
                h = self.dt
            self._integral += self._held * h
        self._held = cmd
        self._t_last = t
        self._guard_fresh = False
        nom_x = self._origin[0] + self._integral[0]
        nom_y = self._origin[1] + self._integral[1]
        phi = self.heading0 + self._integral[2]
        status = controller_tick(self.cs, self.cp, t, s, nom_x, nom_y, cmd[0], cmd[1], phi,
                                 cmd[2])  # fmt: skip
        self._raise(status, t)
        force = self.leg_force(self.stance_time) if self.phase == STANCE else np.zeros(3)
        return BIDCommand(self.phase, self.leg, force, self.feet, self.foot_targets)

    def notify(self, event: str, t: float, q, v, leg: int) -> None:
        """A contact event found by the simulator (:class:`runlab.hybrid.protocols.
        Controller`) at ``t`` [s], CoM position ``q`` (3,) and velocity ``v`` (3,):
        ``"touchdown"`` starts the stance (:meth:`touchdown`), ``"liftoff"`` ends it now if
        the stance timer has not (:meth:`advance` takes off at ``T_s``), ``"apex"`` changes
        nothing. ``leg`` is the simulator's leg; the controller keeps its own alternation.
        """
        if event == "touchdown":
            self.touchdown(t, np.concatenate([np.ravel(q), np.ravel(v)]))
        elif event == "liftoff":
            if self.phase == STANCE:
                controller_liftoff(self.cs, float(t))
        elif event != "apex":
            raise InvalidParameter("event", event, "'touchdown', 'liftoff' or 'apex'")

    def touchdown_height(self, state) -> float:
        """Touchdown height ``z_TD`` [m] of the guard for the flight state ``state`` (6,).

        The guard fires when the CoM is below it with a negative vertical velocity. With the
        ``"predicted"`` guard it is Eq. (7) and depends on the state: evaluate it at the start
        of each flight step. :meth:`touchdown` checks the last value.
        """
        self._require_started()
        z_td = float(guard_height(self.cs, self.cp, _state("state", state)))
        self._guard_fresh = True
        return z_td

    def touchdown(self, t: float, state) -> np.ndarray:
        """Touch down at time ``t`` [s] in the CoM ``state`` (6,) where the guard fired.

        Plans the stance from the touchdown state (Eqs. 8-27, the joystick extrapolated at
        its held input from the last tick) and starts the stance timer ``t_s = 0``.

        Returns
        -------
        numpy.ndarray
            The stance foot (3,) [m] on the floor: the plan's mean CMP (Eq. 22).

        Raises
        ------
        InfeasiblePlan
            The touchdown height was not above the floor, or no plan exists.
        """
        self._require_phase(FLIGHT, "touchdown")
        s = _state("state", state)
        if not self._guard_fresh:  # no guard for this flight step: evaluate it here
            guard_height(self.cs, self.cp, s)
        status = controller_touchdown(self.cs, self.cp, float(t), s)
        self._guard_fresh = False
        self._raise(status, t)
        if self._record is not None:
            self._record("foot", self.foot)
        return self.foot

    def leg_force(self, t_s: float) -> np.ndarray:
        """Commanded leg force ``F_leg,des(t_s)`` (3,) [N] of the stance plan, Eq. (28).

        ``m (acc_plan(t_s) + [0, 0, g])``: a function of the stance time ``t_s`` [s] only, so
        an integrator may sample it anywhere in ``[0, T_s]``.
        """
        self._require_phase(STANCE, "leg_force")
        return np.array(stance_force(self.cs, self.cp, float(t_s)))

    def advance(self, t: float, h: float) -> bool:
        """Report that the plant integrated the stance by ``h`` [s], up to time ``t`` [s].

        Advances the stance timer; when it reaches ``T_s`` the controller takes off (lift-off
        of the stance foot at ``t``, the other leg next) and returns True.
        """
        self._require_phase(STANCE, "advance")
        return bool(controller_advance(self.cs, self.cp, float(t), float(h)))

    # -------------------------------------------------------------- state
    phase = _Entry(CS.phase, int, "``FLIGHT`` (0) or ``STANCE`` (1).")
    leg = _Entry(CS.leg, int, "Stance leg in stance, next stance leg in flight (0 left, 1 right).")
    stance_time = _Entry(CS.ts, float, "Stance timer ``t_s`` [s] (0 at touchdown).")
    touchdown_time = _Entry(CS.t_td, float, "Time of the last touchdown [s] (0 before the first).")

    @property
    def mode(self) -> int:
        """The contact mode of :class:`runlab.hybrid.protocols.Controller`: ``-1``
        (:data:`MODE_FLIGHT`) in flight, the stance leg (0 left, 1 right) in stance."""
        return self.leg if self.phase == STANCE else MODE_FLIGHT

    @property
    def stance_time_left(self) -> float:
        """``T_s - t_s`` [s]: the longest stance step that does not pass take-off."""
        return float(self.cp[CP.t_s] - self.cs[CS.ts])

    @property
    def foot(self) -> np.ndarray:
        """Stance foot (3,) [m] of the current (or last) stance."""
        return self.cs[CS.foot : CS.foot + 3].copy()

    @property
    def plan(self) -> np.ndarray:
        """Stance plan (17,): ``pz`` (5), ``px`` (6), ``py`` (6), ascending powers of ``t_s``."""
        return self.cs[CS.plan : CS.plan + 17].copy()

    @property
    def preview(self) -> Preview:
        """The latest two-stance preview (at the last flight tick or touchdown)."""
        return Preview.from_array(self.cs[CS.pv : CS.pv + PV.size])

    @property
    def feet(self) -> np.ndarray:
        """Foot positions (2, 3) [m]."""
        return self.cs[CS.feet : CS.feet + 6].reshape(2, 3).copy()

    @property
    def foot_targets(self) -> np.ndarray:
        """Foot targets (2, 2) [m] of both legs."""
        return self.cs[CS.target : CS.target + 4].reshape(2, 2).copy()

    @property
    def nominal(self) -> tuple[float, float, float]:
        """Joystick's nominal CoM ``(x, y)`` [m] and heading [rad] at the last tick."""
        tick = self.cs[CS.tick : CS.tick + 7]
        return float(tick[1]), float(tick[2]), float(tick[5])

    def _require_started(self) -> None:
        if not self._started:
            raise InvalidParameter("BIDController", "not started", "started with start()")

    def _require_phase(self, phase: int, method: str) -> None:
        self._require_started()
        if self.phase != phase:
            want = "stance" if phase == STANCE else "flight"
            raise InvalidParameter(f"BIDController.{method}", f"phase {self.phase}",
                                   f"called in {want}")  # fmt: skip

    @staticmethod
    def _raise(status: int, t: float) -> None:
        if status:
            raise InfeasiblePlan(STATUS_REASONS[status], f"{STATUS_MESSAGES[status]} "
                                 f"(t = {float(t):.6g} s)")  # fmt: skip

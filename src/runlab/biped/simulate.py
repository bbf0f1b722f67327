"""Hybrid simulation of the planar biped: flight, stance, impacts, zero-order-hold control.

Modes: flight (both feet free, Eq. 9) or stance on one foot (pinned, Eqs. 7-8). Each control
tick holds the torque constant (zero-order hold) over ``dt``, integrated with classical
Runge-Kutta 4 in ``substeps`` steps. Events are located inside a step by an Illinois
search on the step length of a single RK4 step (to 1e-10 s):

- touchdown: a foot in flight reaches ``y = 0`` moving down; the plastic impact map
  (Eq. 10) resets the velocity and that foot becomes the stance foot;
- liftoff: the normal force of the stance foot crosses zero (unilateral contact);
- apex: the COM vertical velocity crosses zero in flight (recorded, nothing changes);
- swing strike: the swing foot reaches the ground during stance (a failure).

Failures stop the run with the reason, the time and the state: ``pitch_limit``
(``|th| > 45 deg``), ``hip_too_low``, ``foot_below_ground``, ``leg_singular`` (``a - b``
near 0 or pi), ``non_finite_state``, ``friction_exceeded``, ``swing_strike`` and those of the
controller.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from runlab.biped import kernel
from runlab.biped.contact import flight_acceleration, impact_map, stance_acceleration
from runlab.biped.model import LEG_JOINTS, NQ, TH, PlanarBiped, Y, check_state
from runlab.errors import InvalidParameter, StepFailure
from runlab.hybrid import illinois
from runlab.parameters import param, validate

FLIGHT = -1


@dataclass(frozen=True)
class SimOptions:
    """Options of the hybrid simulation.

    Attributes
    ----------
    dt : float
        Control period (zero-order hold) [s]; default 1 kHz.
    substeps : int
        RK4 steps per control period.
    friction : float
        Friction coefficient ``mu``; ``|lambda_x| / lambda_y > mu`` is a failure [-].
    max_pitch : float
        ``|th|`` beyond this is a failure [rad] (45 deg).
    min_hip_height : float
        Hip below this height is a failure [m].
    leg_margin : float
        ``a - b`` within this of 0 (extended) or pi (folded) is a failure [rad].
    dynamics : str
        ``"compiled"`` (default): the closed form of :mod:`runlab.biped.kernel`;
        ``"pinocchio"``: the Pinocchio model, about 10 times slower, the same to rounding.
    update_on_event : bool
        Recompute the torque at a touchdown or liftoff inside a tick (a contact-triggered
        update, as from a foot switch) instead of holding the previous mode's torque to
        the end of the tick. Holding it is the stricter zero-order hold, but a flight
        torque held into stance can unload the foot right after the impact: with it off,
        the Fig. 5 transient fails at stride 29 (``no_apex``, a bounce at 4 m/s).
    """

    dt: float = param(1e-3, unit="s", lo=1e-5, hi=0.05)
    substeps: int = 1
    friction: float = param(1.0, unit="-", lo=0.0, lo_open=True)
    max_pitch: float = param(math.radians(45.0), unit="rad", lo=0.0, hi=math.pi, lo_open=True)
    min_hip_height: float = param(0.15, unit="m", lo=0.0)
    leg_margin: float = param(0.03, unit="rad", lo=0.0, hi=0.5)
    dynamics: str = "compiled"
    update_on_event: bool = True

    def __post_init__(self) -> None:
        validate(self)
        if self.dynamics not in ("compiled", "pinocchio"):
            raise InvalidParameter("SimOptions.dynamics", self.dynamics,
                                   "'compiled' or 'pinocchio'")  # fmt: skip
        if isinstance(self.substeps, bool) or not isinstance(self.substeps, int) or not (
            1 <= self.substeps <= 100
        ):
            raise InvalidParameter("SimOptions.substeps", self.substeps, "an integer in [1, 100]")


@dataclass
class BipedResult:
    """Time series and events of a biped simulation (one row per control tick)."""

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    force: np.ndarray  # ground force on the stance foot [N], zero in flight
    mode: np.ndarray  # -1 flight, else the stance leg
    events: list[tuple[float, str, int]] = field(default_factory=list)
    apexes: list[dict] = field(default_factory=list)
    failure: str | None = None
    failure_message: str | None = None
    failure_time: float | None = None
    failure_state: np.ndarray | None = None
    wall_time_s: float = 0.0
    max_constraint_drift: float = 0.0

    @property
    def fell(self) -> bool:
        return self.failure is not None

    @property
    def sim_time_s(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0

    min_load: float = 0.0  # [N], below which the friction ratio is not evaluated

    @property
    def friction_ratio(self) -> np.ndarray:
        """``|lambda_x| / lambda_y`` per tick in stance; NaN in flight or under ``min_load``
        (1% of body weight, where the ratio of two near-zero forces means nothing)."""
        fy = self.force[:, 1]
        out = np.full(len(fy), np.nan)
        ok = (self.mode >= 0) & (fy > max(self.min_load, 1e-9))
        out[ok] = np.abs(self.force[ok, 0]) / fy[ok]
        return out


class PinocchioPlant:
    """Mode-dependent dynamics and event functions from the Pinocchio model (the reference)."""

    def __init__(self, robot: PlanarBiped) -> None:
        self.robot = robot

    def accel(self, q, v, tau, mode):
        M, h, J, dJv = self.robot.dynamics_terms(q, v, None if mode == FLIGHT else mode)
        if mode == FLIGHT:
            return flight_acceleration(M, h, tau), np.zeros(2)
        return stance_acceleration(M, h, J, dJv, tau)

    def rk4(self, q, v, h, tau, mode):
        a1, _ = self.accel(q, v, tau, mode)
        q2, v2 = q + 0.5 * h * v, v + 0.5 * h * a1
        a2, _ = self.accel(q2, v2, tau, mode)
        q3, v3 = q + 0.5 * h * v2, v + 0.5 * h * a2
        a3, _ = self.accel(q3, v3, tau, mode)
        q4, v4 = q + h * v3, v + h * a3
        a4, _ = self.accel(q4, v4, tau, mode)
        qn = q + h / 6.0 * (v + 2 * v2 + 2 * v3 + v4)
        vn = v + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
        return qn, vn

    def events(self, q, v, tau, mode) -> np.ndarray:
        """Event values, named by :data:`EVENTS`; each fires going from > 0 to <= 0."""
        r = self.robot
        if mode == FLIGHT:
            return np.array([r.foot_position(q, 0)[1], r.foot_position(q, 1)[1],
                             r.com_velocity(q, v)[1]])  # fmt: skip
        _, lam = self.accel(q, v, tau, mode)
        return np.array([lam[1], r.foot_position(q, 1 - mode)[1], 1.0])

    def locate(self, q, v, h, tau, mode, k, g0, g1) -> float:
        """Illinois search for the step length at which event ``k`` crosses zero."""
        return illinois(lambda hm: self.events(*self.rk4(q, v, hm, tau, mode), tau, mode)[k],
                        h, g0, g1)  # fmt: skip

    def impact(self, q, v, leg):
        M, _, J, _ = self.robot.dynamics_terms(q, v, leg)
        return impact_map(M, J, v)[0]

    def feet(self, q) -> np.ndarray:
        return np.array([self.robot.foot_position(q, leg) for leg in (0, 1)])


class CompiledPlant:
    """The same plant through the compiled closed form of :mod:`runlab.biped.kernel`."""

    def __init__(self, robot: PlanarBiped) -> None:
        self.robot = robot
        self.tab = kernel.tables(robot.params)

    def accel(self, q, v, tau, mode):
        qdd, lam, _ = kernel.accel(q, v, tau, mode, self.tab)
        return qdd, lam

    def rk4(self, q, v, h, tau, mode):
        return kernel.rk4(q, v, h, tau, mode, self.tab)

    def events(self, q, v, tau, mode) -> np.ndarray:
        return kernel.events(q, v, tau, mode, self.tab)

    def locate(self, q, v, h, tau, mode, k, g0, g1) -> float:
        return kernel.locate(q, v, h, tau, mode, self.tab, k, g0, g1)

    def impact(self, q, v, leg):
        return kernel.impact(q, v, leg, self.tab)[0]

    def feet(self, q) -> np.ndarray:
        return kernel.feet(q, self.tab)


EVENTS = {FLIGHT: ("touchdown0", "touchdown1", "apex"), 0: ("liftoff", "strike1", ""),
          1: ("liftoff", "strike0", "")}  # fmt: skip
"""Names of the three event values of each mode."""


def make_plant(robot: PlanarBiped, dynamics: str = "compiled"):
    """The simulator's plant: ``"compiled"`` (default, fast) or ``"pinocchio"`` (reference)."""
    if dynamics == "compiled":
        return CompiledPlant(robot)
    if dynamics == "pinocchio":
        return PinocchioPlant(robot)
    raise InvalidParameter("dynamics", dynamics, "'compiled' or 'pinocchio'")


def simulate(
    robot: PlanarBiped,
    controller,
    q0: np.ndarray,
    v0: np.ndarray,
    t_end: float,
    *,
    options: SimOptions | None = None,
    stop: Callable[[], bool] | None = None,
    progress: Callable[[float], None] | None = None,
) -> BipedResult:
    """Simulate the biped in closed loop from a flight state.

    Parameters
    ----------
    robot
        The plant.
    controller
        Object with ``start(t, q, v)``, ``control(t, q, v, mode) -> tau (4,)`` and
        ``notify(event, t, q, v, leg)`` (events ``"touchdown"``, ``"liftoff"``, ``"apex"``).
    q0, v0
        Initial state (both feet above the ground) [m, rad], [m/s, rad/s].
    t_end
        Simulated duration [s].
    options
        Control rate, integration and failure limits.
    stop
        Called after each tick; the run ends when it returns True.
    progress
        Called with the simulated time after each tick.

    Returns
    -------
    BipedResult
        Never raises on a fall: the failure, its time and state are in the result.
    """
    opt = options or SimOptions()
    q, v = check_state("q0", q0).copy(), check_state("v0", v0).copy()
    if not (t_end > 0 and math.isfinite(t_end)):
        raise InvalidParameter("t_end", t_end, "a finite number > 0 [s]")
    for leg in (0, 1):
        if robot.foot_position(q, leg)[1] <= 0.0:
            raise InvalidParameter("q0", q.tolist(), "a flight state with both feet above ground")
    plant = make_plant(robot, opt.dynamics)
    n_max = math.ceil(t_end / opt.dt) + 1
    T = np.empty(n_max)
    Q, V = np.empty((n_max, NQ)), np.empty((n_max, NQ))
    TAU, F = np.zeros((n_max, 4)), np.zeros((n_max, 2))
    MODE = np.full(n_max, FLIGHT, dtype=int)
    res = BipedResult(T, Q, V, TAU, F, MODE)
    weight = robot.total_mass * robot.params.gravity
    res.min_load = 0.01 * weight
    mode, t, n = FLIGHT, 0.0, 0
    foot_anchor = None
    wall0 = time.perf_counter()

    def fail(reason: str, message: str, tt: float) -> None:
        res.failure, res.failure_message = reason, message
        res.failure_time, res.failure_state = tt, np.concatenate([q, v])

    def notify(event: str, tt: float, leg: int) -> None:
        try:
            controller.notify(event, tt, q, v, leg)
        except StepFailure as err:
            fail(err.reason, str(err), tt)

    def torque(tt: float):
        try:
            tq = np.asarray(controller.control(tt, q, v, mode), dtype=float)
        except StepFailure as err:
            fail(err.reason, str(err), tt)
            return None
        if tq.shape != (4,) or not math.isfinite(float(tq.sum())):
            fail("non_finite_state", f"controller returned torques {tq}", tt)
            return None
        return tq

    try:
        controller.start(t, q, v)
    except StepFailure as err:
        fail(err.reason, str(err), t)
    while res.failure is None and t < t_end - 1e-12:
        T[n], Q[n], V[n], MODE[n] = t, q, v, mode
        tau = torque(t)
        if tau is None:
            break
        if mode != FLIGHT:
            lam = plant.accel(q, v, tau, mode)[1]
            if lam[1] <= 0.0:
                # The new torque unloads the foot at once: liftoff at the tick boundary.
                res.events.append((t, "liftoff", mode))
                notify("liftoff", t, mode)
                mode = FLIGHT
                foot_anchor = None
                MODE[n] = mode
                if res.failure is not None:
                    break
                tau = torque(t)
                if tau is None:
                    break
            else:
                F[n] = lam
        TAU[n] = tau
        n += 1
        t_tick_end = min(t + opt.dt, t_end)
        h_sub = (t_tick_end - t) / opt.substeps
        while res.failure is None and t < t_tick_end - 1e-13:
            h = min(h_sub, t_tick_end - t)
            g0 = plant.events(q, v, tau, mode)
            q1, v1 = plant.rk4(q, v, h, tau, mode)
            if not math.isfinite(float(q1.sum() + v1.sum())):  # NaN and inf propagate
                fail("non_finite_state", "the state became non-finite", t)
                break
            g1 = plant.events(q1, v1, tau, mode)
            fired = [k for k in range(3) if g0[k] > 0.0 and g1[k] <= 0.0]
            if not fired:
                q, v, t = q1, v1, t + h
                continue
            # Earliest event inside the step.
            hits = {k: plant.locate(q, v, h, tau, mode, k, g0[k], g1[k]) for k in fired}
            k = min(hits, key=hits.get)
            he = hits[k]
            key = EVENTS[mode][k]
            q, v = plant.rk4(q, v, he, tau, mode)
            t += he
            switched = False
            if key.startswith("touchdown"):
                leg = int(key[-1])
                v = plant.impact(q, v, leg)
                mode = leg
                foot_anchor = plant.feet(q)[leg]
                res.events.append((t, "touchdown", leg))
                notify("touchdown", t, leg)
                switched = True
            elif key == "liftoff":
                res.events.append((t, "liftoff", mode))
                notify("liftoff", t, mode)
                mode = FLIGHT
                foot_anchor = None
                switched = True
            elif key == "apex":
                res.events.append((t, "apex", -1))
                res.apexes.append(
                    {"t": t, "q": q.copy(), "v": v.copy(), "com": robot.com(q),
                     "vcom": robot.com_velocity(q, v)}
                )  # fmt: skip
                notify("apex", t, -1)
            else:  # swing strike
                fail("swing_strike", f"swing foot {key[-1]} hit the ground in stance", t)
            if switched and opt.update_on_event and res.failure is None:
                tau = torque(t)
                if tau is None:
                    break
        if res.failure is not None:
            break
        # Checks at the end of the tick.
        feet = plant.feet(q)
        if foot_anchor is not None:
            drift = float(np.linalg.norm(feet[mode] - foot_anchor))
            res.max_constraint_drift = max(res.max_constraint_drift, drift)
        if abs(q[TH]) > opt.max_pitch:
            fail("pitch_limit", f"|pitch| = {math.degrees(abs(q[TH])):.1f} deg > "
                 f"{math.degrees(opt.max_pitch):.0f} deg", t)  # fmt: skip
        elif q[Y] < opt.min_hip_height:
            fail("hip_too_low", f"hip height {q[Y]:.3f} m < {opt.min_hip_height} m", t)
        elif any(feet[leg, 1] < -1e-6 for leg in (0, 1) if leg != mode):
            fail("foot_below_ground", "a free foot is below the ground", t)
        else:
            for leg, (ia, ib) in enumerate(LEG_JOINTS):
                d = q[ia] - q[ib]
                if d < opt.leg_margin or d > math.pi - opt.leg_margin:
                    fail("leg_singular", f"leg {leg} {'extended' if d < 1 else 'folded'} "
                         f"(a - b = {d:.3f} rad)", t)  # fmt: skip
                    break
        if res.failure is None and mode != FLIGHT:
            lam = plant.accel(q, v, tau, mode)[1]
            if lam[1] > 0.01 * weight and abs(lam[0]) > opt.friction * lam[1]:
                fail("friction_exceeded", f"|lambda_x|/lambda_y = {abs(lam[0]) / lam[1]:.2f} > "
                     f"mu = {opt.friction}", t)  # fmt: skip
        if progress is not None:
            progress(t)
        if stop is not None and stop():
            break
    if n < n_max:  # the final state
        T[n], Q[n], V[n], MODE[n] = t, q, v, mode
        n += 1
    res.t, res.q, res.v = T[:n].copy(), Q[:n].copy(), V[:n].copy()
    res.tau, res.force, res.mode = TAU[:n].copy(), F[:n].copy(), MODE[:n].copy()
    res.wall_time_s = time.perf_counter() - wall0
    return res

"""Closed-loop simulation of the point-mass biped under BID control: controller + plant.

The loop (:func:`runlab.bid.world_loop.world_loop` with the paper's feet, the one BID loop)
only connects :mod:`runlab.bid.controller` (the state machine of Sec. III-A) to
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

from runlab.bid import plant
from runlab.bid.controller import (
    BIDController,
)
from runlab.bid.ground import ground_table
from runlab.bid.observer import OB
from runlab.bid.params import BIDParams
from runlab.bid.planner import STATUS_MESSAGES, STATUS_REASONS
from runlab.bid.plant import (
    NO_LIMITS,
    sample_force,
)
from runlab.bid.plausibility import STATUS_REASONS as PLAUSIBILITY_REASONS
from runlab.bid.plausibility import Plausibility
from runlab.bid.records import (
    ST,
    PlantParams,
    R,
    Series,
)
from runlab.bid.steering import integrate_joystick, sample_joystick
from runlab.bid.terrain import Flat
from runlab.bid.vertical import INPUT_LIMIT
from runlab.bid.world_loop import (
    Control,
    Mode,
    Observer,
    complete_stances,
    new_records,
    world_loop,
)
from runlab.bid.world_plan import WC
from runlab.bid.world_swing import FT, Swing
from runlab.errors import InvalidParameter
from runlab.hybrid.failure import Failure, HasFailure
from runlab.parameters import real, vector

REASONS = {**STATUS_REASONS, **plant.STATUS_REASONS, **PLAUSIBILITY_REASONS}
MESSAGES = {**STATUS_MESSAGES, **plant.STATUS_MESSAGES}

class WorldInputs(NamedTuple):
    """The loop's inputs beyond the paper (:class:`runlab.bid.world.WorldOptions` on the
    flat floor); :data:`PAPER` is the paper's BID.

    Attributes
    ----------
    observer : numpy.ndarray
        State (:data:`runlab.bid.observer.OB`) of the momentum observer.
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


def paper_inputs() -> WorldInputs:
    """The inputs of the paper's BID: no observer, no limits, no stop."""
    return WorldInputs(np.zeros(OB.size), 0.0, np.zeros((0, 3)), NO_LIMITS, 0, False)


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
    touchdowns : (T, TD.size) ndarray
        Per touchdown, the one a run failed at included (:data:`runlab.bid.world_loop.TD`).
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
    """What :func:`run_loop` returns: the raw records of the loop, cut to the ticks
    and stances that were recorded.

    Attributes
    ----------
    t, nom, phi, cmd, fext : ndarray
        Tick times [s], the joystick's nominal CoM (N, 2) [m] and heading [rad], its input
        (N, 3) and the external force (N, 3) [N], all ticks of the duration.
    rec : (K, R.size) ndarray
        Per recorded tick (columns :data:`~runlab.bid.records.R`).
    st : (M, ST.size) ndarray
        Per touchdown (columns :data:`~runlab.bid.records.ST`); the first ``stances`` rows
        are complete.
    stances : int
        Completed stances.
    apexes : (A, 4) ndarray
        ``t, x, y, z`` per apex.
    counts : ndarray
        Event counts, in :data:`runlab.bid.world_loop.EV`'s order.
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
    apexes: np.ndarray
    counts: np.ndarray
    status: int
    t_fail: float
    value: float
    state: np.ndarray
    wall_time_s: float
    touchdowns: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))


def run_loop(p: BIDParams, ctrl: BIDController, s: np.ndarray, duration: float, dt: float,
             joystick, external_force, bounds: Plausibility,
             world: WorldInputs | None = None) -> LoopOutput:  # fmt: skip
    """Run the BID loop with the paper's feet (:func:`runlab.bid.world_loop.world_loop`) from
    the CoM state ``s`` (6,) (validated; overwritten) with the controller ``ctrl`` (not yet
    started) over ``duration`` [s] at ``dt`` [s] on the flat floor; ``world``: the inputs
    beyond the paper (None: :func:`paper_inputs`)."""
    world = paper_inputs() if world is None else world
    n = round(duration / dt)
    t = np.arange(n + 1) * dt
    cmd = sample_joystick(joystick, t)
    nom, phi = integrate_joystick(cmd, dt, s[:2], ctrl.heading0)
    fext = sample_force(external_force, t)
    out = new_records(n, duration, p.T_s)
    ctrl.start(0.0, s)
    table = ground_table(Flat(p.z_floor))
    no_feet = Swing(True, 0.0, (math.inf, math.inf), np.zeros((2, FT.size)),
                    np.zeros((2, 2, 1)), np.zeros((2, 2, 1)))  # fmt: skip
    t0 = time.perf_counter()
    kk, ns, ntd, na, status, t_fail, bad = world_loop(
        s, dt, n, Series(nom, cmd, phi, fext), Control(ctrl.cs, np.zeros(WC.size), ctrl.cp),
        PlantParams(float(p.m), float(p.g), float(p.z_floor), bool(p.projection),
                    world.limits), table, no_feet,
        Observer(world.observer, float(world.observer_tau), world.noise), bounds.as_array(),
        Mode(True, world.record_aim, world.max_stances), out)  # fmt: skip
    wall = time.perf_counter() - t0
    return LoopOutput(t, nom, phi, cmd, fext, out.rec[:kk], out.st,
                      complete_stances(out.st, ns), out.ap[:na], out.counts, status, t_fail, bad,
                      s, wall, out.tds[:ntd])  # fmt: skip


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
        "t_td": st[:ns, ST.t_td].copy(), "leg": st[:ns, ST.leg].astype(np.int8),
        "foot": stcol(ST.foot, 3), "plan": stcol(ST.plan, 17), "td_state": stcol(ST.td, 6),
        "to_state": stcol(ST.to, 6), "t_to": st[:ns, ST.t_to].copy(),
        "target2": stcol(ST.target2, 2), "max_leg_length": st[:ns, ST.maxleg].copy(),
    }  # fmt: skip


def loop_series(p: BIDParams, dt: float, out: LoopOutput) -> dict:
    """The time series of a :class:`BIDRun` (keyword arguments) from the loop's records."""
    rec = out.rec
    kk = rec.shape[0]
    col = lambda a, w: rec[:, a : a + w]  # noqa: E731
    return dict(
        params=p, dt=dt, t=out.t[:kk], pos=col(R.state, 3), vel=col(R.state + 3, 3),
        phase=rec[:, R.phase].astype(np.int8), leg=rec[:, R.leg].astype(np.int8),
        feet=col(R.feet, 6).reshape(kk, 2, 3), foot_targets=col(R.targets, 4).reshape(kk, 2, 2),
        force_cmd=col(R.fcmd, 3), force_leg=col(R.fapp, 3), force_ext=out.fext[:kk],
        cmp=col(R.cmp, 2), ref_pos=out.nom[:kk], ref_heading=out.phi[:kk],
        joystick=out.cmd[:kk], stances=stance_table(out.st, out.stances),
        apexes={"t": out.apexes[:, 0].copy(), "pos": out.apexes[:, 1:4].copy()},
        wall_time_s=out.wall_time_s,
    )  # fmt: skip


def loop_result(p: BIDParams, dt: float, out: LoopOutput, bounds: Plausibility) -> BIDRun:
    """The :class:`BIDRun` of a :func:`run_loop`."""
    fail = _failure(out.status, out.t_fail, out.state, out.value, bounds) if out.status else None
    return BIDRun(**loop_series(p, dt, out), failure=fail)

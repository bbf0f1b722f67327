"""BID beyond the paper's world: uneven and unforeseen ground, stepping stones, a disturbance
observer and the limits of a real leg.

:func:`simulate_world` runs BID with the extensions of :class:`WorldOptions`, each of which
can be switched on alone, in the one compiled BID loop (:mod:`runlab.bid.world_loop`), the
loop :func:`runlab.bid.simulate` runs. On the paper's flat floor with the paper's feet
(:attr:`WorldOptions.paper_feet`: the observer, its noise, a push, the stance feedback) it
runs with the paper's feet and those options as its inputs
(:class:`runlab.bid.simulate.WorldInputs`). Swinging feet, contact, known and unforeseen
terrain (:class:`~runlab.bid.terrain.Flat`, :class:`~runlab.bid.terrain.Steps`), stepping
stones (:class:`~runlab.bid.terrain.SteppingStones`) and leg limits run in it with swinging
feet. A ground of another type (a user's, with no compiled table,
:func:`runlab.bid.ground.ground_table`) runs that loop's own code as Python, with the
ground's methods in place of the table's kernels
(:func:`runlab.bid.world_loop.ground_twin`; on a table's ground it gives the compiled
loop's numbers bit for bit, ``tests/bid/test_world_compiled.py``). The run says which path
ran and why (:attr:`WorldRun.engine`, :attr:`WorldRun.engine_reason`). With every extension
off it reproduces :func:`runlab.bid.simulate` (``tests/bid/test_world.py``).

- **Feet.** On the paper's flat floor without leg limits the feet are the paper's (a foot is
  put at its stance plan's mean CMP at touchdown). Everywhere else a foot gets to its
  foothold only by swinging (:mod:`runlab.bid.world_swing`): it re-plans its way from where it
  is whenever its target moves, clears the ground the controller knows, and touches down
  where it is; the stance is planned around that foothold. Nothing moves a foot at
  touchdown.
- **Contact.** A landing foot that comes down onto the real ground before the planned
  touchdown touches down there (an early touchdown, on ground higher than planned, the CoM
  rising or not); one that meets the face of a step, and any other swing foot that meets the
  ground, has stubbed it, and the run fails (``swing_foot_stubbed``). A
  landing foot still above the ground at the planned touchdown (lower ground, or a leg too
  short to reach) goes on down with the body until it meets it (a late touchdown).
- **Known terrain** (``terrain``, ``known=True``): the planner uses the floor under each
  previewed stance (Eqs. 5-7 and 8-17 per step: ``preview_general``'s ``Floors``),
  looked up at the previewed foot targets (iterated to a fixed point); the coming foot
  target is held on its floor in flight, and the swing clears the map.
- **Stepping stones** (``stones``): stance ``k`` goes onto stone ``k``: in flight the foot
  target after next goes to its stone's centre, the coming one where the dynamics put it
  (:func:`runlab.bid.world_plan.world_control`). A foot that lands off its stone
  fails the run (``missed_stone``).
- **Unforeseen terrain** (``known=False``): the controller believes the ground is where its
  last stance foot stood; it finds the real one by contact, and plans the stance from the
  measured touchdown state on the measured floor.
- **Disturbance observer** (``observer_tau > 0``): :class:`runlab.bid.observer.MomentumObserver`
  estimates the external force from what the robot measures, the velocity at the control
  ticks (with noise of ``observer_noise``) and the leg force it commanded; the planner treats
  the estimate as a known force (effective gravity ``g - f_hat_z / m``, horizontal
  ``f_hat / m``) and the stance command subtracts it.
- **Stance feedback** (``stance_gains``): a PD correction of the stance force on the
  spline's tracking error, sampled at the control ticks (the paper re-plans in flight only).
- **Leg limits** (``limits``): a longest leg, a largest leg force and a fastest swing foot,
  the saturation of a real actuator. The leg force is scaled down to the cap and vanishes
  beyond the longest leg; a swing foot stays within the longest leg of the CoM and moves at
  most at its top speed. Every tick a limit acts is counted.
- **Plausibility** (``bounds``): as in :func:`runlab.bid.simulate`, a run whose legs, leg
  force or CoM offset from its plan pass :class:`~runlab.bid.plausibility.Plausibility`
  fails.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from runlab.bid.controller import CS, BIDController, controller_params
from runlab.bid.ground import STONE, GroundTable, ground_table
from runlab.bid.observer import OB
from runlab.bid.params import BIDParams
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
from runlab.bid.simulate import (
    BIDRun,
    LoopOutput,
    WorldInputs,
    loop_series,
    run_loop,
)
from runlab.bid.steering import integrate_joystick, sample_joystick
from runlab.bid.swing import SWING_CLEARANCE
from runlab.bid.terrain import Flat, SteppingStones
from runlab.bid.vertical import INPUT_LIMIT
from runlab.bid.world_loop import (
    DETAIL,
    EV,
    KIND_NAMES,
    TD,
    Control,
    Mode,
    Observer,
    complete_stances,
    ground_twin,
    new_records,
    world_loop,
)
from runlab.bid.world_plan import WC
from runlab.bid.world_status import (
    CONTACT_TOL,
    MESSAGES,
    MISSED_STONE,
    REASONS,
    STUBBED,
    fail,
)
from runlab.bid.world_swing import AHEAD_MAX, FT, Swing, foot_lift, past_capacity
from runlab.errors import InvalidParameter
from runlab.hybrid.failure import Failure
from runlab.parameters import int_param, param, real, tuple_param, validate, vector

__all__ = ["CONTACT_TOL", "MESSAGES", "REASONS", "LegLimits", "WorldOptions", "WorldRun",
           "simulate_world"]  # fmt: skip


@dataclass(frozen=True)
class LegLimits:
    """What a real leg can do (off by default: ``WorldOptions.limits = None``).

    Attributes
    ----------
    max_length : float
        Longest leg, CoM to foot [m].
    max_force : float
        Largest leg force [N].
    max_swing_speed : float
        Fastest swing foot [m/s].
    """

    max_length: float = param(1.2, unit="m", lo=0.0, lo_open=True, hi=1e3)
    max_force: float = param(3000.0, unit="N", lo=0.0, lo_open=True, hi=1e7)
    max_swing_speed: float = param(10.0, unit="m/s", lo=0.0, lo_open=True, hi=1e4)

    def __post_init__(self) -> None:
        validate(self)


@dataclass(frozen=True)
class WorldOptions:
    """Which extensions :func:`simulate_world` runs (all off: the paper's BID).

    Attributes
    ----------
    terrain : object or None
        The real ground (:mod:`runlab.bid.terrain`: ``Flat``, ``Steps``; or any object with
        ``height_at(x, y)`` [m], and optionally ``heights_at(xs, ys)``, ``margin(x, y)`` and
        ``project(x, y, height, inset)`` as :class:`~runlab.bid.terrain.Steps` has them);
        None: flat at ``p.z_floor``.
    known : bool
        The controller knows ``terrain`` (True), or believes the ground is at its last stance
        foot's height and finds the real one by contact (False).
    stones : SteppingStones or None
        Plan stance ``k`` onto stone ``k`` (then ``terrain`` is the stones, known).
    observer_tau : float
        Time constant of the disturbance observer [s]; 0: no observer.
    observer_noise : float
        Standard deviation of the noise on the observer's velocity samples [m/s] (the
        planner keeps the paper's exact state).
    noise_seed : int
        Seed of that noise.
    limits : LegLimits or None
        The leg's limits; None: none (the paper).
    stance_gains : tuple of float
        ``(kp, kd)`` [1/s^2, 1/s] of the stance feedback on the spline's tracking error,
        sampled at each control tick (``(0, 0)``: none, the paper).
    swing_clearance : float
        Mid-swing height of a swing foot over its floor line [m] (the paper's 0.1 m; a robot
        on ground it does not know lifts its feet higher).
    """

    terrain: Any = None
    known: bool = True
    stones: SteppingStones | None = None
    observer_tau: float = param(0.0, unit="s", lo=0.0, hi=100.0)
    observer_noise: float = param(0.0, unit="m/s", lo=0.0, hi=10.0)
    noise_seed: int = int_param(0, lo=0, hi=2**32 - 1)
    limits: LegLimits | None = None
    stance_gains: tuple[float, ...] = tuple_param((0.0, 0.0), unit="1/s^2, 1/s", length=2,
                                                  lo=0.0, hi=1e6)  # fmt: skip
    swing_clearance: float = param(SWING_CLEARANCE, unit="m", lo=0.0, hi=2.0,
                                   source="Sec. III-E (runlab's 0.1 m)")  # fmt: skip

    def __post_init__(self) -> None:
        validate(self)
        if self.stones is not None and not isinstance(self.stones, SteppingStones):
            raise InvalidParameter("WorldOptions.stones", self.stones, "a SteppingStones")
        if self.stones is not None and not self.known:
            raise InvalidParameter("WorldOptions.known", self.known,
                                   "True with stepping stones (the course is known)")  # fmt: skip
        if self.terrain is not None and not callable(getattr(self.terrain, "height_at", None)):
            raise InvalidParameter("WorldOptions.terrain", self.terrain,
                                   "a ground with a height_at(x, y) method (Flat, Steps, "
                                   "or one of your own), or None")  # fmt: skip
        if self.limits is not None and not isinstance(self.limits, LegLimits):
            raise InvalidParameter("WorldOptions.limits", self.limits, "a LegLimits or None")
        if self.observer_noise > 0.0 and self.observer_tau == 0.0:
            raise InvalidParameter("WorldOptions.observer_noise", self.observer_noise,
                                   "0 without an observer (observer_tau = 0)")  # fmt: skip

    @property
    def paper_feet(self) -> bool:
        """Whether the feet are the paper's (flat known floor, no leg limits, the paper's
        swing): put at the stance plan's mean CMP at touchdown."""
        return (self.terrain is None and self.stones is None and self.known
                and self.limits is None and self.swing_clearance == SWING_CLEARANCE)  # fmt: skip


@dataclass
class WorldRun(BIDRun):
    """A :class:`~runlab.bid.simulate.BIDRun` of :func:`simulate_world`, plus:

    Attributes
    ----------
    options : WorldOptions
    terrain : object
        The real ground.
    force_estimate : (N, 3) ndarray
        The observer's ``f_hat`` at each tick [N] (zeros without it).
    touchdowns : dict
        Every touchdown, the one a run failed at included: ``t`` [s], ``leg``, ``foot``
        (3) [m], ``kind`` (``"expected"``, ``"early"``, ``"late"``).
    events : dict
        Counts: ``early``/``late`` touchdowns, ``force_capped`` and ``leg_overstretched``
        stance ticks (the leg force at its cap; none beyond the longest leg),
        ``swing_capped`` and ``swing_reach_held`` swing-foot ticks (held to the top speed;
        within the longest leg of the CoM), ``foothold_held`` flight ticks (the coming
        foot target held on its known floor, away from an edge).
    engine : str
        Which loop ran: ``"compiled"`` (:func:`runlab.bid.world_loop.world_loop`, with the
        paper's feet or swinging ones) or ``"python"`` (a ground with no compiled
        table, :func:`runlab.bid.ground.ground_table`: the world loop's own code as Python,
        :func:`runlab.bid.world_loop.ground_twin`).
    engine_reason : str
        Why that loop.
    """

    options: WorldOptions = field(default_factory=WorldOptions)
    terrain: Any = None
    force_estimate: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    touchdowns: dict = field(default_factory=dict)
    events: dict = field(default_factory=dict)
    engine: str = "compiled"
    engine_reason: str = ""

    def summary(self) -> dict:
        """:meth:`BIDRun.summary` plus the loop that ran and why (``engine``,
        ``engine_reason``)."""
        return {**super().summary(), "engine": self.engine, "engine_reason": self.engine_reason}


def _limits(limits: LegLimits | None) -> tuple[float, float]:
    """``(max_length, max_force)`` of :func:`runlab.bid.plant.limited_leg_force`."""
    return NO_LIMITS if limits is None else (limits.max_length, limits.max_force)


def simulate_world(p: BIDParams | None = None, duration: float = 5.0, dt: float = 1e-3,
                   joystick=None, external_force=None, pos0=None, vel0=(0.0, 0.0, 0.0),
                   options: WorldOptions | None = None, first_leg: int = 0,
                   bounds: Plausibility | None = None,
                   max_stances: int | None = None) -> WorldRun:  # fmt: skip
    """Simulate BID on the ground and with the extensions of ``options``.

    Parameters
    ----------
    p, duration, dt, joystick, external_force, pos0, vel0, first_leg, bounds
        As :func:`runlab.bid.simulate` (heading 0).
    options
        :class:`WorldOptions`; None: the paper's BID on its flat floor.
    max_stances
        Stop at the take-off of that many stances (the end of a course); None: run for
        ``duration``.

    Returns
    -------
    WorldRun
        The run; its ``stances`` add ``floor`` (the floor under each stance [m]) and ``kind``.
    """
    p = BIDParams() if p is None else p
    o = WorldOptions() if options is None else options
    bounds = Plausibility() if bounds is None else bounds
    if not isinstance(p, BIDParams) or not isinstance(o, WorldOptions):
        raise TypeError("p must be a BIDParams and options a WorldOptions")
    if not isinstance(bounds, Plausibility):
        raise TypeError(f"bounds must be a Plausibility or None, got {type(bounds).__name__}")
    duration = real("duration", duration, 0.0, 3600.0)
    dt = real("dt", dt, 1e-5, 0.05)
    if not duration > 0:
        raise InvalidParameter("duration", duration, "in (0, 3600] [s]")
    if 0.0 < o.observer_tau < dt:
        raise InvalidParameter("WorldOptions.observer_tau", o.observer_tau,
                               f"0 (off) or >= dt = {dt:g} [s]")  # fmt: skip
    if max_stances is not None and (isinstance(max_stances, bool) or not isinstance(
            max_stances, int | np.integer) or max_stances < 1):  # fmt: skip
        raise InvalidParameter("max_stances", max_stances, "an integer >= 1, or None")
    ground = o.stones if o.stones is not None else (o.terrain or Flat(p.z_floor))
    if o.stones is not None:
        z0 = o.stones.stone(0).height
    else:
        z0 = ground.height_at(0.0, 0.0) if o.known else p.z_floor
    pos = (0.0, 0.0, z0 + p.dz_apex) if pos0 is None else pos0
    s = np.concatenate([vector("pos0", pos, 3, -INPUT_LIMIT, INPUT_LIMIT, "m"),
                        vector("vel0", vel0, 3, -INPUT_LIMIT, INPUT_LIMIT, "m/s")])  # fmt: skip
    if not s[2] > ground.height_at(s[0], s[1]):
        raise InvalidParameter("pos0[2]", s[2], f"> the ground there, "
                               f"{ground.height_at(s[0], s[1]):g} [m]")  # fmt: skip
    if o.paper_feet:
        run = _compiled_world(p, o, s, duration, dt, joystick, external_force, first_leg,
                              bounds, max_stances)  # fmt: skip
        run.engine_reason = ("the paper's feet on its flat floor: the compiled BID loop "
                             "(runlab.bid.world_loop) with the paper's feet, as "
                             "runlab.bid.simulate, with the world's inputs")  # fmt: skip
        return run
    table = ground_table(ground)
    name = type(ground).__name__
    if table is not None:
        run = _compiled_terrain(p, o, s, z0, ground, table, world_loop, duration, dt, joystick,
                                external_force, first_leg, bounds, max_stances)  # fmt: skip
        run.engine_reason = (f"swinging feet on a {name} ground: the compiled BID loop "
                             "(runlab.bid.world_loop) with swinging feet")  # fmt: skip
        return run
    holds = all(hasattr(ground, a) for a in ("project", "margin"))
    table = GroundTable(np.zeros(0), np.array([float(z0)]), holds, np.zeros((0, STONE.size)))
    run = _compiled_terrain(p, o, s, z0, ground, table, ground_twin(ground), duration, dt,
                            joystick, external_force, first_leg, bounds, max_stances)  # fmt: skip
    run.engine = "python"
    run.engine_reason = (f"a {name} ground has no compiled table (runlab.bid.ground."
                         "ground_table takes Flat, Steps, SteppingStones): the world loop's "
                         "own code run as Python, with the ground's methods "
                         "(runlab.bid.world_loop.ground_twin)")  # fmt: skip
    return run


def _compiled_world(p, o, s, duration, dt, joystick, external_force, first_leg, bounds,
                    max_stances) -> WorldRun:  # fmt: skip
    """The world on the paper's flat floor with the paper's feet (``o.paper_feet``): the BID
    loop with the paper's feet (:func:`runlab.bid.simulate.run_loop`); the observer, the
    known force, the stance feedback and the stop after ``max_stances`` its inputs."""
    n = round(duration / dt)
    world = WorldInputs(np.zeros(OB.size), o.observer_tau, _observer_noise(o, n), NO_LIMITS,
                        max_stances or 0, True)  # fmt: skip
    ctrl = BIDController(p, joystick, first_leg=first_leg, dt=dt,
                         stance_gains=tuple(o.stance_gains))  # fmt: skip
    out = run_loop(p, ctrl, s, duration, dt, joystick, external_force, bounds, world)
    series = loop_series(p, dt, out)
    ns = out.stances
    st = series.pop("stances")
    stances = {k: st[k] for k in ("t_td", "t_to", "leg", "foot", "plan", "td_state", "to_state",
                                  "target2", "max_leg_length")}  # fmt: skip
    stances["floor"] = np.full(ns, float(p.z_floor))
    stances["kind"] = ["expected"] * ns
    counts = {name: int(out.counts[i]) for i, name in enumerate(EV._fields)}
    failure = None
    if out.status:
        if out.status in PLAUSIBILITY_REASONS:
            b = float(bounds.as_array()[out.status - min(PLAUSIBILITY_REASONS)])
            failure = fail(out.status, out.t_fail, out.state, "",
                           Plausibility.message(out.status, out.value, b))  # fmt: skip
        else:
            failure = fail(out.status, out.t_fail, out.state)
    return WorldRun(**series, stances=stances, failure=failure, options=o,
                    terrain=Flat(p.z_floor), force_estimate=out.rec[:, R.fhat : R.fhat + 3],
                    touchdowns=_touchdowns(out.touchdowns), events=counts)  # fmt: skip


def _touchdowns(tds: np.ndarray) -> dict:
    """``WorldRun.touchdowns`` from the loop's rows (:data:`~runlab.bid.world_loop.TD`)."""
    return {"t": tds[:, TD.t].copy(), "leg": tds[:, TD.leg].astype(int),
            "foot": tds[:, TD.foot : TD.foot + 3].copy(),
            "kind": [KIND_NAMES[int(c)] for c in tds[:, TD.kind]]}  # fmt: skip


def _observer_noise(o: WorldOptions, n: int) -> np.ndarray:
    """The observer's noise stream: one (3,) draw per tick (as
    :meth:`MomentumObserver.measure`), or (0, 3) without noise."""
    if o.observer_noise > 0.0:
        return o.observer_noise * np.random.default_rng(o.noise_seed).standard_normal((n + 1, 3))
    return np.zeros((0, 3))


def _compiled_terrain(p, o, s, z0, ground, table, loop, duration, dt, joystick,
                      external_force, first_leg, bounds, max_stances) -> WorldRun:  # fmt: skip
    """The world with swinging feet on ``ground`` (known or not) and any leg limits: the
    loop of :mod:`runlab.bid.world_loop` (``loop``: compiled, on the ground's ``table``, or
    its Python twin on a ground with none)."""
    n = round(duration / dt)
    t_grid = np.arange(n + 1) * dt
    cmd = sample_joystick(joystick, t_grid)
    nom, phi = integrate_joystick(cmd, dt, s[:2], 0.0)
    fext = sample_force(external_force, t_grid)
    cp = controller_params(p, "predicted", tuple(o.stance_gains))
    cs = np.zeros(CS.size)
    cs[CS.leg] = first_leg
    for i in range(2):
        cs[CS.target + 2 * i : CS.target + 2 * i + 2] = s[:2]
    wc = np.zeros(WC.size)
    wc[WC.target_z : WC.target_z + 2] = z0
    wc[WC.floor] = p.z_floor
    wc[WC.belief] = z0
    ft = np.zeros((2, FT.size))
    for i in range(2):  # both feet lift off at 0 from the origin
        foot_lift(ft, i, 0.0)
    ahead = np.zeros((2, 2, AHEAD_MAX))
    past = np.zeros((2, 2, past_capacity(dt)))
    lim = o.limits
    swing_lim = (math.inf, math.inf) if lim is None else (lim.max_length, lim.max_swing_speed)
    out = new_records(n, duration, p.T_s)
    rec, st, tds, ap, counts, fail_state, detail = out
    t0 = time.perf_counter()
    kk, ns, ntd, na, status, t_fail, value = loop(
        s, dt, n, Series(nom, cmd, phi, fext), Control(cs, wc, cp),
        PlantParams(float(p.m), float(p.g), float(p.z_floor), bool(p.projection),
                    _limits(lim)), table,
        Swing(bool(o.known), float(o.swing_clearance), swing_lim, ft, ahead, past),
        Observer(np.zeros(OB.size), float(o.observer_tau), _observer_noise(o, n)),
        bounds.as_array(), Mode(False, False, max_stances or 0), out)  # fmt: skip
    wall = time.perf_counter() - t0
    nc = complete_stances(st, ns)
    series = loop_series(p, dt, LoopOutput(t_grid, nom, phi, cmd, fext, rec[:kk], st, nc,
                                           ap[:na], counts, status, t_fail, value, fail_state,
                                           wall))  # fmt: skip
    series["stances"]["floor"] = st[:nc, ST.floor].copy()
    series["stances"]["kind"] = [KIND_NAMES[int(c)] for c in st[:nc, ST.kind]]
    touchdowns = _touchdowns(tds[:ntd])
    events = {name: int(counts[i]) for i, name in enumerate(EV._fields)}
    events["foothold_held"] = int(wc[WC.held])
    failure = _loop_failure(status, t_fail, fail_state, value, detail, bounds, o.stones,
                            int(wc[WC.k]))  # fmt: skip
    return WorldRun(**series, failure=failure,
                    options=o, terrain=ground, force_estimate=rec[:kk, R.fhat : R.fhat + 3],
                    touchdowns=touchdowns, events=events)  # fmt: skip


def _loop_failure(status, t, state, value, detail, bounds, stones, k) -> Failure | None:
    """The failure of a world run from the loop's status and ``detail`` (``k``: the stance a
    missed stone was planned onto)."""
    if not status:
        return None
    if status in PLAUSIBILITY_REASONS:
        b = float(bounds.as_array()[status - min(PLAUSIBILITY_REASONS)])
        return fail(status, t, state, "", Plausibility.message(status, value, b))
    x, y, z = detail[DETAIL.pos : DETAIL.pos + 3]
    if status == MISSED_STONE:
        if detail[DETAIL.which] == 3.0:
            return fail(status, t, state, f" (over the pit at ({x:.4g}, {y:.4g}) m)")
        st = stones.planned(k)
        return fail(status, t, state, f" (at ({x:.4g}, {y:.4g}) m, stone {k} at "
                    f"({st.x:.4g}, {st.y:.4g}) m)")  # fmt: skip
    if status != STUBBED:
        return fail(status, t, state)
    i = int(detail[DETAIL.foot])
    cm = 100 * float(detail[DETAIL.depth])
    if detail[DETAIL.which] == 1.0:
        text = f" (foot {i} at ({x:.4g}, {y:.4g}, {z:.4g}) m, {cm:.3g} cm under the ground)"
    else:
        text = (f" (the landing foot {i} at ({x:.4g}, {y:.4g}, {z:.4g}) m, into the face of "
                f"a step {cm:.3g} cm above it)")
    return fail(status, t, state, text)

"""The biped's one closed loop: a Python driver over a plant's compiled or Python segment.

:func:`drive` owns what every run on every plant shares: the result and its records, the
sensing (noise and delay, :mod:`runlab.biped.sensing`), the controller's calls in Python
(``start``, ``notify`` at events, ``decide`` at its decisions, ``control`` when the loop
cannot run its law), the pushes, the failures and their wording, ``stop`` and ``progress``.
Between two of those, a plant's *segment* runs the ticks: it holds the torque (zero-order
hold), steps the plant, finds the events and checks the pose, and returns to the driver
with a code (:data:`RETURN`) when Python must act. The segment and what the driver asks of
the plant besides it are a :class:`LoopPlant`:

- runlab's rigid plant (:mod:`runlab.biped.compiled_loop`): the segment is compiled (or its
  Python twin), runs the controller's law itself when it can, and locates events inside
  a tick;
- MuJoCo (:mod:`runlab.biped.mujoco_loop`): the segment is Python around ``mj_step``, one
  tick at a time, with contacts seen at ticks through the debounced foot switch.

Both fill the same arrays (:class:`Records`, the state ``S`` of :data:`STATE`, the
settings ``cfg`` of :data:`CFG`) and resume at the same stages (:data:`STAGE`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any, NamedTuple, Protocol

import numpy as np

from runlab._jit import jit
from runlab.biped.dynamics import GROUND_EDGES, ground_array
from runlab.biped.equations import FLIGHT
from runlab.biped.pose import POSE, pose_check, pose_message
from runlab.biped.result import BipedResult, add_apex, checked_torque, finish, tell
from runlab.biped.sensing import Sensing
from runlab.errors import StepFailure
from runlab.hybrid.failure import Failure
from runlab.layout import codes, layout

#: The loop's state ``S``, shared by the compiled loop and Python.
STATE = layout(
    "LoopState",
    t=1,  # [s]
    tick_end=1,  # [s] the end of the current tick
    h_sub=1,  # [s] its RK4 step
    mode=1,  # -1 flight, else the stance leg
    n=1,  # ticks recorded
    calls=1,  # control calls recorded
    anchor=2,  # [m] the stance foot at its touchdown
    has_anchor=1,
    drift=1,  # [m] the stance foot's largest drift from its anchor
    stop=1,  # stop at the end of this tick
    push=1,  # a push is still to come
    given=1,  # Python put the control call's torque in tau (and its reference in ref)
)

#: The run's settings ``cfg``.
CFG = layout(
    "LoopSettings",
    max_pitch=1,  # [rad]
    min_hip=1,  # [m]
    leg_margin=1,  # [rad]
    friction=1,
    weight=1,  # [N]
    act=4,  # the plant's actuators, ActuatorParams.as_array()
    ground=2 * GROUND_EDGES,  # the ground, SimOptions.ground, as dynamics.ground_array
    law=1,  # 1: the loop runs the controller's law; 0: Python's control at each call
    same_terms=1,  # 1: the controller's model terms are the plant's (exact sensing, same model)
    exact=1,  # 1: the controller sees the true state
    delay=1,  # [ticks]
    push_time=1,  # [s]
    substeps=1,
    dt=1,  # [s]
    update_on_event=1,
)

#: The stages of a tick, where :func:`_segment` starts: ``at_tick`` a new tick;
#: ``control_at_tick`` its state is recorded, its control call is next; ``unload_check`` the
#: torque is known, in stance the check that it keeps the foot loaded; ``after_unload``
#: Python handled the liftoff at the tick boundary, a flight control call is next; ``hold``
#: the torque is held for the tick; ``after_event`` Python handled a contact event inside the
#: tick, the torque is recomputed; ``substeps`` the integration of the tick goes on.
STAGE = codes("Stage", "at_tick", "control_at_tick", "unload_check", "after_unload", "hold",
              "after_event", "substeps")  # fmt: skip
#: Where Python resumes after control point 1, 2 or 3.
RESUME = (STAGE.control_at_tick, STAGE.after_unload, STAGE.after_event)
#: What :func:`_segment` returned for (``info[0]``): ``need_control`` (``info[1]``: the
#: control point) the controller decides first; ``event`` (``info[1]``: :data:`EVENT`);
#: ``need_torque`` (``info[1]``: the control point) Python's control call gives the torque.
RETURN = codes("Return", "done", "stopped", "failed", "need_control", "event", "need_torque")
#: The events (``info[1]``): ``unload`` is the liftoff at a tick boundary.
EVENT = codes("Event", "touchdown", "liftoff", "apex", "unload", "push")
#: The failures (``info[1]``), their values in ``info[2:]`` (``pose``: ``info[3:6]`` are
#: :func:`~runlab.biped.pose.pose_check`'s value, leg and outcome; ``diverged``: another
#: engine's state diverged).
FAIL = codes("Failure", "torque", "state", "strike", "pose", "friction", "diverged", "riser")


class Sense(NamedTuple):
    """The sensing's arrays (:class:`runlab.biped.sensing.Sensing`)."""

    sd: np.ndarray  # (14,) standard deviations of q's and v's noise
    noise: np.ndarray  # (rows, 14) the stream of standard normals
    st: np.ndarray  # the stream's state
    samples: np.ndarray  # (ticks, 14) the samples taken at ticks
    ep: np.ndarray  # the estimator's parameters (empty: no sensor model)
    est: np.ndarray  # the estimator's memory
    truth: np.ndarray  # (ticks, 14) the true state at ticks (for the errors only)


class Records(NamedTuple):
    """The arrays the loop fills: per tick (``t``, ``q``, ``v``, ``tau``, ``force``,
    ``mode``: the result's own) and per control call (``call_*``)."""

    t: np.ndarray  # (n, 1)
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    force: np.ndarray
    mode: np.ndarray  # (n, 1), as floats
    call_t: np.ndarray  # (calls, 1)
    call_mode: np.ndarray  # (calls, 1)
    call_com: np.ndarray  # (calls, 2)
    call_ref: np.ndarray  # (calls, 2)



@jit
def tick_due(t, t_end, mode, S, cfg, info):
    """At a tick's start, whether a segment must return to the driver first: the run is done
    (``RETURN.done``), or a push is due at this tick (``RETURN.event``, ``EVENT.push``)."""
    if not t < t_end - 1e-12:
        info[0] = RETURN.done
        return True
    if S[STATE.push] != 0.0 and t >= cfg[CFG.push_time] - 1e-12:
        info[0], info[1], info[2], info[3] = RETURN.event, EVENT.push, t, mode
        return True
    return False


@jit
def pose_failed(q, feet, mode, ground, cfg, check_feet, t, info):
    """The end-of-tick pose check (:func:`~runlab.biped.pose.pose_check`) of the tick that
    ends at ``t`` (kept in ``info[2]``): True, with the failure in ``info``, when it fails."""
    info[2] = t
    outcome, value, leg = pose_check(q, feet, mode, ground, cfg[CFG.max_pitch], cfg[CFG.min_hip],
                                     cfg[CFG.leg_margin], check_feet)  # fmt: skip
    if outcome == POSE.ok:
        return False
    info[0], info[1], info[3], info[4], info[5] = RETURN.failed, FAIL.pose, value, leg, outcome
    return True


_EVENT_NAMES = ("touchdown", "liftoff", "apex", "liftoff")


def _failure_message(code: int, info: np.ndarray, opt) -> tuple[str, str]:
    if code == FAIL.torque:
        return "non_finite_state", f"controller returned torques {info[3:7]}"
    if code == FAIL.state:
        return "non_finite_state", "the state became non-finite"
    if code == FAIL.diverged:
        return "non_finite_state", "MuJoCo's state diverged"
    if code == FAIL.strike:
        return "swing_strike", f"swing foot {int(info[3])} hit the ground in stance"
    if code == FAIL.pose:
        return pose_message(int(info[5]), float(info[3]), int(info[4]), opt)
    if code == FAIL.riser:
        return "riser_strike", (f"foot {int(info[3])} met a step's riser "
                                f"{100.0 * info[4]:.1f} cm below its top")
    return "friction_exceeded", f"|lambda_x|/lambda_y = {info[3]:.2f} > mu = {opt.friction}"


class LoopPlant(Protocol):
    """A plant as :func:`drive` runs it: its segment and what the driver asks of it.

    Attributes
    ----------
    segment
        ``segment(prog, models, q, v, tau, ref, S, rec, info, at, t_end, cfg, sense)``:
        run from the stage ``at`` (:data:`STAGE`) until Python must act, with ``q, v`` the
        true state (updated in place), ``tau`` the held torque, ``S`` the loop's state, and
        what it returns for in ``info`` (:data:`RETURN`).
    models
        What the segment reads of the plant (and of the controller's model).
    ground
        The ground ``[x_1, h_1, ...]`` [m] (:func:`~runlab.biped.dynamics.ground_height`).
    same_model
        Whether the controller's model is the plant's (the loop may reuse the plant's terms).
    """

    segment: Callable[..., None]
    models: Any
    ground: np.ndarray
    same_model: bool

    def begin(self, q: np.ndarray, v: np.ndarray) -> None:
        """After the controller's ``start``: put the plant's own reading into ``q, v``."""

    def push(self, q: np.ndarray, v: np.ndarray, impulse: float, mode: int) -> np.ndarray:
        """The push ``impulse`` [N s] on the hip at this tick; the velocity just after."""

    def apex_state(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The state at the apex the segment just returned for (copies)."""

    def observe(self, q: np.ndarray, v: np.ndarray, mode: int) -> tuple[np.ndarray, np.ndarray]:
        """What the controller's ``control`` sees of the sensed ``q, v`` in ``mode``."""

    def close(self, res: BipedResult) -> None:
        """Add the plant's own measures to the finished result."""


def settings(opt, robot, plant: LoopPlant, law: bool, exact: bool) -> np.ndarray:
    """The run's settings ``cfg`` (:data:`CFG`) under the options ``opt``."""
    cfg = np.zeros(CFG.size)
    cfg[CFG.max_pitch], cfg[CFG.min_hip], cfg[CFG.leg_margin] = (opt.max_pitch, opt.min_hip_height,
                                                           opt.leg_margin)  # fmt: skip
    cfg[CFG.friction], cfg[CFG.weight] = opt.friction, robot.total_mass * robot.params.gravity
    cfg[CFG.act:CFG.act + 4] = opt.actuators.as_array()
    cfg[CFG.ground:CFG.ground + 2 * GROUND_EDGES] = ground_array(plant.ground)
    cfg[CFG.law], cfg[CFG.same_terms] = law, plant.same_model and exact
    cfg[CFG.exact], cfg[CFG.delay] = exact, opt.sensor_delay
    cfg[CFG.push_time], cfg[CFG.substeps], cfg[CFG.dt] = opt.push_time, opt.substeps, opt.dt
    cfg[CFG.update_on_event] = opt.update_on_event
    return cfg


def drive(robot, controller, q: np.ndarray, v: np.ndarray, t_end: float, opt, plant: LoopPlant,
          res: BipedResult, law: bool, program: Callable[[], Any], stop: Callable | None,
          progress: Callable | None) -> BipedResult:  # fmt: skip
    """Run the closed loop from the checked flight state ``q, v`` to ``t_end`` [s].

    Parameters
    ----------
    robot
        The plant's model (:class:`~runlab.biped.model.PlanarBiped`).
    controller
        A :class:`~runlab.hybrid.Controller`.
    opt
        The :class:`~runlab.biped.options.SimOptions`.
    plant
        The plant's segment and hooks (:class:`LoopPlant`).
    res
        The result to fill (:func:`~runlab.biped.result.new_result`), with its ``engine``.
    law
        Whether the segment runs the controller's law itself (else ``control`` is called in
        Python at each control tick).
    program
        The controller's current program, read before each segment (:mod:`runlab.biped.program`).
    stop, progress
        As :func:`runlab.biped.simulate.simulate`'s.
    """
    wall0 = time.perf_counter()
    T, Q, V, TAU, F, MODE = res.t, res.q, res.v, res.tau, res.force, res.mode
    n_max = T.shape[0]
    ncall = 2 * n_max + 16
    rec = Records(T.reshape(-1, 1), Q, V, TAU, F, np.zeros((n_max, 1)), np.zeros((ncall, 1)),
                  np.zeros((ncall, 1)), np.zeros((ncall, 2)), np.zeros((ncall, 2)))  # fmt: skip
    sensors = Sensing(opt, n_max, robot)
    cfg = settings(opt, robot, plant, law, sensors.exact)
    segment, models = plant.segment, plant.models
    S = np.zeros(STATE.size)
    S[STATE.mode] = FLIGHT
    S[STATE.push] = opt.push_impulse != 0.0
    info = np.zeros(8)
    tau = np.zeros(4)
    ref = np.full(2, np.nan)
    reference = getattr(controller, "reference", None)

    def fail(reason: str, message: str, tt: float) -> None:
        res.failure = Failure(reason, message, tt, np.concatenate([q, v]))

    def record(kind: str, value: Any) -> None:
        res.records[kind].append(value)

    def seen() -> tuple[np.ndarray, np.ndarray]:
        if sensors.exact:
            return q, v
        return sensors.seen(q, v)

    try:
        controller.start(0.0, q, v, record)
    except StepFailure as err:
        fail(err.reason, str(err), 0.0)
    plant.begin(q, v)
    at = STAGE.at_tick
    sense = Sense(sensors.sd, sensors.noise, sensors.st, sensors.samples, sensors.ep,
                      sensors.est, sensors.truth)
    while res.failure is None:
        prog = program()
        sensors.reserve(n_max - int(S[STATE.n]) + 2)
        if sensors.noise is not sense.noise:  # the stream grew
            sense = Sense(sensors.sd, sensors.noise, sensors.st, sensors.samples, sensors.ep,
                      sensors.est, sensors.truth)
        try:
            segment(prog, models, q, v, tau, ref, S, rec, info, at, t_end, cfg, sense)
        except np.linalg.LinAlgError:
            fail("task_singular", "the task-space matrix E1 S^T is singular", float(S[STATE.t]))
            break
        code = int(info[0])
        t = float(S[STATE.t])
        mode = int(S[STATE.mode])
        n = int(S[STATE.n])
        if code in (RETURN.done, RETURN.stopped):
            break
        if code == RETURN.failed:
            reason, message = _failure_message(int(info[1]), info, opt)
            fail(reason, message, float(info[2]))
            break
        if code == RETURN.need_control:  # the controller decides in Python, the torque is compiled
            try:
                controller.decide(t, *plant.observe(*seen(), mode), mode)  # as the law sees it
            except StepFailure as err:
                fail(err.reason, str(err), t)
                break
            at = RESUME[int(info[1]) - 1]
            if stop is not None and stop(res):  # the apex update records a stride
                S[STATE.stop] = 1.0
            continue
        if code == RETURN.need_torque:  # the controller's own control call, in Python
            qs, vs = plant.observe(*seen(), mode)
            tq = checked_torque(controller, t, qs.copy(), vs.copy(), mode, fail)
            if tq is None:
                break
            tau[:] = tq
            ref[:] = reference(t, mode) if reference is not None else np.nan
            S[STATE.given] = 1.0
            at = RESUME[int(info[1]) - 1]
            if stop is not None and stop(res):
                S[STATE.stop] = 1.0
            continue
        kind_ev, tt, leg = int(info[1]), float(info[2]), int(info[3])
        if kind_ev == EVENT.push:  # a push at this tick, before its state is recorded
            v[:] = plant.push(q, v, opt.push_impulse, mode)
            record("push", (t, opt.push_impulse))
            S[STATE.push] = 0.0
            at = STAGE.at_tick
            continue
        if kind_ev == EVENT.apex:
            add_apex(res, robot, tt, *plant.apex_state(q, v))
        qm, vm = sensors.measure(q, v)
        if kind_ev == EVENT.touchdown:  # as its stance's control calls will see it (MuJoCo:
            qm, vm = plant.observe(qm, vm, leg)  # the contact-aided velocity, post-impact)
        tell(res, controller, _EVENT_NAMES[kind_ev], tt, qm, vm, leg, fail)
        if kind_ev == EVENT.unload:  # the liftoff at a tick boundary
            S[STATE.mode], S[STATE.has_anchor] = FLIGHT, 0.0
            MODE[n] = FLIGHT
            rec.mode[n, 0] = FLIGHT
            at = STAGE.after_unload
        else:  # a contact switch recomputes the torque (update_on_event), an apex does not
            at = STAGE.after_event if kind_ev < EVENT.apex else STAGE.substeps
        if res.failure is not None:
            break
        if progress is not None:
            progress(tt)
        if stop is not None and stop(res):
            S[STATE.stop] = 1.0
    n = int(S[STATE.n])
    MODE[:n] = rec.mode[:n, 0].astype(int)
    res.max_constraint_drift = float(S[STATE.drift])
    nc = int(S[STATE.calls])
    res.control_t = rec.call_t[:nc, 0].copy()
    res.control_mode = rec.call_mode[:nc, 0].astype(int)
    res.control_com = rec.call_com[:nc].copy()
    res.control_ref = rec.call_ref[:nc].copy()
    res.estimation = sensors.errors(robot) if sensors.model else None
    finish(res, n, float(S[STATE.t]), q, v, int(S[STATE.mode]), wall0)
    plant.close(res)
    return res

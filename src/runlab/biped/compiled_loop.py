"""The biped's closed loop on runlab's plant: one driver, compiled, with its Python twin.

One function, :func:`_segment`, runs the ticks between two things only Python can do: it
owns the tick (zero-order hold), the sensing (noise and delay, :mod:`runlab.biped.sensing`),
the control call, the RK4 steps, the event search, the records and the end-of-tick checks.
It returns to Python at a contact event or an apex (the controller's ``notify``), at a
push, at a decision of the controller's (the apex update of the foot placement), and, for
a controller whose law it cannot run, at every control call. :func:`simulate_plant` is the
Python side: the controller's decisions, failures, ``stop`` and ``progress``. The plant is a
:class:`~runlab.hybrid.Plant`, :class:`~runlab.biped.dynamics.BipedDynamics` on either
backend; the segment calls the same functions of :mod:`runlab.biped.dynamics` inline.

What runs where (the result's ``engine``, with the reason in ``engine_reason``):

- ``"compiled"``: the loop is compiled and runs the controller's law itself
  (:func:`runlab.biped.task_law.torque`, from the controller's exported program) on the
  controller's own model at the state it sees: runlab's task-space controller (momentum
  foot placement or TSLIP-VPPC), under any sensing, push, model error or torque limit.
- ``"mixed"``: the loop is compiled and calls the controller's ``control`` in Python at each
  control tick: any other controller, or one whose model terms come from another backend.
- ``"python"``: the same functions uncompiled (``engine="python"``), the readable reference
  path; with ``dynamics="pinocchio"`` the plant's model terms come from Pinocchio.

The twin (:func:`python_twins`) is built from the compiled functions' own code, as
:mod:`runlab.biped.dynamics` does for the model, so both paths run the same code;
``tests/biped/test_compiled_loop.py`` holds them bitwise equal.
"""

from __future__ import annotations

import math
import time
import types
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from runlab._jit import jit
from runlab.biped import kernel, sensing, task_law
from runlab.biped.dynamics import (
    FLIGHT,
    BipedDynamics,
    _pin_com,
    _pin_com_velocity,
    _pin_feet,
    _python_twins,
    ground_height,
    impact,
    locate,
    rk4_from,
    solve,
)  # fmt: skip
from runlab.biped.equations import pin_all_terms as _pin_all_terms
from runlab.biped.kernel import all_terms
from runlab.biped.pose import POSE, pose_check, pose_message
from runlab.biped.program import PROG, SLOT
from runlab.biped.result import (
    BipedResult,
    add_apex,
    checked_torque,
    finish,
    new_result,
    start_state,
    tell,
)  # fmt: skip
from runlab.biped.saturation import saturate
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
    ground=2,  # the ground step, SimOptions.ground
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
#: :func:`~runlab.biped.pose.pose_check`'s value, leg and outcome).
FAIL = codes("Failure", "torque", "state", "strike", "pose", "friction")


class Models(NamedTuple):
    """The models the loop reads: the plant's, the controller's (its law's terms) and the
    controller's compiled tables (its landing guard); tables of
    :func:`runlab.biped.kernel.tables`, or a :class:`~runlab.biped.model.PlanarBiped` in the
    Pinocchio twin."""

    plant: Any
    control: Any
    landing: Any


class Sense(NamedTuple):
    """The sensing's arrays (:class:`runlab.biped.sensing.Sensing`)."""

    sd: np.ndarray  # (14,) standard deviations of q's and v's noise
    noise: np.ndarray  # (rows, 14) the stream of standard normals
    st: np.ndarray  # the stream's state
    samples: np.ndarray  # (ticks, 14) the samples taken at ticks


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
def _record_call(prog, t, mode, com, ref, rec, S):
    """Record a control call: time, mode, the plant's COM and the controller's COM
    reference ``ref`` (the law's base path when it is the one the mode asks for)."""
    CT, CM, CC, CR = rec.call_t, rec.call_mode, rec.call_com, rec.call_ref
    nc = int(S[STATE.calls])
    CT[nc, 0] = t
    CM[nc, 0] = mode
    CC[nc, :2] = com
    if S[STATE.given] != 0.0 or (mode != FLIGHT) == (prog.P[PROG.kind] != 0):
        CR[nc, :2] = ref
    else:
        CR[nc, :2] = task_law.reference(prog, t, mode)
    S[STATE.calls] = nc + 1


@jit
def _plant_com(terms, q, v, tab):
    """The plant's COM at ``(q, v)`` from its terms there (``all_terms``' COM is
    ``kernel.com``'s, the same sums; the Pinocchio twin reads ``PlanarBiped.com``)."""
    return terms[2]


def _pin_plant_com(terms, q, v, robot):
    return _pin_com(q, v, robot)


@jit
def _controller_state(q, v, cfg, sense):
    """What the controller sees now (:func:`runlab.biped.sensing.seen`)."""
    if cfg[CFG.exact] != 0.0:
        return q, v
    return sensing.seen(int(cfg[CFG.delay]), sense.st, sense.samples)


@jit
def _control_point(which, prog, models, t, q, v, mode, terms, tau, ref, rec, S, info, cfg,
                   sense):  # fmt: skip
    """A control call at the loop's control point ``which`` (1-3): 0 when the torque is in
    ``tau`` (clipped to the plant's actuators) and recorded; 1 when Python must act first
    (``info``: a decision, or a torque of its own); 2 on a failure."""
    if cfg[CFG.law] == 0.0:
        if S[STATE.given] == 0.0:
            info[0], info[1] = RETURN.need_torque, which
            return 1
        tq = tau.copy()
        base = ref
    else:
        if mode == FLIGHT and prog.P[PROG.apex_pending] != 0.0 and t >= prog.P[PROG.plan_t0]:
            info[0], info[1] = RETURN.need_control, which  # the apex update is due
            return 1
        qs, vs = _controller_state(q, v, cfg, sense)
        tc = terms if cfg[CFG.same_terms] != 0.0 else all_terms(qs, vs, models.control)
        tq, base = task_law.torque(prog, t, qs, vs, mode, tc, models.landing)
        if not math.isfinite(tq[0] + tq[1] + tq[2] + tq[3]):
            info[0], info[1], info[2] = RETURN.failed, FAIL.torque, t
            for i in range(4):
                info[3 + i] = tq[i]
            return 2
    saturate(tq, v, cfg[CFG.act:CFG.act + 4])
    tau[:] = tq
    _record_call(prog, t, mode, _plant_com(terms, q, v, models.plant), base, rec, S)
    S[STATE.given] = 0.0
    return 0


@jit
def _stance_events(f, lam, mode, ground):
    """:func:`~runlab.biped.dynamics.events` in stance from the feet ``f`` and ``lambda``."""
    out = np.empty(3)
    sw = 1 - mode
    out[0], out[1], out[2] = lam[1], f[sw, 1] - ground_height(f[sw, 0], ground), 1.0
    return out


@jit
def _flight_events(f, q, v, tab, ground):
    """:func:`~runlab.biped.dynamics.events` in flight from the feet ``f``."""
    out = np.empty(3)
    out[0] = f[0, 1] - ground_height(f[0, 0], ground)
    out[1] = f[1, 1] - ground_height(f[1, 0], ground)
    out[2] = kernel.com_velocity(q, v, tab)[1]
    return out


@jit
def _segment(prog, models, q, v, tau, ref, S, rec, info, at, t_end, cfg, sense):
    """Run the loop from the resume point ``at`` until Python must act; see the module.

    The model terms and the acceleration at the current state are kept while the state and
    the torque stand: the control call, the unloading check, the events and the first RK4
    stage at a tick's start share one evaluation, and the end of a stance step gives the
    next tick's (the same functions on the same inputs: the same numbers).
    """
    T, Q, V, TAU, F = rec.t, rec.q, rec.v, rec.tau, rec.force
    max_pitch, min_hip, leg_margin = cfg[CFG.max_pitch], cfg[CFG.min_hip], cfg[CFG.leg_margin]
    friction, weight = cfg[CFG.friction], cfg[CFG.weight]
    ground = cfg[CFG.ground:CFG.ground + 2]
    dt, substeps = cfg[CFG.dt], cfg[CFG.substeps]
    tab = models.plant
    t = S[STATE.t]
    mode = int(S[STATE.mode])
    n = int(S[STATE.n])
    terms = all_terms(q, v, tab)  # at (q, v)
    f_c = kernel.feet(q, tab)  # at q
    g_fl = _flight_events(f_c, q, v, tab, ground)  # flight events at (q, v)
    a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])  # at (q, v, tau)
    acc_ok = False
    while True:
        if at == STAGE.at_tick:
            if not t < t_end - 1e-12:
                info[0] = RETURN.done
                break
            if S[STATE.push] != 0.0 and t >= cfg[CFG.push_time] - 1e-12:
                S[STATE.t], S[STATE.mode], S[STATE.n] = t, mode, n
                info[0], info[1], info[2], info[3] = RETURN.event, EVENT.push, t, mode
                return
            T[n, 0] = t
            Q[n] = q
            V[n] = v
            rec.mode[n, 0] = mode
            if cfg[CFG.exact] == 0.0:
                sensing.sample_tick(q, v, sense.sd, sense.noise, sense.st, sense.samples)
            at = STAGE.control_at_tick
        # (after the unload, the tick's mode is recorded as flight)
        if at == STAGE.control_at_tick or at == STAGE.after_unload:
            which = 1 if at == STAGE.control_at_tick else 2
            got = _control_point(which, prog, models, t, q, v, mode, terms, tau, ref, rec, S,
                                 info, cfg, sense)  # fmt: skip
            if got != 0:
                S[STATE.t], S[STATE.mode], S[STATE.n] = t, mode, n
                return
            acc_ok = False
            at = STAGE.unload_check if which == 1 else STAGE.hold
        if at == STAGE.unload_check:
            if mode != FLIGHT:
                a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])
                acc_ok = True
                if lam_c[1] <= 0.0:
                    S[STATE.t], S[STATE.mode], S[STATE.n] = t, mode, n
                    info[0], info[1], info[2], info[3] = RETURN.event, EVENT.unload, t, mode
                    return
                F[n] = lam_c
            at = STAGE.hold
        if at == STAGE.hold:
            TAU[n] = tau
            n += 1
            t_tick_end = min(t + dt, t_end)
            S[STATE.tick_end] = t_tick_end
            S[STATE.h_sub] = (t_tick_end - t) / substeps
            at = STAGE.substeps
        elif at == STAGE.after_event:
            if cfg[CFG.update_on_event] != 0.0:
                got = _control_point(3, prog, models, t, q, v, mode, terms, tau, ref, rec, S,
                                     info, cfg, sense)  # fmt: skip
                if got != 0:
                    S[STATE.t], S[STATE.mode], S[STATE.n] = t, mode, n
                    return
                acc_ok = False
            at = STAGE.substeps
        # ------------------------------------------------ substeps of the tick
        t_tick_end = S[STATE.tick_end]
        h_sub = S[STATE.h_sub]
        failed = False
        while t < t_tick_end - 1e-13:
            h = min(h_sub, t_tick_end - t)
            if not acc_ok:
                a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])
                acc_ok = True
            g0 = g_fl if mode == FLIGHT else _stance_events(f_c, lam_c, mode, ground)
            q1, v1 = rk4_from(q, v, h, tau, mode, tab, a_c)
            if not math.isfinite(q1.sum() + v1.sum()):
                info[0], info[1], info[2] = RETURN.failed, FAIL.state, t
                failed = True
                break
            f1 = kernel.feet(q1, tab)
            if mode == FLIGHT:
                g1 = _flight_events(f1, q1, v1, tab, ground)
            else:
                terms1 = all_terms(q1, v1, tab)
                a1, lam1 = solve(terms1[0], terms1[1], tau, mode, terms1[7], terms1[8])
                g1 = _stance_events(f1, lam1, mode, ground)
            k = -1
            he = math.inf
            for j in range(3):
                if g0[j] > 0.0 and g1[j] <= 0.0:
                    hj = locate(q, v, h, tau, mode, tab, ground, j, g0[j], g1[j])
                    if hj < he:  # the earliest (the first one on a tie, as min())
                        k, he = j, hj
            if k < 0:
                q[:] = q1
                v[:] = v1
                t = t + h
                f_c = f1
                if mode == FLIGHT:
                    terms = all_terms(q, v, tab)
                    g_fl = g1
                    acc_ok = False
                else:
                    terms, a_c, lam_c = terms1, a1, lam1
                    acc_ok = True
                continue
            q2, v2 = rk4_from(q, v, he, tau, mode, tab, a_c)
            q[:] = q2
            v[:] = v2
            t += he
            S[STATE.t], S[STATE.n] = t, n
            if mode == FLIGHT and k < 2:  # touchdown of foot k
                v[:] = impact(q, v, k, tab)[0]
                mode = k
                S[STATE.mode] = mode
                fe = kernel.feet(q, tab)
                S[STATE.anchor], S[STATE.anchor + 1], S[STATE.has_anchor] = fe[k, 0], fe[k, 1], 1.0
                info[0], info[1], info[2], info[3] = RETURN.event, EVENT.touchdown, t, k
                return
            if mode != FLIGHT and k == 0:  # liftoff
                info[0], info[1], info[2], info[3] = RETURN.event, EVENT.liftoff, t, mode
                S[STATE.mode], S[STATE.has_anchor] = FLIGHT, 0.0
                return
            if mode == FLIGHT and k == 2:  # apex
                S[STATE.mode] = mode
                info[0], info[1], info[2], info[3] = RETURN.event, EVENT.apex, t, -1
                return
            info[0], info[1], info[2], info[3] = RETURN.failed, FAIL.strike, t, 1 - mode
            failed = True
            break
        if failed:
            break
        # ------------------------------------------------ end of the tick
        fe = f_c
        if S[STATE.has_anchor] != 0.0:
            dx = fe[mode, 0] - S[STATE.anchor]
            dy = fe[mode, 1] - S[STATE.anchor + 1]
            S[STATE.drift] = max(S[STATE.drift], math.sqrt(dx * dx + dy * dy))
        info[2] = t
        outcome, value, leg = pose_check(q, fe, mode, ground, max_pitch, min_hip, leg_margin,
                                         True)  # fmt: skip
        if outcome != POSE.ok:
            info[0], info[1], info[3], info[4], info[5] = (RETURN.failed, FAIL.pose, value, leg,
                                                           outcome)  # fmt: skip
            break
        if mode != FLIGHT:
            if not acc_ok:
                a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])
                acc_ok = True
            if lam_c[1] > 0.01 * weight and abs(lam_c[0]) > friction * lam_c[1]:
                info[0], info[1], info[3] = RETURN.failed, FAIL.friction, abs(lam_c[0]) / lam_c[1]
                break
        if S[STATE.stop] != 0.0:
            info[0] = RETURN.stopped
            break
        at = STAGE.at_tick
    S[STATE.t], S[STATE.mode], S[STATE.n] = t, mode, n


_LOOP_NAMES = ("_record_call", "_controller_state", "_control_point", "_stance_events",
               "_flight_events", "_segment")  # fmt: skip
_TWINS: dict[bool, types.SimpleNamespace] = {}


def python_twins(pinocchio: bool) -> types.SimpleNamespace:
    """The loop as plain Python, from the compiled functions' own code: the law's twins
    (:func:`runlab.biped.task_law.python_twins`) and, with ``pinocchio``, the plant's model
    read from :class:`~runlab.biped.model.PlanarBiped` (the twins of
    :mod:`runlab.biped.dynamics`). The linear algebra and the sensing stay compiled."""
    if pinocchio not in _TWINS:
        env = dict(globals())
        env["task_law"] = task_law.python_twins()
        if pinocchio:
            dyn = _python_twins()
            env.update(all_terms=_pin_all_terms, _plant_com=_pin_plant_com,
                       rk4_from=dyn["rk4_from"], locate=dyn["locate"], impact=dyn["impact"],
                       kernel=types.SimpleNamespace(feet=_pin_feet,
                                                    com_velocity=_pin_com_velocity))  # fmt: skip
        for name in _LOOP_NAMES:
            py = globals()[name].py_func
            env[name] = types.FunctionType(py.__code__, env, name, py.__defaults__)
        _TWINS[pinocchio] = types.SimpleNamespace(segment=env["_segment"])
    return _TWINS[pinocchio]


_EVENT_NAMES = ("touchdown", "liftoff", "apex", "liftoff")


def _failure_message(code: int, info: np.ndarray, opt) -> tuple[str, str]:
    if code == FAIL.torque:
        return "non_finite_state", f"controller returned torques {info[3:7]}"
    if code == FAIL.state:
        return "non_finite_state", "the state became non-finite"
    if code == FAIL.strike:
        return "swing_strike", f"swing foot {int(info[3])} hit the ground in stance"
    if code == FAIL.pose:
        return pose_message(int(info[5]), float(info[3]), int(info[4]), opt)
    return "friction_exceeded", f"|lambda_x|/lambda_y = {info[3]:.2f} > mu = {opt.friction}"


def engine_of(controller, opt, robot) -> tuple[str, str, bool]:
    """``(engine, reason, law)``: which path runs (see the module) and why, and whether the
    loop runs the controller's law itself."""
    from runlab.biped.controller import SlipEmbeddingController

    if opt.engine == "python":
        engine, why = "python", "engine='python': the reference path, uncompiled"
    elif opt.dynamics != "compiled":
        engine, why = "python", f"dynamics={opt.dynamics!r}: the plant's model runs in Python"
    else:
        engine, why = "compiled", "the loop runs the controller's law compiled"
    cls = type(controller)
    own = isinstance(controller, SlipEmbeddingController) and all(
        getattr(cls, name) is getattr(SlipEmbeddingController, name)
        for name in ("control", "decide", "reference", "program", "current_program"))
    if not own:
        why = (f"{cls.__name__} is not runlab's task-space controller: its control() is "
               "called at each tick")  # fmt: skip
        return ("mixed" if engine == "compiled" else engine), why, False
    if controller.backend != opt.dynamics:
        why = (f"the controller's model terms come from {controller.backend.value!r}, the "
               f"plant's from {opt.dynamics!r}: its control() is called at each tick")
        return ("mixed" if engine == "compiled" else engine), why, False
    return engine, why, True


def simulate_plant(robot, controller, q0, v0, t_end, opt, stop: Callable | None,
                   progress: Callable | None) -> BipedResult:  # fmt: skip
    """The closed loop on runlab's plant, for :func:`runlab.biped.simulate.simulate`."""
    q, v = start_state(robot, q0, v0, t_end)
    wall0 = time.perf_counter()
    engine, why, law = engine_of(controller, opt, robot)
    pinocchio = opt.dynamics == "pinocchio"
    loop = python_twins(pinocchio) if engine == "python" else None
    segment = loop.segment if loop is not None else _segment
    res = new_result(robot, t_end, opt.dt)
    res.engine, res.engine_reason = engine, why
    T, Q, V, TAU, F, MODE = res.t, res.q, res.v, res.tau, res.force, res.mode
    n_max = T.shape[0]
    ncall = 2 * n_max + 16
    rec = Records(T.reshape(-1, 1), Q, V, TAU, F, np.zeros((n_max, 1)), np.zeros((ncall, 1)),
                  np.zeros((ncall, 1)), np.zeros((ncall, 2)), np.zeros((ncall, 2)))  # fmt: skip
    plant = BipedDynamics(robot, opt.dynamics, opt.ground)  # a runlab.hybrid.Plant
    tab = plant.tab  # what the loop's own (compiled or twin) calls of the plant read
    if law:  # the controller's own model: its terms, and its tables for the landing guard
        models = Models(tab, controller._model, controller._tab)
    else:
        models = Models(tab, tab, kernel.tables(robot.params))
    same_model = law and controller.robot.params == robot.params
    sensors = Sensing(opt, n_max)
    cfg = np.zeros(CFG.size)
    cfg[CFG.max_pitch], cfg[CFG.min_hip], cfg[CFG.leg_margin] = (opt.max_pitch, opt.min_hip_height,
                                                           opt.leg_margin)  # fmt: skip
    cfg[CFG.friction], cfg[CFG.weight] = opt.friction, robot.total_mass * robot.params.gravity
    cfg[CFG.act:CFG.act + 4] = opt.actuators.as_array()
    cfg[CFG.ground:CFG.ground + 2] = plant.ground
    cfg[CFG.law], cfg[CFG.same_terms] = law, same_model and sensors.exact
    cfg[CFG.exact], cfg[CFG.delay] = sensors.exact, opt.sensor_delay
    cfg[CFG.push_time], cfg[CFG.substeps], cfg[CFG.dt] = opt.push_time, opt.substeps, opt.dt
    cfg[CFG.update_on_event] = opt.update_on_event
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
    at = STAGE.at_tick
    while res.failure is None:
        prog = controller.current_program() if law else _NO_PROGRAM
        sensors.reserve(n_max - int(S[STATE.n]) + 2)
        sense = Sense(sensors.sd, sensors.noise, sensors.st, sensors.samples)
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
                controller.decide(t, *seen(), mode)
            except StepFailure as err:
                fail(err.reason, str(err), t)
                break
            at = RESUME[int(info[1]) - 1]
            if stop is not None and stop(res):  # the apex update records a stride
                S[STATE.stop] = 1.0
            continue
        if code == RETURN.need_torque:  # the controller's own control call, in Python
            qs, vs = seen()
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
            add_apex(res, robot, tt, q.copy(), v.copy())
        tell(res, controller, _EVENT_NAMES[kind_ev], tt, *sensors.measure(q, v), leg, fail)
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
    return finish(res, n, float(S[STATE.t]), q, v, int(S[STATE.mode]), None, wall0)


#: The program of a controller whose law runs in Python (the loop does not read it).
_NO_PROGRAM = task_law.program(np.zeros(PROG.size), np.zeros((SLOT.size, 6, 2)),
                               np.zeros((SLOT.size, 2)), (0, task_law.NO_SLIP, 0.0))

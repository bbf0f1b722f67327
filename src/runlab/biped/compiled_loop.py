"""runlab's rigid plant in the biped's one loop: its segment, compiled, with its Python twin.

:func:`runlab.biped.loop.drive` is the loop; this module is what it runs on runlab's
plant. One function, :func:`_segment`, runs the ticks between two things only Python can
do: it owns the tick (zero-order hold), the sensing (noise and delay,
:mod:`runlab.biped.sensing`), the control call, the RK4 steps, the event search, the
records and the end-of-tick checks. It returns to the driver at a contact event or an apex
(the controller's ``notify``), at a push, at a decision of the controller's (the apex
update of the foot placement), and, for a controller whose law it cannot run, at every
control call. :class:`RigidLoop` is the plant the driver runs
(:class:`~runlab.biped.loop.LoopPlant`): :class:`~runlab.biped.dynamics.BipedDynamics`, a
:class:`~runlab.hybrid.Plant`, on either backend; the segment calls the same functions of
:mod:`runlab.biped.dynamics` inline.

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
import types
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from runlab._jit import jit
from runlab.biped import kernel, sensing, task_law
from runlab.biped.contact_aided import stance_velocity
from runlab.biped.dynamics import (
    FLIGHT,
    GROUND_EDGES,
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
from runlab.biped.loop import CFG, EVENT, FAIL, RETURN, STAGE, STATE, drive, pose_failed, tick_due
from runlab.biped.program import PROG, SLOT
from runlab.biped.result import BipedResult, new_result, start_state
from runlab.biped.saturation import saturate


class Models(NamedTuple):
    """The models the loop reads: the plant's, the controller's (its law's terms) and the
    controller's compiled tables (its landing guard); tables of
    :func:`runlab.biped.kernel.tables`, or a :class:`~runlab.biped.model.PlanarBiped` in the
    Pinocchio twin."""

    plant: Any
    control: Any
    landing: Any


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
def _controller_state(q, v, mode, cfg, sense, tab):
    """What the controller sees now (:func:`runlab.biped.sensing.seen`): the state itself
    with exact sensing, else the sample, its velocity contact-aided in stance
    (:func:`~runlab.biped.contact_aided.stance_velocity` on the controller's tables)."""
    if cfg[CFG.exact] != 0.0:
        return q, v
    qs, vs = sensing.seen(int(cfg[CFG.delay]), sense.st, sense.samples)
    return qs, stance_velocity(qs, vs, mode, tab)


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
        qs, vs = _controller_state(q, v, mode, cfg, sense, models.landing)
        tc = terms if cfg[CFG.same_terms] != 0.0 else all_terms(qs, vs, models.control)
        if task_law.replan_due(prog, t, vs, mode, tc[4]):
            info[0], info[1] = RETURN.need_control, which  # a re-plan is due
            return 1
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
    friction, weight = cfg[CFG.friction], cfg[CFG.weight]
    ground = cfg[CFG.ground:CFG.ground + 2 * GROUND_EDGES]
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
            if tick_due(t, t_end, mode, S, cfg, info):  # done, or a push first
                break
            T[n, 0] = t
            Q[n] = q
            V[n] = v
            rec.mode[n, 0] = mode
            if cfg[CFG.exact] == 0.0:
                sensing.sample(q, v, mode, sense)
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
                fe = kernel.feet(q, tab)
                depth = ground_height(fe[k, 0], ground) - fe[k, 1]
                if depth > RISER_DEPTH:  # it crossed an edge below the top: no ground there
                    info[0], info[1], info[2] = RETURN.failed, FAIL.riser, t
                    info[3], info[4] = k, depth
                    failed = True
                    break
                v[:] = impact(q, v, k, tab)[0]
                mode = k
                S[STATE.mode] = mode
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
        if pose_failed(q, fe, mode, ground, cfg, True, t, info):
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


#: How far under the top a located touchdown may be [m]: an event located to 1e-10 s puts
#: a landing foot within nanometres of the ground it lands on, and one that crossed a
#: step's edge below its top as deep as the step. A height map has no riser to push the
#: foot back, so that contact is a strike (``riser_strike``), not a stance.
RISER_DEPTH = 1e-4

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


class RigidLoop:
    """runlab's rigid plant as :func:`runlab.biped.loop.drive` runs it
    (:class:`~runlab.biped.loop.LoopPlant`): the compiled segment or its twin, on the plant's
    tables (or, in the Pinocchio twin, its model) and the controller's."""

    def __init__(self, robot, controller, opt, engine: str, law: bool) -> None:
        pinocchio = opt.dynamics == "pinocchio"
        self.segment = python_twins(pinocchio).segment if engine == "python" else _segment
        self.dynamics = BipedDynamics(robot, opt.dynamics, opt.ground)  # a runlab.hybrid.Plant
        tab = self.dynamics.tab  # what the loop's own (compiled or twin) calls of the plant read
        if law:  # the controller's own model: its terms, and its tables for the landing guard
            self.models = Models(tab, controller._model, controller._tab)
        else:
            self.models = Models(tab, tab, kernel.tables(robot.params))
        self.ground = self.dynamics.ground
        self.same_model = law and controller.robot.params == robot.params
        self.exact = opt.exact_sensing

    def begin(self, q, v) -> None:
        pass

    def push(self, q, v, impulse: float, mode: int) -> np.ndarray:
        return self.dynamics.push(q, v, impulse, mode)

    def apex_state(self, q, v) -> tuple[np.ndarray, np.ndarray]:
        return q.copy(), v.copy()  # the segment stopped at the located apex

    def observe(self, q, v, mode: int) -> tuple[np.ndarray, np.ndarray]:
        if self.exact:
            return q, v
        return q, stance_velocity(q, v, mode, self.models.landing)  # as _controller_state

    def close(self, res: BipedResult) -> None:
        pass


def simulate_plant(robot, controller, q0, v0, t_end, opt, stop: Callable | None,
                   progress: Callable | None) -> BipedResult:  # fmt: skip
    """The closed loop on runlab's plant, for :func:`runlab.biped.simulate.simulate`."""
    q, v = start_state(robot, q0, v0, t_end)
    engine, why, law = engine_of(controller, opt, robot)
    res = new_result(robot, t_end, opt.dt)
    res.engine, res.engine_reason = engine, why
    plant = RigidLoop(robot, controller, opt, engine, law)
    program = controller.current_program if law else _no_program
    return drive(robot, controller, q, v, t_end, opt, plant, res, law, program, stop, progress)


def _no_program():
    return _NO_PROGRAM


#: The program of a controller whose law runs in Python (the loop does not read it).
_NO_PROGRAM = task_law.program(np.zeros(PROG.size), np.zeros((SLOT.size, 6, 2)),
                               np.zeros((SLOT.size, 2)), (0, task_law.NO_SLIP, 0.0))

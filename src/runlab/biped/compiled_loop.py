"""The biped's closed loop on runlab's plant: one driver, compiled, with its Python twin.

One function, :func:`_segment`, runs the ticks between two things only Python can do: it
owns the tick (zero-order hold), the sensing (noise and delay, :mod:`runlab.biped.sensing`),
the control call, the RK4 steps, the event search, the records and the end-of-tick checks.
It returns to Python at a contact event or an apex (the controller's ``notify``), at a
push, at a decision of the controller's (the apex update of the foot placement), and, for
a controller whose law it cannot run, at every control call. :func:`simulate_plant` is the
Python side: the controller's decisions, failures, ``stop`` and ``progress``.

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
from typing import Any

import numpy as np

from runlab._jit import jit
from runlab.biped import kernel, sensing, task_law
from runlab.biped.coordinates import LEG_JOINTS, TH, Y
from runlab.biped.dynamics import (
    FLIGHT,
    _pin_com,
    _pin_com_velocity,
    _pin_feet,
    _python_twins,
    ground_height,
    impact,
    locate,
    push,
    rk4_from,
    solve,
)  # fmt: skip
from runlab.biped.equations import pin_all_terms as _pin_all_terms
from runlab.biped.kernel import all_terms
from runlab.biped.program import P_APEX_PENDING, P_KIND, P_PLAN_T0
from runlab.biped.result import BipedResult, checked_torque, finish, new_result, start_state
from runlab.biped.saturation import saturate
from runlab.biped.sensing import Sensing
from runlab.errors import StepFailure
from runlab.hybrid.failure import Failure
from runlab.units import deg

# Loop state S.
S_T = 0
S_TICK_END = 1
S_H_SUB = 2
S_MODE = 3
S_N = 4
S_NC = 5
S_ANCHOR = 6  # 2
S_HAS_ANCHOR = 8
S_DRIFT = 9
S_STOP = 10  # stop at the end of this tick
S_PUSH = 11  # a push is still to come
S_GIVEN = 12  # Python put the control call's torque in tau (and its reference in ref)
S_SIZE = 13

# Layout of the run's settings ``cfg``.
C_MAX_PITCH = 0
C_MIN_HIP = 1
C_LEG_MARGIN = 2
C_FRICTION = 3
C_WEIGHT = 4  # [N]
C_ACT = 5  # 4: the plant's actuators, ActuatorParams.as_array()
C_GROUND = 9  # 2: the ground step, SimOptions.ground
C_LAW = 11  # 1: the loop runs the controller's law; 0: Python's control at each call
C_SAME_TERMS = 12  # 1: the controller's model terms are the plant's (exact sensing, same model)
C_EXACT = 13  # 1: the controller sees the true state
C_DELAY = 14  # [ticks]
C_PUSH_TIME = 15  # [s]
C_SUBSTEPS = 16
C_DT = 17  # [s]
C_UPDATE_ON_EVENT = 18
C_SIZE = 19

# The stages of a tick, where _segment starts (Python resumes at AT_TICK, CONTROL_AT_TICK
# after a decision or a torque of its own, AFTER_UNLOAD, AFTER_EVENT or SUBSTEPS).
AT_TICK = 0  # a new tick
CONTROL_AT_TICK = 1  # the tick's state is recorded, its control call is next
UNLOAD_CHECK = 2  # the torque is known; in stance, the check that it keeps the foot loaded
AFTER_UNLOAD = 3  # Python handled the liftoff at the tick boundary; a flight control call
HOLD = 4  # the torque is held for the tick
AFTER_EVENT = 5  # Python handled a contact event inside the tick; the torque is recomputed
SUBSTEPS = 6  # the integration of the tick goes on
#: Where Python resumes after control point 1, 2 or 3.
RESUME = (CONTROL_AT_TICK, AFTER_UNLOAD, AFTER_EVENT)
# What it returned for.
DONE = 0
STOPPED = 1
FAILED = 2
NEED_CONTROL = 3  # info[1]: which control point (1, 2, 3): the controller decides first
EVENT = 4  # info[1]: 0 touchdown, 1 liftoff, 2 apex, 3 the liftoff at a tick boundary, 4 push
NEED_TORQUE = 5  # info[1]: which control point: Python's control call gives the torque
# Failures (info[1]) and their values (info[2:]).
F_TORQUE = 0
F_STATE = 1
F_STRIKE = 2
F_PITCH = 3
F_HIP = 4
F_FOOT = 5
F_LEG = 6
F_FRICTION = 7


@jit
def _record_call(P, kind, sa, ta, t_apex, t, mode, com, ref, rec, S):
    """Record a control call: time, mode, the plant's COM and the controller's COM
    reference ``ref`` (the law's base path when it is the one the mode asks for)."""
    CT, CM, CC, CR = rec[5], rec[6], rec[7], rec[8]
    nc = int(S[S_NC])
    CT[nc, 0] = t
    CM[nc, 0] = mode
    CC[nc, :2] = com
    if S[S_GIVEN] != 0.0 or (mode != FLIGHT) == (P[P_KIND] != 0):
        CR[nc, :2] = ref
    else:
        CR[nc, :2] = task_law.reference(P, kind, sa, ta, t_apex, t, mode)
    S[S_NC] = nc + 1


@jit
def _plant_com(terms, q, v, tab):
    """The plant's COM at ``(q, v)`` from its terms there (``all_terms``' COM is
    ``kernel.com``'s, the same sums; the Pinocchio twin reads ``PlanarBiped.com``)."""
    return terms[2]


def _pin_plant_com(terms, q, v, robot):
    return _pin_com(q, v, robot)


@jit
def _controller_state(q, v, cfg, st, samples):
    """What the controller sees now (:func:`runlab.biped.sensing.seen`)."""
    if cfg[C_EXACT] != 0.0:
        return q, v
    return sensing.seen(int(cfg[C_DELAY]), st, samples)


@jit
def _control_point(which, P, Qc, Qt, kind, sa, ta, t_apex, t, q, v, mode, tab, ctab, ltab,
                   terms, tau, ref, rec, S, info, cfg, st, samples):  # fmt: skip
    """A control call at the loop's control point ``which`` (1-3): 0 when the torque is in
    ``tau`` (clipped to the plant's actuators) and recorded; 1 when Python must act first
    (``info``: a decision, or a torque of its own); 2 on a failure."""
    if cfg[C_LAW] == 0.0:
        if S[S_GIVEN] == 0.0:
            info[0], info[1] = NEED_TORQUE, which
            return 1
        tq = tau.copy()
        base = ref
    else:
        if mode == FLIGHT and P[P_APEX_PENDING] != 0.0 and t >= P[P_PLAN_T0]:
            info[0], info[1] = NEED_CONTROL, which  # the apex update is due
            return 1
        qs, vs = _controller_state(q, v, cfg, st, samples)
        tc = terms if cfg[C_SAME_TERMS] != 0.0 else all_terms(qs, vs, ctab)
        tq, base = task_law.torque(P, Qc, Qt, kind, sa, ta, t_apex, t, qs, vs, mode, tc, ltab)
        if not math.isfinite(tq[0] + tq[1] + tq[2] + tq[3]):
            info[0], info[1], info[2] = FAILED, F_TORQUE, t
            for i in range(4):
                info[3 + i] = tq[i]
            return 2
    saturate(tq, v, cfg[C_ACT:C_ACT + 4])
    tau[:] = tq
    _record_call(P, kind, sa, ta, t_apex, t, mode, _plant_com(terms, q, v, tab), base, rec,
                 S)  # fmt: skip
    S[S_GIVEN] = 0.0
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
def _segment(P, Qc, Qt, kind, sa, ta, t_apex, tab, ctab, ltab, q, v, tau, ref, S, rec, info,
             at, t_end, cfg, sd, noise, st, samples):  # fmt: skip
    """Run the loop from the resume point ``at`` until Python must act; see the module.

    The model terms and the acceleration at the current state are kept while the state and
    the torque stand: the control call, the unloading check, the events and the first RK4
    stage at a tick's start share one evaluation, and the end of a stance step gives the
    next tick's (the same functions on the same inputs: the same numbers).
    """
    T, Q, V, TAU, F = rec[0], rec[1], rec[2], rec[3], rec[4]
    max_pitch, min_hip, leg_margin = cfg[C_MAX_PITCH], cfg[C_MIN_HIP], cfg[C_LEG_MARGIN]
    friction, weight = cfg[C_FRICTION], cfg[C_WEIGHT]
    ground = cfg[C_GROUND:C_GROUND + 2]
    dt, substeps = cfg[C_DT], cfg[C_SUBSTEPS]
    t = S[S_T]
    mode = int(S[S_MODE])
    n = int(S[S_N])
    terms = all_terms(q, v, tab)  # at (q, v)
    f_c = kernel.feet(q, tab)  # at q
    g_fl = _flight_events(f_c, q, v, tab, ground)  # flight events at (q, v)
    a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])  # at (q, v, tau)
    acc_ok = False
    while True:
        if at == AT_TICK:
            if not t < t_end - 1e-12:
                info[0] = DONE
                break
            if S[S_PUSH] != 0.0 and t >= cfg[C_PUSH_TIME] - 1e-12:
                S[S_T], S[S_MODE], S[S_N] = t, mode, n
                info[0], info[1], info[2], info[3] = EVENT, 4, t, mode
                return
            T[n, 0] = t
            Q[n] = q
            V[n] = v
            rec[9][n, 0] = mode
            if cfg[C_EXACT] == 0.0:
                sensing.sample_tick(q, v, sd, noise, st, samples)
            at = CONTROL_AT_TICK
        if at == CONTROL_AT_TICK or at == AFTER_UNLOAD:  # (after the unload: MODE[n] = FLIGHT)
            which = 1 if at == CONTROL_AT_TICK else 2
            got = _control_point(which, P, Qc, Qt, kind, sa, ta, t_apex, t, q, v, mode, tab,
                                 ctab, ltab, terms, tau, ref, rec, S, info, cfg, st,
                                 samples)  # fmt: skip
            if got != 0:
                S[S_T], S[S_MODE], S[S_N] = t, mode, n
                return
            acc_ok = False
            at = UNLOAD_CHECK if which == 1 else HOLD
        if at == UNLOAD_CHECK:
            if mode != FLIGHT:
                a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])
                acc_ok = True
                if lam_c[1] <= 0.0:
                    S[S_T], S[S_MODE], S[S_N] = t, mode, n
                    info[0], info[1], info[2], info[3] = EVENT, 3, t, mode
                    return
                F[n] = lam_c
            at = HOLD
        if at == HOLD:
            TAU[n] = tau
            n += 1
            t_tick_end = min(t + dt, t_end)
            S[S_TICK_END] = t_tick_end
            S[S_H_SUB] = (t_tick_end - t) / substeps
            at = SUBSTEPS
        elif at == AFTER_EVENT:
            if cfg[C_UPDATE_ON_EVENT] != 0.0:
                got = _control_point(3, P, Qc, Qt, kind, sa, ta, t_apex, t, q, v, mode, tab,
                                     ctab, ltab, terms, tau, ref, rec, S, info, cfg, st,
                                     samples)  # fmt: skip
                if got != 0:
                    S[S_T], S[S_MODE], S[S_N] = t, mode, n
                    return
                acc_ok = False
            at = SUBSTEPS
        # ------------------------------------------------ substeps of the tick
        t_tick_end = S[S_TICK_END]
        h_sub = S[S_H_SUB]
        failed = False
        while t < t_tick_end - 1e-13:
            h = min(h_sub, t_tick_end - t)
            if not acc_ok:
                a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])
                acc_ok = True
            g0 = g_fl if mode == FLIGHT else _stance_events(f_c, lam_c, mode, ground)
            q1, v1 = rk4_from(q, v, h, tau, mode, tab, a_c)
            if not math.isfinite(q1.sum() + v1.sum()):
                info[0], info[1], info[2] = FAILED, F_STATE, t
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
            S[S_T], S[S_N] = t, n
            if mode == FLIGHT and k < 2:  # touchdown of foot k
                v[:] = impact(q, v, k, tab)[0]
                mode = k
                S[S_MODE] = mode
                fe = kernel.feet(q, tab)
                S[S_ANCHOR], S[S_ANCHOR + 1], S[S_HAS_ANCHOR] = fe[k, 0], fe[k, 1], 1.0
                info[0], info[1], info[2], info[3] = EVENT, 0, t, k
                return
            if mode != FLIGHT and k == 0:  # liftoff
                info[0], info[1], info[2], info[3] = EVENT, 1, t, mode
                S[S_MODE], S[S_HAS_ANCHOR] = FLIGHT, 0.0
                return
            if mode == FLIGHT and k == 2:  # apex
                S[S_MODE] = mode
                info[0], info[1], info[2], info[3] = EVENT, 2, t, -1
                return
            info[0], info[1], info[2], info[3] = FAILED, F_STRIKE, t, 1 - mode
            failed = True
            break
        if failed:
            break
        # ------------------------------------------------ end of the tick
        fe = f_c
        if S[S_HAS_ANCHOR] != 0.0:
            dx = fe[mode, 0] - S[S_ANCHOR]
            dy = fe[mode, 1] - S[S_ANCHOR + 1]
            S[S_DRIFT] = max(S[S_DRIFT], math.sqrt(dx * dx + dy * dy))
        info[2] = t
        if abs(q[TH]) > max_pitch:
            info[0], info[1], info[3] = FAILED, F_PITCH, abs(q[TH])
            break
        if q[Y] < min_hip:
            info[0], info[1], info[3] = FAILED, F_HIP, q[Y]
            break
        bad_foot = False
        for leg in range(2):
            if leg != mode and fe[leg, 1] - ground_height(fe[leg, 0], ground) < -1e-6:
                bad_foot = True
        if bad_foot:
            info[0], info[1] = FAILED, F_FOOT
            break
        bad_leg = -1
        for leg in range(2):
            d = q[LEG_JOINTS[leg][0]] - q[LEG_JOINTS[leg][1]]
            if d < leg_margin or d > math.pi - leg_margin:
                bad_leg = leg
                info[4] = d
                break
        if bad_leg >= 0:
            info[0], info[1], info[3] = FAILED, F_LEG, bad_leg
            break
        if mode != FLIGHT:
            if not acc_ok:
                a_c, lam_c = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])
                acc_ok = True
            if lam_c[1] > 0.01 * weight and abs(lam_c[0]) > friction * lam_c[1]:
                info[0], info[1], info[3] = FAILED, F_FRICTION, abs(lam_c[0]) / lam_c[1]
                break
        if S[S_STOP] != 0.0:
            info[0] = STOPPED
            break
        at = AT_TICK
    S[S_T], S[S_MODE], S[S_N] = t, mode, n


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
                       rk4_from=dyn["rk4_from"],
                       locate=dyn["locate"], impact=dyn["impact"], push=dyn["push"],
                       kernel=types.SimpleNamespace(feet=_pin_feet,
                                                    com_velocity=_pin_com_velocity))  # fmt: skip
        for name in _LOOP_NAMES:
            py = globals()[name].py_func
            env[name] = types.FunctionType(py.__code__, env, name, py.__defaults__)
        env["push"] = env.get("push", push)
        _TWINS[pinocchio] = types.SimpleNamespace(segment=env["_segment"], push=env["push"])
    return _TWINS[pinocchio]


_EVENT_NAMES = ("touchdown", "liftoff", "apex", "liftoff")


def _failure_message(code: int, info: np.ndarray, opt) -> tuple[str, str]:
    if code == F_TORQUE:
        return "non_finite_state", f"controller returned torques {info[3:7]}"
    if code == F_STATE:
        return "non_finite_state", "the state became non-finite"
    if code == F_STRIKE:
        return "swing_strike", f"swing foot {int(info[3])} hit the ground in stance"
    if code == F_PITCH:
        return "pitch_limit", (f"|pitch| = {deg(info[3]):.1f} deg > "
                               f"{deg(opt.max_pitch):.0f} deg")  # fmt: skip
    if code == F_HIP:
        return "hip_too_low", f"hip height {info[3]:.3f} m < {opt.min_hip_height} m"
    if code == F_FOOT:
        return "foot_below_ground", "a free foot is below the ground"
    if code == F_LEG:
        d = info[4]
        return "leg_singular", (f"leg {int(info[3])} {'extended' if d < 1 else 'folded'} "
                                f"(a - b = {d:.3f} rad)")  # fmt: skip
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
    push_fn = loop.push if loop is not None else push
    res = new_result(robot, t_end, opt.dt)
    res.engine, res.engine_reason = engine, why
    T, Q, V, TAU, F, MODE = res.t, res.q, res.v, res.tau, res.force, res.mode
    n_max = T.shape[0]
    ncall = 2 * n_max + 16
    rec = (T.reshape(-1, 1), Q, V, TAU, F, np.zeros((ncall, 1)), np.zeros((ncall, 1)),
           np.zeros((ncall, 2)), np.zeros((ncall, 2)), np.zeros((n_max, 1)))  # fmt: skip
    tab = robot if pinocchio else kernel.tables(robot.params)
    if law:
        ctab = controller._model
        ltab = controller._tab
    else:
        ctab, ltab = tab, kernel.tables(robot.params)
    same_model = law and controller.robot.params == robot.params
    sensors = Sensing(opt, n_max)
    cfg = np.zeros(C_SIZE)
    cfg[C_MAX_PITCH], cfg[C_MIN_HIP], cfg[C_LEG_MARGIN] = (opt.max_pitch, opt.min_hip_height,
                                                           opt.leg_margin)  # fmt: skip
    cfg[C_FRICTION], cfg[C_WEIGHT] = opt.friction, robot.total_mass * robot.params.gravity
    cfg[C_ACT:C_ACT + 4] = opt.actuators.as_array()
    cfg[C_GROUND:C_GROUND + 2] = opt.ground
    cfg[C_LAW], cfg[C_SAME_TERMS] = law, same_model and sensors.exact
    cfg[C_EXACT], cfg[C_DELAY] = sensors.exact, opt.sensor_delay
    cfg[C_PUSH_TIME], cfg[C_SUBSTEPS], cfg[C_DT] = opt.push_time, opt.substeps, opt.dt
    cfg[C_UPDATE_ON_EVENT] = opt.update_on_event
    S = np.zeros(S_SIZE)
    S[S_MODE] = FLIGHT
    S[S_PUSH] = opt.push_impulse != 0.0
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
    at = AT_TICK
    while res.failure is None:
        P, Qc, Qt, kind, sa, ta, t_apex = (controller.current_program() if law else _NO_PROGRAM)
        sensors.reserve(n_max - int(S[S_N]) + 2)
        try:
            segment(P, Qc, Qt, kind, sa, ta, t_apex, tab, ctab, ltab, q, v, tau, ref, S, rec,
                    info, at, t_end, cfg, sensors.sd, sensors.noise, sensors.st,
                    sensors.samples)  # fmt: skip
        except np.linalg.LinAlgError:
            fail("task_singular", "the task-space matrix E1 S^T is singular", float(S[S_T]))
            break
        code = int(info[0])
        t = float(S[S_T])
        mode = int(S[S_MODE])
        n = int(S[S_N])
        if code in (DONE, STOPPED):
            break
        if code == FAILED:
            reason, message = _failure_message(int(info[1]), info, opt)
            fail(reason, message, float(info[2]))
            break
        if code == NEED_CONTROL:  # the controller decides in Python, the torque is compiled
            try:
                controller.decide(t, *seen(), mode)
            except StepFailure as err:
                fail(err.reason, str(err), t)
                break
            at = RESUME[int(info[1]) - 1]
            if stop is not None and stop(res):  # the apex update records a stride
                S[S_STOP] = 1.0
            continue
        if code == NEED_TORQUE:  # the controller's own control call, in Python
            qs, vs = seen()
            tq = checked_torque(controller, t, qs.copy(), vs.copy(), mode, fail)
            if tq is None:
                break
            tau[:] = tq
            ref[:] = reference(t, mode) if reference is not None else np.nan
            S[S_GIVEN] = 1.0
            at = RESUME[int(info[1]) - 1]
            if stop is not None and stop(res):
                S[S_STOP] = 1.0
            continue
        kind_ev, tt, leg = int(info[1]), float(info[2]), int(info[3])
        if kind_ev == 4:  # a push at this tick, before its state is recorded
            v[:] = push_fn(q, v, opt.push_impulse, mode, tab)
            record("push", (t, opt.push_impulse))
            S[S_PUSH] = 0.0
            at = AT_TICK
            continue
        if kind_ev == 2:
            res.apexes.append({"t": tt, "q": q.copy(), "v": v.copy(), "com": robot.com(q),
                               "vcom": robot.com_velocity(q, v)})  # fmt: skip
        name = _EVENT_NAMES[kind_ev]
        res.events.append((tt, name, leg))
        res.event_count[name] += 1
        try:
            controller.notify(name, tt, *sensors.measure(q, v), leg)
        except StepFailure as err:
            fail(err.reason, str(err), tt)
        if kind_ev == 3:  # the liftoff at a tick boundary
            S[S_MODE], S[S_HAS_ANCHOR] = FLIGHT, 0.0
            MODE[n] = FLIGHT
            rec[9][n, 0] = FLIGHT
            at = AFTER_UNLOAD
        else:  # a contact switch recomputes the torque (update_on_event), an apex does not
            at = AFTER_EVENT if kind_ev < 2 else SUBSTEPS
        if res.failure is not None:
            break
        if progress is not None:
            progress(tt)
        if stop is not None and stop(res):
            S[S_STOP] = 1.0
    n = int(S[S_N])
    MODE[:n] = rec[9][:n, 0].astype(int)
    res.max_constraint_drift = float(S[S_DRIFT])
    nc = int(S[S_NC])
    res.control_t = rec[5][:nc, 0].copy()
    res.control_mode = rec[6][:nc, 0].astype(int)
    res.control_com = rec[7][:nc].copy()
    res.control_ref = rec[8][:nc].copy()
    return finish(res, n, float(S[S_T]), q, v, int(S[S_MODE]), None, wall0)


#: The program of a controller whose law runs in Python (the loop does not read it).
_NO_PROGRAM = (np.zeros(30), np.zeros((7, 6, 2)), np.zeros((7, 2)), 0, task_law.NO_SLIP,
               task_law.NO_TSLIP, 0.0)  # fmt: skip

"""Hybrid simulation of the planar biped: flight, stance, impacts, zero-order-hold control.

Modes: flight (both feet free, Eq. 9) or stance on one foot (pinned, Eqs. 7-8). Each control
tick holds the torque constant (zero-order hold) over ``dt``, integrated with classical
Runge-Kutta 4 in ``substeps`` steps. Events are located inside a step by an Illinois
search on the step length of a single RK4 step (to 1e-10 s), all in
:mod:`runlab.biped.dynamics`:

- touchdown: a foot in flight reaches ``y = 0`` moving down; the plastic impact map
  (Eq. 10) resets the velocity and that foot becomes the stance foot;
- liftoff: the normal force of the stance foot crosses zero (unilateral contact);
- apex: the COM vertical velocity crosses zero in flight (recorded, nothing changes);
- swing strike: the swing foot reaches the ground during stance (a failure).

Failures stop the run with the reason, the time and the state (a
:class:`~runlab.hybrid.Failure`): ``pitch_limit`` (``|th| > 45 deg``), ``hip_too_low``,
``foot_below_ground``, ``leg_singular`` (``a - b`` near 0 or pi), ``non_finite_state``,
``friction_exceeded``, ``swing_strike`` and those of the controller.

The simulator records everything: the time series, the events, the COM and the COM
reference at every control call, and what the controller reports through ``record``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from runlab.biped.dynamics import EVENTS, FLIGHT, BipedDynamics
from runlab.biped.model import PlanarBiped
from runlab.biped.options import SimOptions
from runlab.biped.result import (
    BipedResult,
    ControlLog,
    Sensor,
    checked_torque,
    finish,
    new_result,
    pose_failure,
    start_state,
)
from runlab.biped.saturation import saturate
from runlab.errors import StepFailure
from runlab.hybrid.failure import Failure
from runlab.hybrid.protocols import Controller


def _compiled_engine(controller: Controller, opt: SimOptions, robot: PlanarBiped) -> bool:
    """Whether the compiled loop runs this simulation (:mod:`runlab.biped.compiled_loop`):
    ``engine="compiled"``, runlab's task-space controller, the compiled backend for both
    the plant and the controller's model, and a controller whose model is the plant's."""
    from runlab.biped.controller import SlipEmbeddingController

    # The compiled loop shares one evaluation of the model terms between the plant and the
    # controller, so a controller with its own (erroneous) model runs in Python.
    return (opt.engine == "compiled" and type(controller) is SlipEmbeddingController
            and opt.dynamics == "compiled" and controller.backend == "compiled"
            and controller.robot.params == robot.params and opt.exact_sensing
            and opt.push_impulse == 0.0)  # fmt: skip


def simulate(
    robot: PlanarBiped,
    controller: Controller,
    q0: np.ndarray,
    v0: np.ndarray,
    t_end: float,
    *,
    options: SimOptions | None = None,
    stop: Callable[[BipedResult], bool] | None = None,
    progress: Callable[[float], None] | None = None,
) -> BipedResult:
    """Simulate the biped in closed loop from a flight state.

    Parameters
    ----------
    robot
        The plant.
    controller
        A :class:`~runlab.hybrid.Controller`: ``start(t, q, v, record)``,
        ``control(t, q, v, mode) -> tau (4,)`` and ``notify(event, t, q, v, leg)`` (events
        ``"touchdown"``, ``"liftoff"``, ``"apex"``); optionally ``reference(t, mode)``, the
        COM position it tracks, which is recorded at every call.
    q0, v0
        Initial state (both feet above the ground) [m, rad], [m/s, rad/s].
    t_end
        Simulated duration [s].
    options
        Control rate, integration and failure limits.
    stop
        Called with the result so far after each tick; the run ends when it returns True.
    progress
        Called with the simulated time after each tick.

    Returns
    -------
    BipedResult
        Never raises on a fall: the failure, its time and state are in the result.
    """
    opt = options or SimOptions()
    if opt.plant == "mujoco":
        from runlab.biped.mujoco_plant import simulate_mujoco

        return simulate_mujoco(robot, controller, q0, v0, t_end, options=opt,
                               settings=opt.mujoco, stop=stop, progress=progress)  # fmt: skip
    q, v = start_state(robot, q0, v0, t_end)
    plant = BipedDynamics(robot, opt.dynamics, opt.ground)
    act = opt.actuators.as_array()
    res = new_result(robot, t_end, opt.dt)
    T, Q, V, TAU, F, MODE = res.t, res.q, res.v, res.tau, res.force, res.mode
    weight = robot.total_mass * robot.params.gravity
    mode, t, n = FLIGHT, 0.0, 0
    foot_anchor = None
    log = ControlLog(controller)
    wall0 = time.perf_counter()

    def fail(reason: str, message: str, tt: float) -> None:
        res.failure = Failure(reason, message, tt, np.concatenate([q, v]))

    def record(kind: str, value: Any) -> None:
        res.records[kind].append(value)

    def event(name: str, tt: float, leg: int) -> None:
        res.events.append((tt, name, leg))
        res.event_count[name] += 1
        try:
            controller.notify(name, tt, *sensor.measure(q, v), leg)
        except StepFailure as err:
            fail(err.reason, str(err), tt)

    # What the controller sees: the state, sampled at each tick with sensor noise, and
    # ``sensor_delay`` ticks old (events are seen with fresh noise at their time).
    sensor = Sensor(opt)

    def torque(tt: float):
        tq = checked_torque(controller, tt, *sensor.seen(q, v), mode, fail)
        if tq is None:
            return None
        if opt.actuators.enabled:
            tq = tq.copy()  # the controller's own array stays as it returned it
            saturate(tq, v, act)
        log.add(tt, mode, plant.com(q, v))
        return tq

    if _compiled_engine(controller, opt, robot):
        from runlab.biped.compiled_loop import simulate_compiled

        t, q, v, mode, n = simulate_compiled(robot, controller, q, v, t_end, opt, stop, progress,
                                             res, (T, Q, V, TAU, F, MODE), fail, record,
                                             event)  # fmt: skip
        return finish(res, n, t, q, v, mode, None, wall0)
    try:
        controller.start(t, q, v, record)
    except StepFailure as err:
        fail(err.reason, str(err), t)
    pushed = opt.push_impulse == 0.0
    while res.failure is None and t < t_end - 1e-12:
        if not pushed and t >= opt.push_time - 1e-12:
            v = plant.push(q, v, opt.push_impulse, mode)
            pushed = True
            record("push", (t, opt.push_impulse))
        T[n], Q[n], V[n], MODE[n] = t, q, v, mode
        sensor.tick(q, v)
        tau = torque(t)
        if tau is None:
            break
        if mode != FLIGHT:
            lam = plant.accel(q, v, tau, mode)[1]
            if lam[1] <= 0.0:
                # The new torque unloads the foot at once: liftoff at the tick boundary.
                event("liftoff", t, mode)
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
                event("touchdown", t, leg)
                switched = True
            elif key == "liftoff":
                event("liftoff", t, mode)
                mode = FLIGHT
                foot_anchor = None
                switched = True
            elif key == "apex":
                res.apexes.append(
                    {"t": t, "q": q.copy(), "v": v.copy(), "com": robot.com(q),
                     "vcom": robot.com_velocity(q, v)}
                )  # fmt: skip
                event("apex", t, -1)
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
        bad = pose_failure(q, opt, plant.gaps(q), mode)
        if bad is not None:
            fail(*bad, t)
        if res.failure is None and mode != FLIGHT:
            lam = plant.accel(q, v, tau, mode)[1]
            if lam[1] > 0.01 * weight and abs(lam[0]) > opt.friction * lam[1]:
                fail("friction_exceeded", f"|lambda_x|/lambda_y = {abs(lam[0]) / lam[1]:.2f} > "
                     f"mu = {opt.friction}", t)  # fmt: skip
        if progress is not None:
            progress(t)
        if stop is not None and stop(res):
            break
    return finish(res, n, t, q, v, mode, log, wall0)

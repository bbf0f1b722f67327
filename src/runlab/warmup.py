"""Compile every numba kernel once, so that later runs start in seconds.

numba compiles a kernel on its first call and caches it next to the sources; the first
biped run of a fresh install spends most of its time there (about 40 s on a 2-core
machine). :func:`warm` runs one tiny case of each compiled path: the SLIP map and
dead-beat, the TSLIP-VPPC map and dead-beat, the biped's compiled loop under both
controllers and the controller's own compiled law, a BID run, the BID controller called
from Python (a user's loop), and the world loop with swinging feet on steps, stones and a
user's own ground (the loop's code run as Python, its kernels called from there).
``make`` calls it (``runlab warmup``) right after installing, so ``make run`` and ``make
test`` share the cache.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np


def _slip() -> None:
    from runlab.slip import ApexState, SlipParams, deadbeat_step, simulate_step

    p = SlipParams.robot()
    cmd = deadbeat_step(p, ApexState(0.8, 2.0), ApexState(0.8, 2.0))
    simulate_step(p, ApexState(0.8, 2.0), cmd.damping, cmd.touchdown_angle).com_state(0.1)


def _tslip() -> None:
    from runlab.tslip import TslipApex, TslipParams, deadbeat_step, simulate_step

    p = TslipParams()
    sol = deadbeat_step(p, TslipApex(0.8, 2.0, 0.01, 0.0), TslipApex(0.8, 2.0, 0.0, 0.0))
    simulate_step(p, TslipApex(0.8, 2.0, 0.01, 0.0), sol).com_state_at(0.1)


def _biped() -> None:
    from runlab import biped
    from runlab.biped.tslip_vppc import tslip_vppc_controller
    from runlab.slip import ApexState

    robot = biped.PlanarBiped(biped.BipedParams())
    targets = [ApexState(0.8, 1.0)] * 2
    biped.run(robot, targets)
    biped.run(robot, targets, controller=tslip_vppc_controller(robot, targets))
    # The controller's own control() (a user's or MuJoCo's loop calls it from Python).
    ctrl = biped.default_controller(robot, targets)
    q, v = biped.initial_state(robot, targets[0])
    ctrl.start(0.0, q, v)
    ctrl.control(0.0, q, v, -1)


def _bid() -> None:
    from runlab.bid import BIDParams, simulate
    from runlab.bid.steering import constant

    simulate(BIDParams(), duration=0.6, joystick=constant(1.0))


def _bid_controller() -> None:
    from runlab.bid import BIDController, BIDParams

    p = BIDParams()
    ctrl = BIDController(p, dt=1e-3)
    ctrl.start(0.0, (0.0, 0.0, 1.2), (0.0, 0.0, 0.0))
    ctrl.control(0.0, (0.0, 0.0, 1.2), (0.0, 0.0, 0.0), ctrl.mode)
    s = np.array([0.0, 0.0, 1.2, 0.0, 0.0, -1.0])
    s[2] = ctrl.touchdown_height(s)
    ctrl.notify("touchdown", 0.2, s[:3], s[3:], ctrl.leg)
    ctrl.leg_force(0.0)
    ctrl.advance(0.201, 1e-3)


def _bid_world() -> None:
    from runlab.bid import BIDParams
    from runlab.bid.steering import constant
    from runlab.bid.terrain import Steps, course
    from runlab.bid.world import LegLimits, WorldOptions, simulate_world

    class _OwnGround:  # a user's ground: the loop's code as Python, its kernels called
        def height_at(self, x, y):
            return 0.05 if x >= 0.5 else 0.0

    p = BIDParams()
    for o in (WorldOptions(terrain=Steps((0.5,), (0.0, 0.05)), limits=LegLimits(),
                           observer_tau=0.2, observer_noise=0.01),
              WorldOptions(stones=course()),
              WorldOptions(terrain=_OwnGround(), limits=LegLimits(), stance_gains=(1.0, 1.0),
                           observer_tau=0.2, observer_noise=0.01)):  # fmt: skip
        simulate_world(p, 0.6, 1e-3, constant(1.0), vel0=(1.0, 0.0, 0.0), options=o)


STEPS: tuple[tuple[str, Callable[[], None]], ...] = (
    ("SLIP map and dead-beat", _slip),
    ("TSLIP-VPPC map and dead-beat", _tslip),
    ("biped compiled loop, both controllers", _biped),
    ("BID closed loop", _bid),
    ("BID controller from Python", _bid_controller),
    ("BID world loop (steps, stones, a user's ground)", _bid_world),
)


def warm(say: Callable[[str], None] | None = None) -> float:
    """Compile (or load from the cache) every kernel; returns the seconds it took."""
    t0 = time.perf_counter()
    for name, step in STEPS:
        t1 = time.perf_counter()
        step()
        if say is not None:
            say(f"  {name}: {time.perf_counter() - t1:.1f} s")
    return time.perf_counter() - t0

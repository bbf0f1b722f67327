"""examples/bid_user_loop.py: BID from a plain numpy loop through the public API matches
runlab.bid.simulate, and BIDController is a runlab.hybrid.protocols.Controller."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np

from runlab.bid import BIDController, BIDParams, simulate
from runlab.bid.steering import Piecewise
from runlab.hybrid.protocols import Controller

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "bid_user_loop.py"


def _example():
    spec = importlib.util.spec_from_file_location("bid_user_loop", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_user_loop_example_matches_simulate():
    ex = _example()
    p = BIDParams()
    joy = Piecewise((0.0, 1.0), ((1.0, 0.0, 0.0), (2.0, 0.2, 0.3)))
    own = ex.user_loop(p, 3.0, 1e-3, joy, (0.0, 0.1, 1.2), (0.5, 0.0, 0.0))
    run = simulate(p, 3.0, 1e-3, joy, pos0=(0.0, 0.1, 1.2), vel0=(0.5, 0.0, 0.0))
    assert not run.fell and run.stances["t_td"].size >= 6
    np.testing.assert_array_equal(own["t"], run.t)
    np.testing.assert_array_equal(own["mode"], np.where(run.phase == 1, run.leg, -1))
    np.testing.assert_allclose(own["state"], np.hstack([run.pos, run.vel]), rtol=0, atol=1e-9)
    np.testing.assert_allclose(own["t_td"], run.stances["t_td"][: own["t_td"].size], atol=1e-12)
    np.testing.assert_allclose(own["foot"], run.stances["foot"][: own["foot"].size // 3],
                               atol=1e-9)  # fmt: skip


def test_bid_controller_is_a_protocol_controller_with_the_bipeds_modes():
    ctrl = BIDController()
    assert isinstance(ctrl, Controller)
    records = []
    ctrl.start(0.0, np.array([0.0, 0.0, 1.3]), np.array([1.0, 0.0, 0.0]),
               lambda kind, value: records.append(kind))  # fmt: skip
    assert ctrl.mode == -1
    s = np.array([0.0, 0.0, 1.3, 1.0, 0.0, 0.0])
    ctrl.control(0.0, s[:3], s[3:], -1)
    # a touchdown without a guard evaluated just before plans from the state (no stale guard)
    td = s + np.array([0.2, 0.0, -0.3, 0.0, 0.0, -2.4])
    ctrl.notify("touchdown", 0.2, td[:3], td[3:], 0)
    assert ctrl.mode == 0 and records == ["foot"]
    ctrl.notify("liftoff", 0.3, td[:3], td[3:], 0)
    assert ctrl.mode == -1 and ctrl.leg == 1


def test_the_joystick_is_integrated_over_the_time_between_calls():
    ctrl = BIDController(joystick=lambda t: (1.0, 0.0, 0.0), dt=1e-3)
    s = np.array([0.0, 0.0, 1.3, 0.0, 0.0, 0.0])
    ctrl.start(0.0, s)
    for t in (0.0, 0.002, 0.0025):
        ctrl.control(t, s)
    assert ctrl.nominal[0] == 0.0025  # 1 m/s over 2.5 ms, not 2 ticks of dt

"""The compiled world loop (``runlab.bid.world_loop``) against the Python world loop it
replaces for swinging feet, contact, step terrain, stepping stones and leg limits: the same
numbers, bit for bit, on every record."""

from __future__ import annotations

import numpy as np
import pytest

from runlab.bid import BIDParams, world
from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.bid.terrain import SteppingStones, Steps, Stone, course, platform
from runlab.bid.world import LegLimits, WorldOptions, simulate_world

STEP = Steps((1.5,), (0.0, 0.1))
CASES = {
    "limits": WorldOptions(limits=LegLimits(1.12, 2200.0, 6.0)),
    "known steps": WorldOptions(terrain=Steps((1.0, 2.0), (0.0, 0.1, -0.05))),
    "unknown step": WorldOptions(terrain=STEP, known=False, swing_clearance=0.3),
    "stub": WorldOptions(terrain=Steps((1.5,), (0.0, 0.12)), known=False, swing_clearance=0.05),
    "all": WorldOptions(limits=LegLimits(max_swing_speed=4.0), stance_gains=(300.0, 30.0),
                        observer_tau=0.2, observer_noise=0.01, terrain=platform(1.0, 2.5, 0.08)),
}
#: Courses: crossed, a foot over the pit, a foot on the wrong stone, past the course's end.
STONES = {
    "course": course(),
    "pit": SteppingStones((Stone(0.0, 0.0, 0.0, 0.25), Stone(0.45, -0.06, 0.0, 0.06),
                           Stone(1.6, 0.06, 0.0, 0.06)), pit=-0.5),
    "wrong stone": SteppingStones((Stone(0.0, 0.0, 0.0, 0.25), Stone(0.40, -0.06, 0.0, 0.015),
                                   Stone(0.5, -0.06, 0.02, 0.1), Stone(1.0, 0.06, 0.0, 0.06))),
    "past the end": SteppingStones((Stone(0.0, 0.0, 0.0, 0.3), Stone(0.5, 0.0, 0.0, 0.5))),
}  # fmt: skip


def _run(o, python, speed=2.0, force=-50.0):
    push = WindowForce((0.0, force, 0.0), 0.8, 1.2)
    if python:  # no table: the Python world loop
        mp = pytest.MonkeyPatch()
        mp.setattr(world, "ground_table", lambda ground: None)
    try:
        return simulate_world(BIDParams(), 2.5, 1e-3, constant(speed), push,
                              vel0=(speed, 0.0, 0.0), options=o)  # fmt: skip
    finally:
        if python:
            mp.undo()


@pytest.mark.parametrize("name", list(CASES))
def test_compiled_world_loop_reproduces_the_python_loop(name):
    _same(_run(CASES[name], False), _run(CASES[name], True))


@pytest.mark.parametrize("name", list(STONES))
def test_compiled_world_loop_reproduces_the_python_loop_on_stones(name):
    o = WorldOptions(stones=STONES[name], observer_tau=0.2)
    a, b = _run(o, False, 1.15, -10.0), _run(o, True, 1.15, -10.0)
    assert a.failure is not None or a.touchdowns["t"].size > 3
    _same(a, b)


def _same(a, b):
    assert (a.engine, b.engine) == ("compiled", "python")
    assert "world_loop" in a.engine_reason and "no compiled table" in b.engine_reason
    for k in ("t", "pos", "vel", "phase", "leg", "feet", "foot_targets", "force_cmd",
              "force_leg", "cmp", "force_estimate"):  # fmt: skip
        assert np.array_equal(getattr(a, k), getattr(b, k)), k
    for d in ("stances", "touchdowns", "apexes"):
        da, db = getattr(a, d), getattr(b, d)
        assert da.keys() == db.keys()
        for k in da:
            assert np.array_equal(np.asarray(da[k]), np.asarray(db[k])), (d, k)
    assert a.events == b.events
    assert (a.failure is None) == (b.failure is None)
    if a.failure is not None:
        assert (a.failure.reason, a.failure.message, a.failure.time) == (
            b.failure.reason, b.failure.message, b.failure.time)  # fmt: skip
        assert np.array_equal(a.failure.state, b.failure.state)

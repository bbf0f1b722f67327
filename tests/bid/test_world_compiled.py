"""The compiled world loop (``runlab.bid.world_loop``) against the Python world loop it
replaces for swinging feet, contact, step terrain and leg limits: the same numbers, bit for
bit, on every record."""

from __future__ import annotations

import numpy as np
import pytest

from runlab.bid import BIDParams, world
from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.bid.terrain import Steps, platform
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


def _run(o, python):
    push = WindowForce((0.0, -50.0, 0.0), 0.8, 1.2)
    if python:  # no table: the Python world loop
        mp = pytest.MonkeyPatch()
        mp.setattr(world, "ground_table", lambda ground: None)
    try:
        return simulate_world(BIDParams(), 2.5, 1e-3, constant(2.0), push, vel0=(2.0, 0.0, 0.0),
                              options=o)  # fmt: skip
    finally:
        if python:
            mp.undo()


@pytest.mark.parametrize("name", list(CASES))
def test_compiled_world_loop_reproduces_the_python_loop(name):
    a, b = _run(CASES[name], False), _run(CASES[name], True)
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

"""The world loop (``runlab.bid.world_loop``) compiled over a ground table against its own
code run as Python on a user's ground (``ground_twin``): a ground class of the user's that
answers as ``Steps`` does gives the same numbers, bit for bit, on every record, for swinging
feet, contact, step terrain and leg limits; and on stepping stones the twin with the table's
own kernels gives the compiled loop's."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from runlab.bid import BIDParams, ground, world, world_loop
from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.bid.terrain import Flat, SteppingStones, Steps, Stone, course, platform
from runlab.bid.world import LegLimits, WorldOptions, simulate_world
from runlab.errors import InvalidParameter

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


class UserGround:
    """A user's ground: no compiled table, only the methods, here answering as ``inner``."""

    def __init__(self, inner):
        self.inner = inner

    def height_at(self, x, y):
        return self.inner.height_at(x, y)

    def heights_at(self, xs, ys):
        return self.inner.heights_at(xs, ys)

    def margin(self, x, y):
        return self.inner.margin(x, y)

    def project(self, x, y, height, inset=0.0):
        return self.inner.project(x, y, height, inset)


def _run(o, speed=2.0, force=-50.0):
    push = WindowForce((0.0, force, 0.0), 0.8, 1.2)
    return simulate_world(BIDParams(), 2.5, 1e-3, constant(speed), push,
                          vel0=(speed, 0.0, 0.0), options=o)  # fmt: skip


def _users(o):
    return dataclasses.replace(o, terrain=UserGround(o.terrain or Flat()))


@pytest.mark.parametrize("name", list(CASES))
def test_the_world_loop_on_a_users_ground_is_the_compiled_loop_run_as_python(name):
    o = CASES[name]
    _same(_run(o), _run(_users(o)))


@pytest.mark.parametrize("name", ["course", "pit"])
def test_the_world_loops_python_twin_on_stones_is_the_compiled_loop(name, monkeypatch):
    o = WorldOptions(stones=STONES[name], observer_tau=0.2)
    a = _run(o, 1.15, -10.0)
    # the loop and every kernel on its way to the ground as Python, on the stones' table
    kernels = (ground.ground_height, ground.ground_heights, ground.ground_margin,
               ground.ground_project, ground.stone_under)  # fmt: skip
    twin = world_loop.python_twin(world_loop.world_loop, {k: k.py_func for k in kernels})
    monkeypatch.setattr(world, "world_loop", twin)
    b = _run(o, 1.15, -10.0)
    assert a.failure is not None or a.touchdowns["t"].size > 3
    _same(a, b, python=False)  # the twin ran where the loop is looked up: labelled compiled


@pytest.mark.parametrize("name", list(STONES))
def test_the_compiled_world_loop_crosses_or_fails_on_stones(name):
    o = WorldOptions(stones=STONES[name], observer_tau=0.2)
    a = _run(o, 1.15, -10.0)
    assert a.engine == "compiled"
    assert a.failure is not None or a.touchdowns["t"].size > 3


def _same(a, b, python=True):
    assert a.engine == "compiled" and "world_loop" in a.engine_reason
    if python:
        assert b.engine == "python" and "no compiled table" in b.engine_reason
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


class OnlyHeight:
    """The least a user's ground needs: ``height_at``."""

    def __init__(self, z):
        self.z = z

    def height_at(self, x, y):
        return self.z


def test_a_ground_with_only_height_at_runs_as_the_flat_floor_does():
    o = WorldOptions(terrain=Flat(0.0), known=False, swing_clearance=0.15)
    a, b = _run(o), _run(dataclasses.replace(o, terrain=OnlyHeight(0.0)))
    _same(a, b)
    assert a.failure is None and a.stances["t_td"].size > 5


@pytest.mark.parametrize("bad", [3.0, "steps", object()])
def test_a_terrain_without_height_at_is_refused_by_name(bad):
    with pytest.raises(InvalidParameter, match=r"WorldOptions\.terrain"):
        WorldOptions(terrain=bad)

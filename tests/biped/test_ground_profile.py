"""A ground of many steps (SimOptions.ground_profile): the height function against a brute
force, the plant's touchdowns on every level, the engines' agreement, MuJoCo's terrain."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab import biped
from runlab.biped import BipedParams, PlanarBiped, SimOptions
from runlab.biped.dynamics import FLAT, GROUND_EDGES, ground_array, ground_height
from runlab.errors import InvalidParameter
from runlab.slip.params import ApexState

ROBOT = PlanarBiped(BipedParams())
TARGETS = [ApexState(0.8, 2.0)] * 16


def _brute(x: float, pairs) -> float:
    """The level of the last edge at or before ``x`` (0 before the first), by a scan."""
    level = 0.0
    for edge, h in pairs:
        if x >= edge:
            level = h
    return level


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-0.3, 0.3)), min_size=0, max_size=12,
                unique_by=lambda p: p[0]),
       st.floats(-6, 6))  # fmt: skip
def test_ground_height_is_the_last_edges_level(pairs, x):
    pairs = sorted(pairs)
    g = ground_array(pairs) if pairs else ground_array(FLAT.reshape(1, 2))
    assert g.size == 2 * GROUND_EDGES
    assert ground_height(x, g) == _brute(x, pairs)
    assert ground_height.py_func(x, g) == _brute(x, pairs)  # the uncompiled twin


def test_one_edge_is_the_ground_step_and_the_padding_is_flat():
    for x in (-1.0, 0.999, 1.0, 7.0):
        one, padded = np.array([1.0, 0.05]), ground_array([(1.0, 0.05)])
        assert ground_height(x, one) == ground_height(x, padded) == (0.05 if x >= 1.0 else 0.0)
    assert np.array_equal(SimOptions(ground_profile=((1.0, 0.05),)).ground, [1.0, 0.05])
    assert SimOptions(ground_step_x=2.0, ground_step_height=0.04).ground_edges == ((2.0, 0.04),)
    assert SimOptions().ground_edges == ()
    with pytest.raises(ValueError, match="at most"):
        ground_array([(float(i), 0.0) for i in range(GROUND_EDGES + 1)])


@pytest.mark.parametrize("profile", [
    ((1.0, 0.05), (1.0, 0.0)),  # not increasing
    ((2.0, 0.05), (1.0, 0.0)),
    ((1.0, 0.31),),  # too high
    ((1.0, float("nan")),),
    ((float("inf"), 0.0),),
    ((1.0,),),
    [(1.0, 0.05)],  # a list, not a tuple
    tuple((float(i), 0.0) for i in range(GROUND_EDGES + 1)),
    ((True, 0.0),),
])  # fmt: skip
def test_a_bad_profile_is_refused_by_name(profile):
    with pytest.raises(InvalidParameter, match="ground_profile"):
        SimOptions(ground_profile=profile)


def test_a_profile_and_a_ground_step_are_refused_together():
    with pytest.raises(InvalidParameter, match="ground_profile"):
        SimOptions(ground_profile=((1.0, 0.05),), ground_step_height=0.02)


def _edges() -> tuple[tuple[float, float], ...]:
    """Edges at the flat run's 3rd, 6th and 9th apexes: up 3 cm, up 3 cm more, down 5 cm."""
    xs = [float(a["com"][0]) for a in biped.run(ROBOT, TARGETS[:10]).apexes()]
    return ((xs[3], 0.03), (xs[6], 0.06), (xs[9], 0.01))


def test_every_touchdown_lands_on_its_level_and_both_engines_agree():
    edges = _edges()
    runs = [biped.run(ROBOT, TARGETS, options=SimOptions(engine=e, ground_profile=edges))
            for e in ("python", "compiled")]  # fmt: skip
    a, b = (r.sim for r in runs)
    assert not runs[1].fell
    for name in ("t", "q", "v", "tau"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    levels = set()
    for t, name, leg in a.events:
        if name == "touchdown":
            foot = ROBOT.foot_position(a.q[np.searchsorted(a.t, t)], leg)
            level = _brute(foot[0], edges)
            assert foot[1] == pytest.approx(level, abs=1e-6)
            levels.add(level)
    assert levels == {0.0, 0.03, 0.06, 0.01}  # a foot landed on each level
    # The controller learns each level at its touchdown: the last apexes are 0.8 m above 1 cm.
    assert [x["com"][1] for x in runs[1].apexes()[-3:]] == pytest.approx([0.81] * 3, abs=3e-3)


def test_mujoco_builds_the_same_terrain():
    mujoco = pytest.importorskip("mujoco")
    from runlab.biped.mjcf import MujocoParams, mjcf_xml

    s = MujocoParams()
    edges = ((1.0, 0.04), (2.5, -0.03), (4.0, 0.02))
    m = mujoco.MjModel.from_xml_string(mjcf_xml(BipedParams(), s, ground_profile=edges))
    floor = m.geom("floor").pos[2] + s.foot_radius
    assert floor == pytest.approx(-0.03)  # the plane lies at the lowest level
    tops = []
    for i in range(3):  # the levels above it: 0 before 1 m, 4 cm, 2 cm
        g = m.geom(f"step{i}")
        tops.append((g.pos[0] - g.size[0], g.pos[0] + g.size[0], g.pos[2] + g.size[2]
                     + s.foot_radius))  # fmt: skip
    assert tops[0][1:] == pytest.approx((1.0, 0.0))
    assert tops[1] == pytest.approx((1.0, 2.5, 0.04))
    assert tops[2][0] == pytest.approx(4.0) and tops[2][2] == pytest.approx(0.02)


def test_a_step_down_lowers_the_ground_in_mujoco():
    """The robot runs down a 5 cm step in MuJoCo: after it the controller's apexes sit 0.8 m
    above the lower level (before, MuJoCo's floor plane hid every step down)."""
    pytest.importorskip("mujoco")
    x = float(biped.run(ROBOT, TARGETS[:4]).apexes()[3]["com"][0])
    r = biped.run(ROBOT, [ApexState(0.8, 2.0)] * 8,
                  options=SimOptions(plant="mujoco", ground_step_x=x, ground_step_height=-0.05))
    assert not r.fell
    assert [a["com"][1] for a in r.apexes()[-2:]] == pytest.approx([0.75] * 2, abs=5e-3)

"""The world loop's feet (runlab.bid.world_swing): a foot gets to its foothold by swinging,
clears the ground the controller knows and meets the ground it does not know."""

from __future__ import annotations

import numpy as np
import pytest

from runlab.bid import BIDParams
from runlab.bid.steering import constant
from runlab.bid.swing import min_jerk, min_jerk_path, swing_reference
from runlab.bid.terrain import Steps
from runlab.bid.world import CONTACT_TOL, WorldOptions, simulate_world

P = BIDParams()


def _depth(run, upto=None) -> float:
    """Deepest a foot is under the real ground over the ticks ``[:upto]`` [m]."""
    f = run.feet[:upto].reshape(-1, 3)
    return float((run.terrain.heights_at(f[:, 0], f[:, 1]) - f[:, 2]).max())


def test_min_jerk_from_rest_is_the_papers_smoothstep_and_continues_itself():
    for s in np.linspace(0.0, 0.4, 17):
        x = swing_reference(0.2, 0.0, 1.0, 0.9, 0.0, 1.4, 1.0 + s, 0.0)[0]
        assert min_jerk(0.2, 0.0, 0.0, 0.9, 0.4, s)[0] == pytest.approx(x, abs=1e-15)
    mid = min_jerk(0.2, 0.0, 0.0, 0.9, 0.4, 0.15)  # re-planned from a point on itself
    for s in (0.0, 0.1, 0.25):
        assert min_jerk(*mid, 0.9, 0.25, s)[0] == pytest.approx(
            min_jerk(0.2, 0.0, 0.0, 0.9, 0.4, 0.15 + s)[0], abs=1e-12)
    q = np.array([[0.2, -0.1, 0.0], [0.5, 0.0, 0.3], [0.0, 1.0, 0.0]])
    path = min_jerk_path(q, np.array([0.9, 0.2, 0.1]), 0.4, np.array([0.0, 0.2, 0.5]))
    np.testing.assert_allclose(path[:, 0], q)  # starts at the state it re-plans from
    np.testing.assert_allclose(path[0, 2], (0.9, 0.2, 0.1))  # at rest at the target after T
    np.testing.assert_allclose(path[1:, 2], 0.0, atol=1e-12)


@pytest.mark.parametrize("known", [True, False])
def test_no_swing_foot_is_ever_under_the_ground_over_steps(known):
    ter = Steps((2.0, 4.5), (0.0, 0.1, -0.05))
    r = simulate_world(P, 7.0, joystick=constant(1.0), vel0=(1.0, 0.0, 0.0),
                       options=WorldOptions(terrain=ter, known=known, swing_clearance=0.3))
    assert not r.fell, r.failure
    assert _depth(r) <= CONTACT_TOL
    assert set(r.stances["floor"]) == {0.0, 0.1, -0.05}
    if not known:  # met by contact: early on the step up, late on the step down
        assert r.events["early"] >= 1 and r.events["late"] >= 1


@pytest.mark.parametrize("x0", [1.6, 1.75, 2.0])
def test_an_unforeseen_obstacle_in_the_swing_path_is_hit_not_passed_through(x0):
    """A 15 cm block, 30 cm long: unforeseen, a foot at the paper's 0.1 m swing height runs
    into it and the run fails there; the same block on a known map is cleared."""
    block = Steps((x0, x0 + 0.3), (0.0, 0.15, 0.0))
    kw = dict(joystick=constant(1.0), vel0=(1.0, 0.0, 0.0))
    blind = simulate_world(P, 4.0, options=WorldOptions(terrain=block, known=False), **kw)
    assert blind.fell and blind.failure.reason == "swing_foot_stubbed"
    assert "under the ground" in blind.failure.message or "face" in blind.failure.message
    assert abs(blind.failure.state[0] - x0) < 1.0  # where the block is
    assert _depth(blind, -1) <= CONTACT_TOL  # never under the ground before it
    seen = simulate_world(P, 4.0, options=WorldOptions(terrain=block), **kw)
    assert not seen.fell and _depth(seen) <= CONTACT_TOL


def test_the_platform_jump_clears_the_platform_and_plain_bid_stubs_it():
    from runlab.experiments.englsberger import platform_jump as pj

    s = pj.run(pj.FAST).summary
    assert not s["fell"] and s["max_foot_depth_m"] <= CONTACT_TOL
    assert s["plain_bid"]["fell"] and s["plain_bid"]["failure_reason"] == "swing_foot_stubbed"


def test_a_moved_target_is_reached_by_swinging():
    """On a known map with edges the targets move in flight and are held on their floors;
    the feet move at a few m/s, never jump (touchdown ticks included)."""
    ter = Steps((1.1, 2.0), (0.0, 0.2, 0.0))  # a target drifts onto the platform's edge
    r = simulate_world(P, 3.5, joystick=constant(1.0), vel0=(1.0, 0.0, 0.0),
                       options=WorldOptions(terrain=ter))  # fmt: skip
    assert not r.fell and r.events["foothold_held"] > 0
    assert all(ter.margin(f[0], f[1]) >= 0.02 - 1e-9 for f in r.stances["foot"])
    speed = np.linalg.norm(np.diff(r.feet, axis=0), axis=2).max() / r.dt
    assert speed < 10.0
    n = r.stances["foot"].shape[0]
    np.testing.assert_array_equal(r.stances["foot"], r.touchdowns["foot"][:n])

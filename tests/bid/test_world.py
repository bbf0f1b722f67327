"""BID beyond the paper (runlab.bid.world, runlab.bid.terrain): the second closed loop against
the first, the per-step plan against an independent evaluation, and each extension."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.bid import BIDParams, simulate
from runlab.bid.flight import touchdown_height
from runlab.bid.planner import (
    PV,
    Accel,
    Command,
    CoMState,
    Floors,
    Targets,
    gait,
    preview_general,
)
from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.bid.terrain import Flat, SteppingStones, Steps, Stone, course, platform
from runlab.bid.world import WorldOptions, simulate_world
from runlab.errors import InvalidParameter

P = BIDParams()


@pytest.mark.parametrize("joy, duration", [(None, 3.0), (constant(2.0), 4.0)])
def test_world_loop_reproduces_simulate_on_flat_ground(joy, duration):
    a = simulate(P, duration=duration, joystick=joy)
    b = simulate_world(P, duration, joystick=joy)
    assert a.pos.shape == b.pos.shape and WorldOptions().paper_feet
    np.testing.assert_allclose(b.pos, a.pos, rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.vel, a.vel, rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.feet, a.feet, rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.force_leg, a.force_leg, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.stances["t_td"], a.stances["t_td"], rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.touchdowns["foot"], a.stances["foot"][: len(b.touchdowns["t"])],
                               rtol=0, atol=1e-13)


def _poly(c, t, d=0):
    return np.polynomial.polynomial.polyval(t, np.polynomial.polynomial.polyder(c, d))


@settings(max_examples=40, derandomize=True, deadline=None)
@given(z=st.floats(1.1, 1.4), vz=st.floats(-1.0, 1.0), vx=st.floats(-2.0, 2.0),
       vy=st.floats(-0.5, 0.5), zf=st.tuples(*[st.floats(-0.2, 0.2)] * 3),
       acc=st.tuples(st.floats(-2.0, 2.0), st.floats(-2.0, 2.0), st.floats(-1.0, 1.0)),
       tgt=st.tuples(st.floats(0.0, 1.5), st.floats(-0.3, 0.3)))  # fmt: skip
def test_per_step_floors_and_a_known_force_stay_dead_beat(z, vz, vx, vy, zf, acc, tgt):
    """The preview's stance 1, evaluated independently (numpy polynomials, ballistic flights
    under gravity plus the known acceleration), lands the next apex and touchdown on their
    targets over each step's floor, and the leg force vanishes at touchdown and take-off."""
    zf1, zf2, zf3 = zf
    ax, ay, az = acc
    pv = np.zeros(PV.size)
    status = preview_general(CoMState(0.0, 0.0, 0.0, zf1 + z, vx, vy, vz, False),
                             Command(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0), gait(P),
                             Floors(zf1, zf2, zf3), Accel(ax, ay, az),
                             Targets(True, tgt[0], tgt[1], tgt[0] + 0.5, -tgt[1]), pv)
    assert status == 0
    ge = P.g - az
    # TD1: the flight from the state under the known acceleration, Eq. (7) on floor zf1
    dt1 = pv[PV.dt_td1]
    z_td = zf1 + touchdown_height(zf1 + z, vz, zf1, P.dz_TD, P.d_apex_TD_min, ge)
    assert zf1 + z + vz * dt1 - 0.5 * ge * dt1**2 == pytest.approx(z_td, abs=1e-9)
    x1 = pv[PV.x_td1 : PV.x_td1 + 3]
    assert x1[0] == pytest.approx(vx * dt1 + 0.5 * ax * dt1**2, abs=1e-12)
    pz, px, py = pv[PV.pz1 : PV.pz1 + 5], pv[PV.px1 : PV.px1 + 6], pv[PV.py1 : PV.py1 + 6]
    T = P.T_s
    # leg force m (acc_plan - a) + m g e_z vanishes at touchdown and take-off
    for ts in (0.0, T):
        assert _poly(px, ts, 2) - ax == pytest.approx(0.0, abs=1e-9)
        assert _poly(py, ts, 2) - ay == pytest.approx(0.0, abs=1e-9)
        assert _poly(pz, ts, 2) + ge == pytest.approx(0.0, abs=1e-9)
    # take-off, then the ballistic flight: apex over the higher floor, landing on target
    zto, vzto = _poly(pz, T), _poly(pz, T, 1)
    assert vzto > 0.0
    apex = zto + vzto**2 / (2 * ge)
    assert apex == pytest.approx(max(zf1, zf2) + P.dz_apex, abs=1e-9)
    tf = pv[PV.tf1]
    z2 = zto + vzto * tf - 0.5 * ge * tf**2
    assert z2 == pytest.approx(zf2 + min(P.dz_TD, apex - zf2 - P.d_apex_TD_min), abs=1e-9)
    for c, a, target in ((px, ax, tgt[0]), (py, ay, tgt[1])):
        x2 = _poly(c, T) + _poly(c, T, 1) * tf + 0.5 * a * tf**2
        assert x2 == pytest.approx(target, abs=1e-9)
    assert np.all(np.isfinite(pv[PV.foot1 : PV.foot1 + 2]))
    assert pv[PV.target2] == tgt[0]


def test_unforeseen_steps_no_fall_and_periodic_again_within_the_reported_strides():
    from runlab.experiments.englsberger import terrain_unknown as tu
    from runlab.experiments.englsberger.world_common import PERIODIC, floor_frame_touchdowns

    cfg = tu.Config(edges=(2.0, 6.0), levels=(0.0, 0.1, 0.0), duration=10.0)
    r = tu.run(cfg)
    s = r.summary
    assert not s["fell"]
    assert s["height_changes_m"] == pytest.approx([0.1, -0.1])
    assert s["early_touchdowns"] >= 1 and s["late_touchdowns"] >= 1
    run = r.run[0]
    rel = floor_frame_touchdowns(run)
    floors = run.stances["floor"]
    firsts = [i for i in range(1, floors.size) if abs(floors[i] - floors[i - 1]) > 1e-9]
    ends = [*firsts[1:], floors.size]
    for first, end, rec in zip(firsts, ends, s["recovery_strides"], strict=True):
        assert rec is not None and rec <= 8
        for i in range(first + rec, end):  # periodic from the reported stride on
            assert np.linalg.norm(rel[i, :3] - rel[i - 2, :3]) < PERIODIC[0]
            assert np.linalg.norm(rel[i, 3:] - rel[i - 2, 3:]) < PERIODIC[1]
        # and not before it (the count is the first such stride)
        i = first + rec - 1
        if rec > 0:
            assert (np.linalg.norm(rel[i, :3] - rel[i - 2, :3]) >= PERIODIC[0]
                    or np.linalg.norm(rel[i, 3:] - rel[i - 2, 3:]) >= PERIODIC[1])  # fmt: skip


def test_stance_feedback_is_off_by_default_and_tracks_the_spline_when_on():
    push = WindowForce((0.0, 0.0, -50.0), 0.5, 3.0)
    kw = dict(joystick=constant(1.0), vel0=(1.0, 0.0, 0.0), external_force=push)
    plain = simulate_world(P, 3.0, **kw)
    zero = simulate_world(P, 3.0, options=WorldOptions(stance_gains=(0.0, 0.0)), **kw)
    fb = simulate_world(P, 3.0, options=WorldOptions(stance_gains=(400.0, 40.0)), **kw)
    np.testing.assert_array_equal(zero.pos, plain.pos)

    def tracking(r):  # largest distance of the CoM from its stance spline at the ticks
        worst = 0.0
        for k in range(r.stances["t_td"].size):
            sel = (r.t > r.stances["t_td"][k]) & (r.t < r.stances["t_to"][k])
            ts = r.t[sel] - r.stances["t_td"][k]
            pl = r.stances["plan"][k]
            plan = np.stack([_poly(pl[5:11], ts), _poly(pl[11:17], ts), _poly(pl[0:5], ts)], 1)
            worst = max(worst, float(np.abs(plan - r.pos[sel]).max(initial=0.0)))
        return worst

    assert tracking(fb) < 0.5 * tracking(plain)


@pytest.mark.parametrize("height", [0.1, 0.3])
def test_platform_jump_lands_and_jumps_off_on_its_apex_targets(height):
    from runlab.experiments.englsberger import platform_jump as pj

    s = pj.run(pj.Config(height=height, length=1.5, duration=6.0)).summary
    assert not s["fell"] and s["landed"] and s["jumped_off"]
    assert s["stances_on_platform"] >= 2
    assert s["apex_error_m"] < 1e-3


def test_terrain_models():
    s = Steps((1.0, 2.0), (0.0, 0.2, -0.1))
    assert [s.height_at(x, 0.0) for x in (0.5, 1.0, 1.5, 2.5)] == [0.0, 0.2, 0.2, -0.1]
    assert s.margin(1.2, 0.0) == pytest.approx(0.2)
    assert s.project(0.9, 0.3, 0.2, 0.05) == (pytest.approx(1.05), 0.3)
    assert platform(1.0, 2.0, 0.3).height_at(1.5, 0.0) == pytest.approx(0.3)
    stone = Stone(1.0, 0.0, 0.1, 0.05)
    assert stone.contains(1.04, -0.05) and not stone.contains(1.06, 0.0)
    assert stone.margin(1.02, 0.0) == pytest.approx(0.03)
    crs = SteppingStones((stone,))
    assert crs.height_at(1.0, 0.0) == 0.1 and crs.height_at(0.0, 0.0) == crs.pit
    assert course(4).stone(10) == course(4).stones[-1]
    assert Flat(0.2).height_at(5.0, 5.0) == 0.2 and math.isinf(Flat().margin(0.0, 0.0))
    with pytest.raises(InvalidParameter, match="edges"):
        Steps((2.0, 1.0), (0.0, 0.0, 0.0))
    with pytest.raises(InvalidParameter, match="heights"):
        Steps((1.0,), (0.0,))
    with pytest.raises(InvalidParameter, match="known"):
        WorldOptions(stones=crs, known=False)
    with pytest.raises(InvalidParameter, match="pos0"):
        simulate_world(P, 0.1, pos0=(0.0, 0.0, -0.5))


# The summary keys of every scenario are checked where each runs at its fast setting
# (tests/experiments/test_englsberger.py); here one of them goes through the CLI.
@pytest.mark.parametrize("name, keys", [
    ("terrain-unknown", ["height_changes_m", "recovery_strides", "max_foot_depth_m",
                         "swing_clearance_m"]),
])  # fmt: skip
def test_cli_scenarios_give_the_documented_keys(name, keys, tmp_path, capsys):
    from runlab.cli import main

    rc = main(["bid", "run", "--scenario", name, "--fast", "--json", "--out", str(tmp_path)])
    s = json.loads(capsys.readouterr().out)
    assert rc == (1 if s["fell"] else 0)
    for k in ("fell", "failure_reason", *keys):
        assert k in s, k
    assert list(tmp_path.glob("bid_*.png"))


@pytest.mark.slow
def test_full_scenarios_meet_their_claims():
    """The full settings of the five scenarios (the README's table)."""
    from runlab.experiments.englsberger import (
    limits,
    platform_jump,
    push_observer,
    stepping_stones,
    terrain_unknown,
)

    s = stepping_stones.run().summary
    assert s["crossed"] and s["check_problems"] == [] and s["touchdowns"] == 16
    table = s["crossings"]
    assert table["courses"] == {"12": 10, "10": 10, "8": 10}
    assert table["crossed"]["12"] >= table["crossed"]["8"]
    assert all(r["crossed"] == (r["check_problems"] == []) for r in table["runs"])
    s = terrain_unknown.run().summary
    assert not s["fell"] and len(s["recovery_strides"]) == 4
    assert all(r is not None and r <= 8 for r in s["recovery_strides"])
    assert s["max_foot_depth_m"] <= 1e-6 and s["known_map"]["max_foot_depth_m"] <= 1e-6
    s = platform_jump.run().summary
    assert s["landed"] and s["jumped_off"] and s["apex_error_m"] < 1e-3
    assert s["max_foot_depth_m"] <= 1e-6
    s = push_observer.run().summary
    assert s["steady_offset_m"] < 0.01 < s["steady_offset_no_observer_m"]
    assert s["steady_offset_noisy_observer_m"] < s["steady_offset_no_observer_m"]
    s = limits.run().summary
    assert s["caps_acting_in_surviving_runs"] == ["force", "length", "swing"]
    assert "run 1 m/s" in s["survived_with_limits"]

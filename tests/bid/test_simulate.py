"""Closed loop: dead-beat from perturbed flight states, joystick targets, Eq. (29), failures."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.bid import BIDParams, simulate
from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.hybrid.failure import Failure

finite = dict(allow_nan=False, allow_infinity=False)


def first_stance_outcome(run):
    """Apex height after the first stance, and (TD2 CoM, its planned target)."""
    st_ = run.stances
    t_to = st_["t_to"][0]
    ap = run.apexes["pos"][run.apexes["t"] > t_to]
    return ap[0, 2], st_["td_state"][1, :2], st_["target2"][0]


@settings(derandomize=True, deadline=None, max_examples=25)
@given(
    z=st.floats(0.95, 1.6, **finite), zd=st.floats(-1.0, 2.0, **finite),
    vx=st.floats(-3.0, 3.0, **finite), vy=st.floats(-2.0, 2.0, **finite),
    x=st.floats(-0.3, 0.3, **finite), y=st.floats(-0.3, 0.3, **finite),
    leg=st.sampled_from([0, 1]),
)  # fmt: skip
def test_dead_beat_from_perturbed_flight_state(z, zd, vx, vy, x, y, leg):
    p = BIDParams(projection=False)
    run = simulate(p, duration=1.6, joystick=constant(1.0, 0.2, 0.1), pos0=(x, y, z),
                   vel0=(vx, vy, zd), first_leg=leg)  # fmt: skip
    assert not run.fell
    apex, td2, target2 = first_stance_outcome(run)
    assert apex == pytest.approx(p.dz_apex, abs=1e-9)
    np.testing.assert_allclose(td2, target2, atol=1e-9)


@settings(derandomize=True, deadline=None, max_examples=10)
@given(zd=st.floats(-1.0, 1.0, **finite), vx=st.floats(-2.0, 2.0, **finite),
       vy=st.floats(-1.0, 1.0, **finite))  # fmt: skip
def test_dead_beat_with_projection_is_close(zd, vx, vy):
    """With Eq. (29) the force differs from the plan by the CMP spread: mm-level errors."""
    p = BIDParams()
    run = simulate(p, duration=1.6, joystick=constant(1.0), pos0=(0, 0, 1.2),
                   vel0=(vx, vy, zd))  # fmt: skip
    apex, td2, target2 = first_stance_outcome(run)
    assert apex == pytest.approx(p.dz_apex, abs=5e-3)
    np.testing.assert_allclose(td2, target2, atol=2e-2)


@pytest.mark.parametrize("projection,tol", [(False, 1e-9), (True, 2e-3)])
def test_touchdowns_equal_joystick_targets(projection, tol):
    p = BIDParams(projection=projection)
    v = np.array([1.5, 0.3])
    yaw = 0.2
    run = simulate(p, duration=4.0, joystick=constant(*v, yaw))
    st_ = run.stances
    assert not run.fell and st_["t_td"].size >= 8
    for k in range(1, st_["t_td"].size):
        t = st_["t_td"][k]
        side = 1.0 if st_["leg"][k] == 0 else -1.0
        h = yaw * t
        want = v * t + side * p.dx_com_TD * np.array([-np.sin(h), np.cos(h)])
        np.testing.assert_allclose(st_["td_state"][k, :2], want, atol=tol)
        assert st_["td_state"][k, 2] == pytest.approx(p.dz_TD, abs=1e-9)


def test_force_parallel_to_leg_with_projection():
    run = simulate(BIDParams(), duration=3.0, joystick=constant(2.0, 0.0, 0.3),
                   external_force=WindowForce((0.0, -50.0, 0.0), 1.0, 2.0))  # fmt: skip
    stance = run.phase == 1
    assert stance.sum() > 1000
    idx = np.nonzero(stance)[0]
    leg = run.leg[idx]
    foot = run.feet[idx, leg]
    lvec = foot - run.pos[idx]
    f = run.force_leg[idx]
    cross = np.linalg.norm(np.cross(lvec, f), axis=1)
    scale = np.linalg.norm(lvec, axis=1) * np.maximum(np.linalg.norm(f, axis=1), 1e-300)
    assert np.all(cross <= 1e-12 * scale)
    assert np.all(np.einsum("ij,ij->i", lvec, f) <= 0.0)  # pushes only
    # CMP of the applied force is the foot
    big = np.linalg.norm(f, axis=1) > 1.0
    np.testing.assert_allclose(run.cmp[idx][big], foot[big, :2], atol=1e-9)


def test_without_projection_force_is_the_plan():
    run = simulate(BIDParams(projection=False), duration=1.0, joystick=constant(2.0))
    np.testing.assert_array_equal(run.force_leg, run.force_cmd)


def test_failure_stops_with_reason_time_and_state_no_nan():
    run = simulate(BIDParams(), duration=4.0, external_force=(0.0, 0.0, -3000.0))
    assert run.fell
    assert run.failure.reason in {"com_below_floor", "touchdown_below_floor",
                                  "infeasible_vertical_plan"}  # fmt: skip
    assert 0 < run.failure.time < 4.0
    assert np.all(np.isfinite(run.failure.state))
    for a in (run.pos, run.vel, run.force_leg, run.force_cmd, run.cmp, run.feet):
        assert np.all(np.isfinite(a))
    assert isinstance(run.failure, Failure) and "floor" in run.failure.message
    s = run.summary()
    assert s["fell"] and s["failure_reason"] == run.failure.reason
    assert s["failure_time_s"] == run.failure.time == run.sim_time_s
    assert s["failure_state"] == [float(v) for v in run.failure.state]


def test_summary_keys_and_no_failure():
    run = simulate(BIDParams(), duration=0.5)
    assert run.failure is None and not run.fell
    s = run.summary()
    assert set(s) == {"fell", "failure_reason", "failure_time_s", "failure_state", "sim_time_s",
                      "wall_time_s", "control_steps", "stances"}  # fmt: skip
    assert (s["fell"], s["failure_reason"], s["failure_time_s"], s["failure_state"]) == (
        False, None, None, None)  # fmt: skip
    assert s["control_steps"] == 500 and s["sim_time_s"] == pytest.approx(0.5)


def test_a_failed_first_re_plan_records_nothing():
    """Too low for any touchdown above the floor (Eq. 7): the controller fails at tick 0."""
    run = simulate(BIDParams(), duration=1.0, pos0=(0.0, 0.0, 0.04))
    assert run.fell and run.failure.reason == "touchdown_below_floor"
    assert run.failure.time == 0.0 and run.t.size == 0
    np.testing.assert_array_equal(run.failure.state, [0.0, 0.0, 0.04, 0.0, 0.0, 0.0])


def test_hops_in_place_periodically():
    run = simulate(BIDParams(), duration=3.0)
    ap = run.apexes["pos"]
    np.testing.assert_allclose(ap[1:, 2], 1.1, atol=2e-3)
    assert np.abs(run.pos[:, 0]).max() < 1e-9

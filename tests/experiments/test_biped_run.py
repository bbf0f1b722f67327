"""The biped issue's acceptance runs (issue 3, "Done when"), on the paper's robot.

Trunk control ON, ``m_l = 0.5 kg``, 0.8 m apex: 50 strides at 0-4 m/s with no fall, apex
pitch under 0.5 deg from stride 15 on, apex height within 1 cm and speed within 0.05 m/s of
the targets; the Fig. 5 transient without a fall; trunk control OFF: COM tracking under
5 mm while the pitch drifts. Each 50-stride run takes about 3 s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.biped import BipedParams, ControllerParams
from runlab.experiments.secer_cinar.biped_run import BipedRunConfig, run


def check_running(s: dict, steps: int) -> None:
    assert not s["fell"], s["failure_message"]
    assert s["steps_completed"] == steps
    assert s["apex_height_error_max_m"] < 0.01
    assert s["apex_speed_error_max_m_per_s"] < 0.05
    assert s["com_tracking_rms_m"] < 5e-3
    assert s["max_friction_ratio"] < 1.0
    assert s["max_constraint_drift_m"] < 1e-6


def check_events(result) -> None:
    """One touchdown, one liftoff and one apex per stride, in that order; no re-contacts."""
    body = [k for _, k, _ in result.sim.events if k in ("touchdown", "liftoff")]
    assert body == ["touchdown", "liftoff"] * (len(body) // 2)
    legs = [leg for _, k, leg in result.sim.events if k == "touchdown"]
    assert legs == [i % 2 for i in range(len(legs))]  # the legs alternate
    assert len(result.run.strides) == body.count("liftoff") + 1  # one decision per apex


def _run(speed: float, steps: int = 50, link_mass: float = 0.5, trunk_control: bool = True):
    return run(BipedRunConfig(speed=speed, apex_height=0.8, steps=steps,
                              robot=BipedParams(link_mass=link_mass),
                              controller=ControllerParams(trunk_control=trunk_control)))


@pytest.mark.parametrize("speed", [0.0, 1.0, 2.0, 3.0, 4.0])
def test_running_with_trunk_control_50_strides(speed):
    r = _run(speed)
    s = r.summary
    check_running(s, 50)
    check_events(r)
    assert s["apex_pitch_max_deg_from_step_15"] < 0.5


def test_fig5_transient_runs_50_strides():
    r = run(BipedRunConfig(schedule="transient", steps=50))
    s = r.summary
    check_running(s, 50)
    check_events(r)
    # Every stride meets its own target, not just the last one.
    np.testing.assert_allclose(s["apex_height"][1:], s["target_height"], atol=0.01)
    np.testing.assert_allclose(s["apex_speed"][1:], s["target_speed"], atol=0.05)


def test_trunk_control_off_tracks_the_slip_while_the_pitch_drifts():
    r = _run(2.0, steps=60, trunk_control=False)
    s = r.summary
    assert s["com_tracking_rms_m"] < 5e-3
    n30 = s["steps_before_pitch_30deg"]
    assert n30 is not None and 10 < n30 < 60
    # Until the pitch grows large, the apex targets are met: tracking ignores the trunk.
    h = np.array(s["apex_height"][1 : n30 + 1])
    v = np.array(s["apex_speed"][1 : n30 + 1])
    assert np.max(np.abs(h - 0.8)) < 0.01 and np.max(np.abs(v - 2.0)) < 0.05
    pitch = np.abs(s["apex_pitch_deg"][1 : n30 + 1])
    assert np.all(np.diff(pitch) > 0)  # monotone drift
    assert pitch[-1] <= 30.0 < math.degrees(np.max(np.abs(r.sim.q[:, 2])))


def test_normal_force_is_kept_positive_while_loading():
    """``min_load``: in the first half of each stance the foot carries >= 2% of the weight."""
    r = _run(3.0, steps=6)
    res, ctrl = r.sim, r.config.controller
    weight = r.robot.total_mass * r.robot.params.gravity
    events = [(t, k) for t, k, _ in res.events if k in ("touchdown", "liftoff")]
    checked = 0
    for (t_td, k1), (t_lo, k2) in zip(events[::2], events[1::2], strict=False):
        assert (k1, k2) == ("touchdown", "liftoff")
        first_half = (res.t > t_td) & (res.t < 0.5 * (t_td + t_lo)) & (res.mode >= 0)
        assert np.all(res.force[first_half, 1] >= ctrl.min_load * weight * (1 - 1e-6))
        checked += int(first_half.sum())
    assert checked > 100


def test_heavy_legs_at_4_m_s_and_the_commanded_friction_cone():
    """Fig. 4's heaviest legs (m_l = 2.5 kg) at its top speed: no fall, the legs keep away
    from full extension, and the commanded ground force stays in the controller's cone."""
    r = _run(4.0, steps=10, link_mass=2.5)
    s = r.summary
    check_running(s, 10)
    check_events(r)
    res = r.sim
    stance = res.mode >= 0
    mu_c = r.config.controller.command_friction
    assert np.all(np.abs(res.force[stance, 0]) <= mu_c * res.force[stance, 1] + 1e-6)
    legs = [np.linalg.norm(r.robot.foot_position(q, leg) - q[:2]) for q in res.q[::5]
            for leg in (0, 1)]  # fmt: skip
    assert max(legs) < 0.9  # 1.0 m is full extension


def test_swing_foot_stays_within_reach_at_4_m_s():
    r = _run(4.0, steps=6)
    res, robot = r.sim, r.robot
    flight = res.mode < 0
    reach = r.config.controller.swing_reach
    off = [abs(robot.com(q)[0] - robot.foot_position(q, leg)[0]) for q in res.q[flight][::3]
           for leg in (0, 1)]  # fmt: skip
    assert max(off) < reach + 0.05  # the tracking error on top of the path is small


@pytest.mark.parametrize("release", [0.0, 0.05])
def test_the_unloading_ends_with_a_pull_below_release_load(release):
    """``release_load``: past mid-stance a commanded normal force below ``release_load``
    weights is replaced by a pull, so the foot unloads at once. On the exact model the
    ground force is ``m (c'' + g)`` of the commanded COM acceleration, so no stance tick
    carries less (release 0: the last ticks of a stance follow the template's force to
    nearly zero)."""
    r = run(BipedRunConfig(speed=3.0, apex_height=0.8, steps=6,
                           controller=ControllerParams(release_load=release)))
    res = r.sim
    weight = r.robot.total_mass * r.robot.params.gravity
    stance = res.mode >= 0
    smallest = np.min(res.force[stance, 1]) / weight
    if release > 0:
        assert smallest >= release * (1 - 1e-6)
    else:
        assert smallest < 0.05


def _landing_speeds(r, below: float) -> list[float]:
    """Per touchdown after the first: the landing foot's largest ground speed [m/s] while
    it is less than ``below`` [m] above the flat ground, before it lands."""
    res, robot = r.sim, r.robot
    out = []
    for t_td, name, leg in res.events:
        if name != "touchdown" or t_td < 0.3:  # the start's first flight is not a swing
            continue
        i1 = int(np.searchsorted(res.t, t_td)) - 1
        i0 = i1
        while i0 > 0 and res.mode[i0] < 0 and robot.foot_position(res.q[i0], leg)[1] < below:
            i0 -= 1
        x = [robot.foot_position(res.q[i], leg)[0] for i in range(i0, i1 + 1)]
        out.append(float(np.max(np.abs(np.diff(x) / np.diff(res.t[i0:i1 + 1])))))
    return out


@pytest.mark.parametrize("speed", [2.0, 4.0])
def test_a_settled_swing_foot_descends_vertically_onto_its_foothold(speed, monkeypatch):
    """``settle_height`` (here the hardware scenario's 7 cm under its 0.2 m clearance): the
    landing foot ends its forward motion that high above the ground, so over its last 5 cm
    (2 cm of tracking lag below 7 cm) it hardly moves forward; without it the foot lands
    moving forward (0.8 m/s at 2 m/s, 4 m/s at 4 m/s). The settled path keeps the landing
    leg from full extension: at 4 m/s, where the last 7 cm of descent take long, a path
    settled regardless of the leg straightens it."""
    from runlab.biped import controller as ctl

    def go(h):
        return run(BipedRunConfig(speed=speed, apex_height=0.8, steps=8,
                                  controller=ControllerParams(settle_height=h,
                                                              clearance=0.2)))  # fmt: skip

    settled, free = go(0.07), go(0.0)
    for r in (settled, free):
        check_running(r.summary, 8)
    assert max(_landing_speeds(settled, 0.05)) < 0.3
    assert min(_landing_speeds(free, 0.05)) > 0.7
    legs = [np.linalg.norm(settled.robot.foot_position(q, leg) - q[:2])
            for q in settled.sim.q[settled.sim.mode < 0][::3] for leg in (0, 1)]  # fmt: skip
    assert max(legs) < ctl.SETTLE_EXTENSION * 1.0 + 0.02  # 1.0 m: full extension
    if speed == 4.0:
        monkeypatch.setattr(ctl, "SETTLE_EXTENSION", math.inf)
        assert go(0.07).summary["failure_reason"] == "leg_singular"


def _lifted_foot_speeds(r, window: float = 0.04) -> list[float]:
    """Per liftoff: the lifted foot's slowest ground speed in x [m/s] over ``window`` [s]."""
    res, robot = r.sim, r.robot
    out = []
    for t_lo, name, leg in res.events:
        i = np.flatnonzero((res.t > t_lo) & (res.t < t_lo + window) & (res.mode < 0))
        if name == "liftoff" and i.size > 2:
            x = [robot.foot_position(res.q[j], leg)[0] for j in i]
            out.append(float(np.min(np.diff(x) / np.diff(res.t[i]))))
    return out


def test_a_settled_swing_path_never_swings_the_lifted_foot_backward(monkeypatch):
    """On the short flights of the gait designed for ATRIAS's torques, the x motion ended
    7 cm up leaves the landing foot half the flight: its path speeds up, and the mirrored
    lifted foot would move backward at 1 m/s right after liftoff, into a step it just
    left. The settle is held back until the lifted foot's ground speed stays >= 0."""
    from runlab.biped import controller as ctl

    def go():
        return run(BipedRunConfig(speed=2.0, steps=10, gait="atrias",
                                  controller=ControllerParams(settle_height=0.07,
                                                              clearance=0.2)))  # fmt: skip

    r = go()
    check_running(r.summary, 10)
    assert min(_lifted_foot_speeds(r)) > -0.05
    monkeypatch.setattr(ctl, "SETTLE_LIFTED_SPEED", -math.inf)
    assert min(_lifted_foot_speeds(go())) < -0.5

"""The hardware scenario (issue 23): its ground, its limits, its CLI; and the contact-aided
velocity that lets a controller act on a sample a tick old at a touchdown."""

from __future__ import annotations

import dataclasses
import itertools
import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab import biped
from runlab.biped import BipedParams, ControllerParams, PlanarBiped, SimOptions, kernel
from runlab.biped.contact_aided import stance_velocity
from runlab.biped.gait import gait_controller, run_gait, start_apex, start_legs
from runlab.biped.initial import initial_state
from runlab.cli import main
from runlab.errors import InvalidParameter
from runlab.experiments.secer_cinar import robustness as rb
from runlab.slip.params import ApexState

ROBOT = PlanarBiped(BipedParams())
TAB = kernel.tables(ROBOT.params)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.floats(0.55, 0.85), st.lists(st.floats(-3, 3), min_size=7, max_size=7),
       st.sampled_from([0, 1]))  # fmt: skip
def test_the_contact_aided_velocity_stops_the_stance_foot(leg_length, v, leg):
    q, _ = initial_state(ROBOT, ApexState(1.3, 0.0), leg_length)
    q[3:] += np.array([0.1, -0.05, -0.1, 0.05])  # a posture off the symmetric one
    v = np.array(v)
    w = stance_velocity(q, v, leg, TAB)
    assert np.array_equal(stance_velocity(q, v, -1, TAB), v)  # flight: untouched
    # The stance foot's velocity, by central differences of the Pinocchio model's foot.
    h = 1e-6
    foot = (ROBOT.foot_position(q + h * w, leg) - ROBOT.foot_position(q - h * w, leg)) / (2 * h)
    assert np.abs(foot).max() < 1e-6 * (1 + np.abs(v).max())
    assert stance_velocity(q, w, leg, TAB) == pytest.approx(w, abs=1e-9)  # a projection
    # A plastic impact never adds kinetic energy.
    M = ROBOT.terms(q, v).M
    assert w @ M @ w <= v @ M @ v + 1e-9


def _designed_run(options: SimOptions, strides: int, controller: str = "momentum"):
    gait = run_gait("atrias", ROBOT.params, 2.0, 0.8)
    targets = [ApexState(gait.apex_height, 2.0)] * strides
    ctrl = gait_controller(ROBOT, targets, gait, controller, ControllerParams())
    return biped.run(ROBOT, targets, controller=ctrl, options=options,
                     start=start_apex(gait, targets[0]), leg_length=start_legs(ROBOT, gait))


@pytest.mark.parametrize("controller", rb.CONTROLLERS)
def test_one_tick_of_delay_runs_the_designed_gait(controller):
    """A sample a tick old at a touchdown is the landing foot's pre-impact motion; acted on
    raw, it pulled the foot sideways at its first loaded tick (friction exceeded at the
    third stride, every seed). Contact-aided, the designed gait runs on."""
    r = _designed_run(SimOptions(sensor_delay=1), 8, controller)
    assert not r.fell, r.failure
    same = _designed_run(SimOptions(sensor_delay=1, engine="python"), 3, controller)
    short = _designed_run(SimOptions(sensor_delay=1), 3, controller)
    assert np.array_equal(same.sim.tau, short.sim.tau)  # both engines, the same law


def test_the_hardware_ground_is_seeded_steps_every_few_strides():
    cfg = dataclasses.replace(rb.HARDWARE, steps=40)
    apexes = [x for _, x in rb._nominal_apexes(cfg.controller, cfg.speed, cfg.apex_height,
                                                cfg.steps, cfg.robot, cfg.plant, cfg.gait,
                                                cfg.clearance, cfg.settle_height)]  # fmt: skip
    for seed in range(5):
        edges = rb.hardware_ground(cfg, seed)
        assert edges == rb.hardware_ground(cfg, seed)  # seeded
        assert edges != rb.hardware_ground(cfg, seed + 1)
        ks = [apexes.index(x) for x, _ in edges]  # every edge at a nominal apex
        assert rb.HARDWARE_FIRST[0] <= ks[0] <= rb.HARDWARE_FIRST[1]
        assert all(rb.HARDWARE_GAPS[0] <= b - a <= rb.HARDWARE_GAPS[1]
                   for a, b in itertools.pairwise(ks))  # fmt: skip
        levels = [0.0] + [h for _, h in edges]
        assert all(abs(abs(b - a) - 0.05) < 1e-12 for a, b in itertools.pairwise(levels))
        assert max(abs(h) for h in levels) <= 0.3 + 1e-12
        SimOptions(ground_profile=edges)  # a valid ground


@pytest.mark.parametrize("plant", ["runlab", "mujoco"])
def test_the_hardware_scenario_never_exceeds_the_limits(plant):
    """The applied torque stays within ATRIAS's 600 N m clamp (and its motor line, checked
    by the plant's actuators), with the sensor model's estimate reported."""
    from runlab.biped.actuators import ActuatorParams

    if plant == "mujoco":
        pytest.importorskip("mujoco")
    cfg = dataclasses.replace(rb.HARDWARE, steps=6, seeds=1, plant=plant)
    x = rb.run_one(cfg, 0)
    assert x["peak_torque_Nm"] <= ActuatorParams().peak_torque + 1e-9
    assert x["peak_torque_Nm"] > 100.0  # it ran and carried the robot
    assert x["estimation_error"]["com_velocity_m_per_s"]["rms"] > 0.0
    assert x["ground_edges"] and x["ground_edges"][0][1] in (0.05, -0.05)


def test_the_report_judges_the_hardware_scenarios_swing():
    from runlab.reproduce import studies_hardware as sh

    assert sh.JUDGED == rb.HARDWARE.clearance
    assert sh._robust_config(sh.CASES[-1], "momentum", sh.JUDGED, False).settle_height == (
        rb.HARDWARE.settle_height)
    assert sh._robust_config(sh.CASES[-1], "momentum", 0.08, False).settle_height is None


def test_the_hardware_scenario_is_the_designed_gait_on_the_sensors():
    for name, value in (("gait", "paper"), ("sensors", "none")):
        with pytest.raises(InvalidParameter, match=name):
            dataclasses.replace(rb.HARDWARE, **{name: value})
    with pytest.raises(InvalidParameter, match="magnitude"):
        dataclasses.replace(rb.HARDWARE, magnitude=0.4)


def test_the_hardware_cli_takes_the_scenarios_defaults(tmp_path, capsys):
    rc = main(["biped", "robustness", "--disturbance", "hardware", "--seeds", "1", "--steps",
               "10", "--out", str(tmp_path), "--json"])  # fmt: skip
    assert rc == 0
    s = json.loads(capsys.readouterr().out)
    assert (s["disturbance"], s["gait"], s["sensors"], s["magnitude"], s["steps"],
            s["clearance_m"], s["settle_height_m"]) == (
        "hardware", "atrias", "mti1", 0.05, 10, 0.25, 0.07)
    assert s["runs"][0]["ground_edges"]
    rc = main(["biped", "robustness", "--disturbance", "hardware", "--gait", "paper",
               "--seeds", "1", "--out", str(tmp_path)])  # fmt: skip
    assert rc != 0
    assert "gait" in capsys.readouterr().err


def test_a_controller_on_the_estimate_lands_within_its_margin():
    """The estimated foot's height above the believed ground carries the estimate's errors:
    with the exact-state guard (no margin) seed 2 at the data sheet bounces off at a
    touchdown (``no_apex``); with the sensor model's 3 mm margin it runs on."""
    from runlab.biped.sensors import MTI1, SensorModel, controller_params

    params = ControllerParams(clearance=0.1)
    assert controller_params(params, SensorModel()) is params  # off: unchanged
    assert controller_params(params, MTI1).landing_margin == MTI1.landing_margin == 0.003
    assert controller_params(params, MTI1).clearance == 0.1
    cfg = rb.RobustnessConfig(disturbance="sensors", magnitude=1.0, steps=50)
    assert not rb.run_one(cfg, 2)["fell"]
    none = dataclasses.replace(MTI1, landing_margin=0.0)
    r = rb._run(cfg, cfg.robot, SimOptions(sensors=none, sensor_seed=2), 2)
    assert r.fell and r.failure.reason == "no_apex"

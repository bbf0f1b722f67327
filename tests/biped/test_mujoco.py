"""The MuJoCo plant: its model against runlab's, the coordinate map, and closed-loop runs."""

from __future__ import annotations

import math
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.biped import BipedParams, PlanarBiped, SimOptions
from runlab.biped.dynamics import FLIGHT, BipedDynamics
from runlab.biped.mjcf import MujocoParams, mjcf_xml
from runlab.biped.mujoco_plant import MujocoBiped
from runlab.biped.run import initial_state, run
from runlab.errors import InvalidParameter
from runlab.slip.params import ApexState

ROBOTS = (BipedParams(), BipedParams(link_mass=2.0, trunk_com_offset=0.3, link_length=0.4))


@st.composite
def flight_states(draw):
    """A random configuration with both legs in their working range and a random velocity."""
    f = st.floats(-1.0, 1.0)
    q = np.array([draw(f), 1.0 + 0.2 * draw(f), 0.5 * draw(f)] + [0.0] * 4)
    for ia, ib in ((3, 4), (5, 6)):
        mid, half = -math.pi / 2 + 0.6 * draw(f), 0.3 + 0.5 * (draw(f) + 1.0)
        q[ia], q[ib] = mid + half, mid - half
    v = np.array([3.0 * draw(f) for _ in range(7)])
    return q, v


@pytest.fixture(scope="module", params=range(len(ROBOTS)))
def pair(request):
    p = ROBOTS[request.param]
    return PlanarBiped(p), MujocoBiped(p)


@settings(max_examples=40, derandomize=True, deadline=None)
@given(state=flight_states())
def test_mass_matrix_and_bias_forces_equal_runlabs(pair, state):
    robot, mj = pair
    q, v = state
    M = mj.mass_matrix(q)
    scale = np.abs(robot.mass_matrix(q)).max()
    assert np.abs(M - robot.mass_matrix(q)).max() <= 1e-8 * scale
    h = mj.bias_forces(q, v)
    assert np.abs(h - robot.bias_forces(q, v)).max() <= 1e-8 * max(1.0, np.abs(h).max())


@settings(max_examples=30, derandomize=True, deadline=None)
@given(state=flight_states())
def test_coordinate_map_round_trips_and_closes_the_loop(pair, state):
    robot, mj = pair
    q, v = state
    qpos, qvel = mj.to_mujoco(q, v)
    q2, v2 = mj.from_mujoco(qpos, qvel)
    np.testing.assert_array_equal(q2, q)
    np.testing.assert_array_equal(v2, v)
    np.testing.assert_array_equal(mj.to_mujoco(q2, v2)[0], qpos)
    mj.set_state(q, v)
    # Both lower links end at runlab's foot, and MuJoCo's COM is runlab's.
    assert mj.loop_error() < 1e-12
    for leg in (0, 1):
        np.testing.assert_allclose(mj.feet()[leg], robot.foot_position(q, leg), atol=1e-12)
    np.testing.assert_allclose(mj.data.subtree_com[1][[0, 2]], robot.com(q), atol=1e-12)


@settings(max_examples=20, derandomize=True, deadline=None)
@given(state=flight_states(), tau=st.lists(st.floats(-300, 300), min_size=4, max_size=4))
def test_flight_accelerations_match_with_the_soft_loop_closure(pair, state, tau):
    """MuJoCo's constrained flight dynamics under the hip motors equal runlab's closed-loop
    ones to the closure's softness (``1 - d`` = 1e-4 of the constraint force)."""
    robot, mj = pair
    q, v = state
    tau = np.array(tau)
    mj.set_state(q, v)
    mj.data.ctrl[:] = tau
    mujoco.mj_forward(mj.model, mj.data)
    a_mj = mj.from_mujoco(mj.data.qacc, mj.data.qacc)[1]
    a_r = BipedDynamics(robot).accel(q, v, tau, FLIGHT)[0]
    assert np.abs(a_mj - a_r).max() <= 2e-4 * max(np.abs(a_r).max(), 1.0)


def test_a_push_changes_the_momentum_by_its_impulse():
    robot = PlanarBiped()
    mj = MujocoBiped()
    q, v = initial_state(robot, ApexState(1.2, 1.0))
    mj.set_state(q, v)
    p0 = robot.total_mass * robot.com_velocity(*mj.state())[0]
    n = round(1e-3 / mj.settings.timestep)
    mj.step(np.zeros(4), n, push_force=20.0 / 1e-3)  # 20 N s over one tick
    p1 = robot.total_mass * robot.com_velocity(*mj.state())[0]
    assert p1 - p0 == pytest.approx(20.0, rel=1e-6)


def test_the_mjcf_carries_the_parameters_and_the_ground_step():
    p = BipedParams(link_mass=1.5)
    s = MujocoParams()
    m = mujoco.MjModel.from_xml_string(mjcf_xml(p, s, ground_step=(2.0, 0.04)))
    assert m.body_mass.sum() == pytest.approx(p.total_mass, rel=1e-12)
    assert m.nu == 4 and m.neq == 2 and m.nq == 11
    step = m.geom("step0")
    top = step.pos[2] + step.size[2]
    assert top + s.foot_radius == pytest.approx(0.04)  # a foot centre touches at 4 cm
    assert step.pos[0] - step.size[0] == pytest.approx(2.0)
    floor = m.geom("floor")
    assert floor.pos[2] + s.foot_radius == pytest.approx(0.0)


def test_mujoco_runs_strict_only():
    with pytest.raises(InvalidParameter, match="control"):
        SimOptions(plant="mujoco", update_on_event=True)
    with pytest.raises(InvalidParameter, match="timestep"):
        MujocoParams(timestep=1e-3, contact_timeconst=1e-3)


def test_the_biped_runs_in_mujoco():
    robot = PlanarBiped()
    targets = [ApexState(0.8, 2.0)] * 4
    r = run(robot, targets, options=SimOptions(plant="mujoco"))
    assert not r.fell, r.failure
    s = r.sim
    assert s.plant == "mujoco"
    apexes = r.apexes()
    assert len(apexes) == 5
    for a, tg in zip(apexes[1:], targets, strict=True):
        assert abs(a["com"][1] - tg.height) < 5e-3
        assert abs(a["vcom"][0] - tg.speed) < 2e-2
        assert abs(math.degrees(a["q"][2])) < 2.0
    # Soft contact: the feet sink a little, under a millimetre or two.
    assert 0.0 < s.max_penetration < 2e-3
    assert s.max_loop_error < 1e-4
    # The torque is held over each tick and only changes at ticks.
    assert np.allclose(np.diff(s.control_t), 1e-3)


def test_without_the_contact_aided_estimate_the_biped_falls():
    """The finding of the MuJoCo plant's docstring: the soft impact's foot motion, fed to
    the task-space feedback, topples the robot within a few strides (it runs with it,
    :func:`test_the_biped_runs_in_mujoco`)."""
    robot = PlanarBiped()
    opt = SimOptions(plant="mujoco", mujoco=MujocoParams(contact_aided=False))
    r = run(robot, [ApexState(0.8, 0.0)] * 10, options=opt)
    assert r.fell
    assert run(robot, [ApexState(0.8, 0.0)] * 10, options=SimOptions(plant="mujoco")).fell is False


def test_cli_writes_the_mjcf(tmp_path):
    out = tmp_path / "biped.xml"
    cmd = [sys.executable, "-m", "runlab.cli", "biped", "mjcf", "--out", str(out),
           "--link-mass", "2.0"]  # fmt: skip
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.body_mass.sum() == pytest.approx(BipedParams(link_mass=2.0).total_mass)


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["momentum", "tslip-vppc"])
@pytest.mark.parametrize("speed", [0.0, 1.0, 2.0, 3.0, 4.0, "fig5"])
def test_both_controllers_run_in_mujoco(controller, speed):
    from runlab.experiments.secer_cinar import biped_run

    sched = "transient" if speed == "fig5" else "constant"
    cfg = biped_run.BipedRunConfig(speed=0.0 if speed == "fig5" else speed, steps=50,
                                   strategy=controller, schedule=sched,
                                   sim=SimOptions(plant="mujoco"))  # fmt: skip
    s = biped_run.run(cfg).summary
    assert not s["fell"], s["failure_message"]
    assert s["steps_completed"] == 50
    assert max(abs(p) for p in s["apex_pitch_deg"]) < 5.0


def test_plant_comparison_fast():
    from runlab.experiments.secer_cinar import plant_compare

    res = plant_compare.run(plant_compare.FAST)
    rows = res.summary["rows"]
    assert {(r["plant"], r["controller"]) for r in rows} == {
        (p, c) for p in ("runlab", "mujoco") for c in ("momentum", "tslip-vppc")}
    assert res.summary["all_completed"]
    # Rigid contact does not sink; MuJoCo's soft contact does.
    for r in rows:
        assert (r["max_penetration_m"] > 0.0) == (r["plant"] == "mujoco")
    text = plant_compare.table(res.summary)
    assert text.count("\n") == 1 + 2  # header, rule, one line per controller


def test_mujoco_biped_is_a_sampled_plant():
    from runlab.hybrid.protocols import SampledPlant

    assert isinstance(MujocoBiped(), SampledPlant)

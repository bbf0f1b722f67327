"""An unforeseen ground step in the plant (SimOptions.ground_step_x, ground_step_height)."""

from __future__ import annotations

import numpy as np
import pytest

from runlab import biped
from runlab.biped import BipedParams, PlanarBiped, SimOptions
from runlab.biped.dynamics import FLAT, ground_height
from runlab.slip.params import ApexState

ROBOT = PlanarBiped(BipedParams())
TARGETS = [ApexState(0.8, 2.0)] * 8


def _step_x() -> float:
    """Edge of the step: the COM x of the flat run's 4th apex (the next foot lands past it)."""
    return float(biped.run(ROBOT, TARGETS[:5]).apexes()[4]["com"][0])


def test_ground_height_is_a_step():
    g = np.array([1.0, 0.05])
    assert ground_height(0.999, g) == 0.0 and ground_height(1.0, g) == 0.05
    assert ground_height(-1e9, FLAT) == 0.0 and ground_height(1e9, FLAT) == 0.0
    assert np.array_equal(SimOptions().ground, [0.0, 0.0])


@pytest.mark.parametrize("height", [0.03, -0.03])
def test_the_foot_lands_on_the_new_level_and_both_loops_agree(height):
    x = _step_x()
    runs = [biped.run(ROBOT, TARGETS, options=SimOptions(engine=e, ground_step_x=x,
                                                         ground_step_height=height))
            for e in ("python", "compiled")]  # fmt: skip
    a, b = (r.sim for r in runs)
    for name in ("t", "q", "v", "tau"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.events == b.events
    # Every touchdown puts the foot on the ground under it: 0 before the edge, the step after.
    k = 0
    for t, name, leg in a.events:
        if name != "touchdown":
            continue
        i = np.searchsorted(a.t, t)  # the tick after the touchdown: the foot is pinned
        foot = ROBOT.foot_position(a.q[i], leg)
        level = height if foot[0] >= x else 0.0
        assert foot[1] == pytest.approx(level, abs=1e-6)
        k += foot[0] >= x
    assert k >= 1  # at least one touchdown on the new level


def test_the_controller_is_not_told():
    """Up to the first touchdown past the edge, the run on the step is the flat run, bit for
    bit: the controller's decisions (strides planned, torques) see no ground height."""
    x = _step_x()
    flat = biped.run(ROBOT, TARGETS).sim
    step = biped.run(ROBOT, TARGETS, options=SimOptions(ground_step_x=x,
                                                        ground_step_height=-0.03)).sim
    t_diff = next(t for (t, n, _), (t2, n2, _l) in zip(flat.events, step.events, strict=False)
                  if (t, n) != (t2, n2))  # fmt: skip
    n = np.searchsorted(flat.t, t_diff) - 1
    assert n > 100
    assert np.array_equal(flat.tau[:n], step.tau[:n])
    assert np.array_equal(flat.q[:n], step.q[:n])
    assert flat.records["stride"][:4] == step.records["stride"][:4]


@pytest.mark.parametrize("height", [0.03, -0.03])
def test_momentum_controller_runs_on_over_a_3cm_step_relative_to_the_new_ground(height):
    """The controller learns the ground level from its stance foot at touchdown and plans
    the next strides above it: the apexes after the step sit 0.8 m above the new level."""
    x = _step_x()
    r = biped.run(ROBOT, [ApexState(0.8, 2.0)] * 14,
                  options=SimOptions(ground_step_x=x, ground_step_height=height))  # fmt: skip
    assert not r.fell
    after = [a["com"][1] for a in r.apexes()[-4:]]
    assert after == pytest.approx([0.8 + height] * 4, abs=2e-3)


def test_a_push_changes_the_momentum_by_its_impulse_and_keeps_the_stance_foot():
    """In flight ``m dv_com_x = impulse`` (and nothing vertical); in stance the foot stays
    pinned (its constraint takes part of the impulse)."""
    from runlab.biped.dynamics import BipedDynamics

    plant = BipedDynamics(ROBOT)
    sim = biped.run(ROBOT, TARGETS[:2]).sim
    k = np.flatnonzero(sim.mode < 0)[5]
    q, v = sim.q[k], sim.v[k]
    vp = plant.push(q, v, 20.0, -1)
    dv = ROBOT.com_velocity(q, vp) - ROBOT.com_velocity(q, v)
    assert ROBOT.total_mass * dv[0] == pytest.approx(20.0, rel=1e-12)
    assert dv[1] == pytest.approx(0.0, abs=1e-12)
    k = np.flatnonzero(sim.mode >= 0)[20]
    q, v, leg = sim.q[k], sim.v[k], int(sim.mode[k])
    vp = plant.push(q, v, 20.0, leg)
    foot_v = ROBOT.foot_jacobian(q, leg) @ vp
    assert np.allclose(foot_v, 0.0, atol=1e-9)
    assert not np.allclose(vp, v)


def test_a_push_in_closed_loop_is_recorded_and_runs_compiled():
    t_push = biped.run(ROBOT, TARGETS[:3]).apexes()[2]["t"] + 0.05
    runs = [biped.run(ROBOT, TARGETS[:5], options=SimOptions(push_time=t_push,
                                                            push_impulse=5.0, engine=e))
            for e in ("python", "compiled")]  # fmt: skip
    a, b = runs[0].sim, runs[1].sim
    assert (a.engine, b.engine) == ("python", "compiled")
    assert np.array_equal(a.q, b.q)
    (t_rec, impulse), = a.records["push"]
    assert impulse == 5.0 and t_push <= t_rec < t_push + 1e-3
    flat = biped.run(ROBOT, TARGETS[:5]).sim
    n = np.searchsorted(a.t, t_rec)
    assert np.array_equal(a.q[:n], flat.q[:n]) and not np.array_equal(a.v[n], flat.v[n])


class _Watch(biped.SlipEmbeddingController):
    """The default controller, keeping the measured state at each touchdown."""

    def notify(self, event, t, q, v, leg):
        super().notify(event, t, q, v, leg)
        if event == "touchdown":
            self.seen.append((t, q.copy(), v.copy(), self.planned_com_state(t)))


def _watched():
    from runlab.biped.run import default_controller

    ctrl = default_controller(ROBOT, TARGETS)
    ctrl.__class__ = _Watch
    ctrl.seen = []
    return ctrl


@pytest.mark.parametrize("height", [0.05, -0.05])
def test_an_unforeseen_5cm_step_re_plans_the_stance_from_the_measured_touchdown(height):
    x = _step_x()
    opt = SimOptions(ground_step_x=x, ground_step_height=height)
    ctrl = _watched()
    r = biped.run(ROBOT, TARGETS, controller=ctrl, options=opt)
    assert not r.fell, r.failure
    assert max(abs(a["q"][2]) for a in r.apexes()) < np.radians(10.0)
    # Exactly one re-plan, at the first touchdown on the new level, and the new stance
    # starts at the measured COM position and velocity.
    replans = r.sim.records["replan"]
    assert len(replans) == 1
    _, q, v, (c, cv, _) = next(s for s in ctrl.seen if s[0] == replans[0][0])
    assert min(abs(ROBOT.foot_position(q, leg)[1] - height) for leg in (0, 1)) < 1e-9
    np.testing.assert_allclose(c, ROBOT.com(q), atol=1e-9)
    np.testing.assert_allclose(cv, ROBOT.com_velocity(q, v), atol=1e-9)


def test_without_the_re_plan_a_5cm_step_fells_it_and_flat_ground_never_re_plans():
    from runlab.biped import ControllerParams

    x = _step_x()
    opt = SimOptions(ground_step_x=x, ground_step_height=-0.05)
    r = biped.run(ROBOT, TARGETS, controller=ControllerParams(replan=False), options=opt)
    assert r.fell and r.failure.reason == "pitch_limit"
    flat = biped.run(ROBOT, TARGETS)
    assert not flat.fell and flat.sim.records["replan"] == []


def _touchdown_x(k: int) -> float:
    """Where the flat run's ``k``-th touchdown puts its foot [m]."""
    r = biped.run(ROBOT, TARGETS[:5])
    t, _, leg = [e for e in r.sim.events if e[1] == "touchdown"][k]
    i = np.searchsorted(r.sim.t, t)
    return float(ROBOT.foot_position(r.sim.q[i], leg)[0])


@pytest.mark.parametrize("behind", [0.0005, 0.05, 0.15])
def test_a_foot_that_crosses_a_step_edge_below_its_top_is_a_riser_strike(behind):
    """The plant's ground is a height map: a foot that crosses a step's edge below its top
    has no level under it but the step's inside, and no riser to push it back. That contact
    is a strike (``riser_strike``, with the depth), never a stance held up in the step's
    side. The foot still moves forward as it comes down: a 5 cm step whose edge is 0.5 mm or
    5 cm behind the flat run's touchdown point is crossed below its top (4.2 and 1.0 cm
    below, measured at 2 m/s); one 15 cm behind is passed above it, and the foot lands on
    the top."""
    x_td = _touchdown_x(3)
    x = x_td - behind
    runs = [biped.run(ROBOT, TARGETS, options=SimOptions(engine=e, ground_step_x=x,
                                                         ground_step_height=0.05))
            for e in ("python", "compiled")]  # fmt: skip
    a, b = runs
    assert a.sim.events == b.sim.events and np.array_equal(a.sim.q, b.sim.q)
    if behind < 0.1:
        assert a.fell and a.failure.reason == "riser_strike", a.failure
        depth = float(a.failure.message.split("riser ")[1].split(" cm")[0]) / 100.0
        assert 0.0 < depth <= 0.05
        q = a.sim.q[-1]
        assert any(abs(ROBOT.foot_position(q, leg)[0] - x) < 1e-6 for leg in (0, 1))
    else:
        assert not a.fell

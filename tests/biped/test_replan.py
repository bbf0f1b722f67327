"""Re-planning after a disturbance the controller is not told of (issue 23, item 3)."""

from __future__ import annotations

import numpy as np
import pytest

from runlab import biped
from runlab.biped import ControllerParams, PlanarBiped, SimOptions
from runlab.slip.params import ApexState

ROBOT = PlanarBiped()
TARGETS = [ApexState(0.8, 2.0)] * 8


@pytest.fixture(scope="module")
def plain():
    return biped.run(ROBOT, TARGETS)


def _flight_time(run, k: int, phase: float) -> float:
    """A moment of stride ``k``'s flight: ``phase`` of the way from its liftoff to the next
    touchdown."""
    ev = run.sim.events
    lo = [t for t, name, _ in ev if name == "liftoff"][k]
    td = next(t for t, name, _ in ev if name == "touchdown" and t > lo)
    return lo + phase * (td - lo)


@pytest.mark.parametrize("controller", ["momentum", "tslip-vppc"])
def test_replanning_never_fires_undisturbed(controller, plain):
    if controller == "momentum":
        r = plain
    else:
        from runlab.biped.tslip_vppc import tslip_vppc_controller

        r = biped.run(ROBOT, TARGETS, controller=tslip_vppc_controller(ROBOT, TARGETS))
    assert not r.fell
    assert r.sim.records["replan_trigger"] == [] and r.sim.records["replan"] == []
    errs = r.sim.records["touchdown_speed_error"]
    assert len(errs) >= 7 and max(errs) < 0.2 * ControllerParams().replan_speed


def _stance_time(run, k: int, phase: float) -> float:
    """``phase`` of the way through stride ``k``'s stance."""
    ev = run.sim.events
    td = [t for t, name, _ in ev if name == "touchdown"][k]
    lo = next(t for t, name, _ in ev if name == "liftoff" and t > td)
    return td + phase * (lo - td)


@pytest.mark.parametrize("impulse", [40.0, -40.0])
@pytest.mark.parametrize("phase", [0.2, 0.9])
def test_replanning_fires_after_a_flight_push(impulse, phase, plain):
    """A push in flight, before the apex decision (phase 0.2) or after it (0.9), re-plans
    the flight at the next control tick (a new touchdown angle and stance plan from the
    measured state). Once, and only after the push.

    Past the apex the apex decision is taken again (``stride_replan``; ``stride`` keeps the
    stride's first). It sees the trunk the push turned (a push at the hip has a moment
    about the COM), and the foot placement answers it: a trunk turned forward (pitch rate
    up) moves the foot back (dx_u down), and the other way."""
    t_push = _flight_time(plain, 3, phase)
    r = biped.run(ROBOT, TARGETS, options=SimOptions(push_time=t_push, push_impulse=impulse))
    replans = r.sim.records["replan_trigger"]
    assert [w for _, w in replans] == ["flight"]
    assert t_push < replans[0][0] <= t_push + 2e-3
    assert not r.fell
    again = r.sim.records["stride_replan"]
    if phase < 0.5:
        assert again == []
        # Off, the same push is met by the old plan.
        off = biped.run(ROBOT, TARGETS, controller=ControllerParams(replan=False),
                        options=SimOptions(push_time=t_push, push_impulse=impulse))  # fmt: skip
        assert off.sim.records["replan_trigger"] == [] and off.sim.records["replan"] == []
        return
    assert len(again) == 1 and len(r.strides) == len(plain.strides)
    first = next(s for s in r.strides if t_push - 0.3 < s.t_apex < t_push)
    dw = again[0].pitch_rate - first.pitch_rate
    assert abs(dw) > 0.5  # rad/s
    assert np.sign(again[0].dx_u - first.dx_u) == -np.sign(dw)


@pytest.mark.parametrize("impulse", [40.0, -40.0])
def test_replanning_fires_after_a_stance_push(impulse, plain):
    """A push mid-stance re-plans the rest of the stance at the next tick (``"stance"``),
    once; the robot runs on. Without it, the stance tracks the old plan against the push."""
    t_push = _stance_time(plain, 3, 0.5)
    r = biped.run(ROBOT, TARGETS, options=SimOptions(push_time=t_push, push_impulse=impulse))
    replans = r.sim.records["replan_trigger"]
    assert replans and replans[0][1] == "stance"
    assert t_push < replans[0][0] <= t_push + 2e-3
    assert [w for _, w in replans].count("stance") == 1
    assert not r.fell


@pytest.mark.parametrize("case", ["model-error", "sensors-3x"])
def test_the_push_watch_does_not_fire_on_other_disturbances(case):
    """A +-20% model error (the seed whose stance COM velocity strays furthest during the
    touchdown's blend) and the sensor model at 3x its noise are not pushes: neither watch
    fires on them."""
    from runlab.experiments.secer_cinar import robustness as rb

    cfg = rb.RobustnessConfig(steps=12, clearance=0.2)
    if case == "model-error":
        r = rb._run(cfg, rb.model_error(cfg.robot, 0.2, 1), SimOptions(), 1)
    else:
        from runlab.biped.sensors import SensorModel

        opt = SimOptions(sensors=SensorModel(enabled=True, scale=3.0), sensor_seed=1)
        r = rb._run(cfg, cfg.robot, opt, 1)
    assert not r.fell
    whys = [w for _, w in r.sim.records["replan_trigger"]]
    assert "flight" not in whys and "stance" not in whys


def test_a_touchdown_joins_the_plan_at_the_nearest_com_position():
    """At a touchdown the stance joins the plan at the plan time (between the apex and
    mid-stance) whose COM is nearest the measured one: on the path it finds the time the
    point came from, off it the brute-force nearest, and a COM a millimetre above the apex
    height but 5 cm ahead joins where x matches, not at the apex (the height alone, flat
    near the apex, did: a 5 cm pull back)."""
    from runlab.biped.run import default_controller

    ctrl = default_controller(ROBOT, TARGETS[:3])
    assert not biped.run(ROBOT, TARGETS[:3], controller=ctrl).fell
    plan, ground, t = ctrl._plan, ctrl._ground, 7.0
    end = ctrl._load_end()

    def com(tau):
        return plan.com_state_at(tau)[0] + np.array([0.0, ground])

    for tau in (0.3 * end, 0.6 * end, 0.95 * end):
        assert t - plan.t0 - ctrl._touchdown_shift(t, com(tau)) == pytest.approx(tau, abs=1e-6)
    taus = np.linspace(0.0, end, 20001)
    path = np.array([com(tau) for tau in taus])
    for off in ([0.01, -0.005], [-0.02, 0.01]):
        point = com(0.5 * end) + np.array(off)
        best = taus[np.argmin(np.sum((path - point) ** 2, axis=1))]
        got = t - plan.t0 - ctrl._touchdown_shift(t, point)
        assert got == pytest.approx(best, abs=end / 2000)
    apex = com(0.0)
    ahead = apex + np.array([0.05, 0.001])
    got = t - plan.t0 - ctrl._touchdown_shift(t, ahead)
    x_match = taus[np.argmin(np.abs(path[:, 0] - ahead[0]))]
    assert got > 0.01 and got == pytest.approx(x_match, abs=2e-3)


def test_a_ground_replan_keeps_the_strides_foot_placement():
    """A stance re-planned at a touchdown on unforeseen ground (a 5 cm step up) keeps the
    stride's momentum-based foot placement: the SLIP's foothold stays ``dx_u`` behind the
    real foot (Sec. IV-B: the foot lands ``dx_u`` from where the SLIP would put it, which
    makes the moment ``dl/dt = dx_u R_y``), so the stance's trunk action is the one the apex
    decision chose. A re-plan with the SLIP's foot at the real one drops it (``dx_u`` = 0)."""
    from runlab.biped.controller import SlipEmbeddingController
    from runlab.biped.run import default_controller

    seen = []
    ctrl = default_controller(ROBOT, TARGETS)
    replan = ctrl._replan_stance

    def spy(t, q, v):
        before = ctrl._plan.foot_offset
        replan(t, q, v)
        seen.append((before, ctrl._plan.foot_offset, ctrl._plan.step.foot_x,
                     float(ctrl._stance_foot[0])))  # fmt: skip

    ctrl._replan_stance = spy
    assert isinstance(ctrl, SlipEmbeddingController)
    r = biped.run(ROBOT, TARGETS, controller=ctrl,
                  options=SimOptions(ground_step_x=1.2, ground_step_height=0.05))
    assert not r.fell and [why for _, why in r.sim.records["replan_trigger"]] == ["ground"]
    (before, after, slip_foot, foot), = seen
    assert abs(before) > 1e-4  # the stride's dx_u is not zero
    assert after == pytest.approx(before, abs=1e-6)
    assert foot - slip_foot == pytest.approx(before, abs=1e-6)

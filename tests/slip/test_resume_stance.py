"""A stance resumed from a measured state (:func:`runlab.slip.return_map.resume_stance`):
checked against SciPy's DOP853 on Eq. (1) written out here, with the shifted rest length and
damping shift the function documents."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from runlab.errors import InvalidParameter, StepFailure
from runlab.slip import ApexState, SlipParams, simulate_step
from runlab.slip.model import leg_force
from runlab.slip.return_map import resume_stance

ROBOT = SlipParams.robot()
STEP = simulate_step(ROBOT, ApexState(0.8, 2.0), 300.0, 1.25)


def _mid(step, frac: float) -> float:
    return step.t_touchdown + frac * (step.t_liftoff - step.t_touchdown)


def _reference(p: SlipParams, s0, l0: float, d: float, rdot_td: float):
    """Liftoff time and state of Eq. (1) from the foot-relative ``s0`` (SciPy, 1e-12)."""

    def force(z):
        r = math.hypot(z[0], z[1])
        return -p.stiffness * (r - l0) - d * ((z[0] * z[2] + z[1] * z[3]) / r - rdot_td)

    def fun(t, z):
        r = math.hypot(z[0], z[1])
        f = force(z)
        return [z[2], z[3], f * z[0] / (p.mass * r), f * z[1] / (p.mass * r) - p.gravity]

    def liftoff(t, z):
        return force(z)

    liftoff.terminal, liftoff.direction = True, -1
    sol = solve_ivp(fun, (0.0, 2.0), s0, method="DOP853", rtol=1e-12, atol=1e-12,
                    events=[liftoff])  # fmt: skip
    return float(sol.t_events[0][0]), sol.y_events[0][0]


def test_resumed_from_the_plans_own_state_is_the_plan():
    t = _mid(STEP, 0.3)
    pos, vel, _ = STEP.com_state_at(t)
    r = resume_stance(STEP, t, np.r_[pos, vel])
    assert r.params.rest_length == pytest.approx(ROBOT.rest_length, abs=1e-9)
    assert r.rdot_td == pytest.approx(STEP.rdot_td, abs=1e-9)
    assert r.t_liftoff == pytest.approx(STEP.t_liftoff, abs=1e-7)
    np.testing.assert_allclose(r.liftoff_state, STEP.liftoff_state, atol=1e-6)
    assert r.next_apex.height == pytest.approx(STEP.next_apex.height, abs=1e-6)
    assert r.next_apex.speed == pytest.approx(STEP.next_apex.speed, abs=1e-6)
    later = np.linspace(t, STEP.t_apex, 40)
    np.testing.assert_allclose(r.com_state(later)[0], STEP.com_state(later)[0], atol=1e-6)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(frac=st.floats(0.1, 0.8), dvx=st.floats(-0.8, 0.8), dvy=st.floats(-0.4, 0.4),
       shift=st.floats(-0.1, 0.1))  # fmt: skip
def test_resumed_stance_keeps_the_force_and_follows_eq1(frac, dvx, dvy, shift):
    """A push's velocity jump, and a moved foothold: the leg force at the resumed state is
    the plan's there, and the stance to liftoff is Eq. (1)'s with the shifted rest length
    and damping shift (against an independent integration)."""
    t = _mid(STEP, frac)
    pos, vel, _ = STEP.com_state_at(t)
    state = np.r_[pos, vel + np.array([dvx, dvy])]
    foot = STEP.foot_x + shift
    try:
        r = resume_stance(STEP, t, state, foot)
    except StepFailure:
        return  # e.g. a leg that would pull: no template stance from there
    planned = leg_force(ROBOT, np.r_[pos - [STEP.foot_x, 0.0], vel], STEP.damping, STEP.rdot_td)
    s0 = np.r_[state[0] - foot, state[1:]]
    resumed = leg_force(r.params, s0, r.damping, r.rdot_td)
    assert resumed == pytest.approx(planned, rel=1e-9, abs=1e-6)
    t_lo, z_lo = _reference(ROBOT, s0, r.params.rest_length, STEP.damping, r.rdot_td)
    assert r.t_liftoff - t == pytest.approx(t_lo, abs=1e-6)
    np.testing.assert_allclose(r.liftoff_state - [foot, 0, 0, 0], z_lo, atol=1e-5)
    assert r.foot_x == foot and r.t_touchdown == STEP.t_touchdown
    assert r.t_apex == pytest.approx(r.t_liftoff + r.liftoff_state[3] / ROBOT.gravity)


def test_resumed_stance_conserves_energy_without_damping():
    step = simulate_step(ROBOT, ApexState(0.8, 2.0), 0.0, 1.25)
    t = _mid(step, 0.4)
    pos, vel, _ = step.com_state_at(t)
    state = np.r_[pos, vel + np.array([0.6, 0.0])]
    r = resume_stance(step, t, state)
    p = r.params

    def energy(s, foot):
        rr = math.hypot(s[0] - foot, s[1])
        return (0.5 * p.mass * (s[2] ** 2 + s[3] ** 2) + p.mass * p.gravity * s[1]
                + 0.5 * p.stiffness * (rr - p.rest_length) ** 2)  # fmt: skip

    e0 = energy(state, r.foot_x)
    for s in r.stance_states:
        assert energy(s, r.foot_x) == pytest.approx(e0, rel=1e-7)


def test_resume_stance_refuses_bad_input():
    pos, vel, _ = STEP.com_state_at(_mid(STEP, 0.5))
    with pytest.raises(InvalidParameter, match=r"t = .* in the stance"):
        resume_stance(STEP, STEP.t_touchdown * 0.5, np.r_[pos, vel])
    with pytest.raises(InvalidParameter, match="state"):
        resume_stance(STEP, _mid(STEP, 0.5), [1.0, np.nan, 0.0, 0.0])
    with pytest.raises(StepFailure):  # the leg far too long: it would pull
        resume_stance(STEP, _mid(STEP, 0.5), np.r_[pos, vel], STEP.foot_x + 5.0)

"""The landing guard under a strict hold (runlab.biped.landing) and the limit-aware torque
(runlab.biped.priority)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import lsq_linear

from runlab import biped
from runlab.biped import BipedParams, ControllerParams, PlanarBiped, SimOptions, kernel
from runlab.biped.actuators import NO_LIMITS, ActuatorParams
from runlab.biped.dynamics import FLIGHT
from runlab.biped.landing import (
    landing_force,
    landing_forces,
    landing_guard,
    predicted_touchdown,
)
from runlab.biped.priority import PRIMARY_WEIGHT, limited_solve, torque_box
from runlab.biped.run import default_controller
from runlab.slip.params import ApexState
from runlab.slip.schedule import transient_fig5

ROBOT = PlanarBiped(BipedParams())
TAB = kernel.tables(ROBOT.params)
STRICT = SimOptions(update_on_event=False)
GUARD = ControllerParams(landing_window=1e-3)
ACT = ActuatorParams(peak_torque=300.0, motor_stall_torque=8.0)
HYP = settings(max_examples=150, derandomize=True, deadline=None)


def _pre_touchdown_state():
    """(q, v, leg) one tick before the first touchdown of a strict run at 4 m/s."""
    sim = biped.run(ROBOT, [ApexState(0.8, 4.0)] * 2, options=STRICT).sim
    t_td, leg = next((t, leg) for t, name, leg in sim.events if name == "touchdown")
    k = np.searchsorted(sim.t, t_td) - 1
    return sim.q[k], sim.v[k], leg


def test_the_guard_loads_the_landing_foot_with_the_least_change():
    q, v, leg = _pre_touchdown_state()
    T = kernel.all_terms(q, v, TAB)
    feet, Jfeet = T[6], T[7]
    assert predicted_touchdown(feet, Jfeet, v, leg, 1e-3)
    assert not predicted_touchdown(feet, Jfeet, v, 1 - leg, 1e-3)
    tau0 = np.array([-4.0, -6.0, 7.0, 4.0])
    f_min = 0.1 * ROBOT.total_mass * ROBOT.params.gravity
    assert landing_force(tau0, q, v, leg, TAB) < f_min  # the held flight torque unloads
    tau = tau0.copy()
    assert landing_guard(tau, q, v, leg, TAB, feet, Jfeet, 1e-3, f_min)
    assert landing_force(tau, q, v, leg, TAB) == pytest.approx(f_min, rel=1e-9)
    other = [2 * (1 - leg), 2 * (1 - leg) + 1]
    assert np.array_equal(tau[other], tau0[other])  # only the landing leg changes
    # Least change: any other change of the leg's two torques reaching f_min is larger.
    d = tau - tau0
    for ang in np.linspace(0, 2 * np.pi, 24, endpoint=False):
        trial = tau0.copy()
        u = np.array([np.cos(ang), np.sin(ang)])
        trial[2 * leg:2 * leg + 2] += u
        gain = landing_force(trial, q, v, leg, TAB) - landing_force(tau0, q, v, leg, TAB)
        if gain > 1e-9:
            need = (f_min - landing_force(tau0, q, v, leg, TAB)) / gain
            assert need >= np.linalg.norm(d) * (1 - 1e-9)
    # Far from the ground the guard does nothing.
    tau = tau0.copy()
    assert not landing_guard(tau, q, v, leg, TAB, feet, Jfeet, 1e-4, f_min)
    assert np.array_equal(tau, tau0)


@HYP
@given(st.lists(st.floats(-150, 150), min_size=4, max_size=4), st.floats(0.3, 1.0))
def test_the_guard_lands_the_foot_inside_the_friction_cone(tau0, mu):
    """With ``mu``, the force right after the impact (the landing-force map, checked against
    the plastic impact and the pinned dynamics in the test above) ends loaded and inside
    ``|lambda_x| <= mu lambda_y``: on the cone's edge when it was outside, untouched when it
    was inside and loaded. The other leg's torques never change."""
    q, v, leg = _pre_touchdown_state()
    T = kernel.all_terms(q, v, TAB)
    feet, Jfeet = T[6], T[7]
    f_min = 0.1 * ROBOT.total_mass * ROBOT.params.gravity
    tau0 = np.array(tau0)
    before = landing_forces(tau0, q, v, leg, TAB)
    tau = tau0.copy()
    changed = landing_guard(tau, q, v, leg, TAB, feet, Jfeet, 1e-3, f_min, 0.0, mu)
    lx, ly = landing_forces(tau, q, v, leg, TAB)
    assert ly >= f_min * (1 - 1e-9)
    assert abs(lx) <= mu * ly * (1 + 1e-9) + 1e-9
    inside = before[1] >= f_min and abs(before[0]) <= mu * before[1]
    assert changed == (not inside)
    if inside:
        assert np.array_equal(tau, tau0)
    elif before[1] >= f_min:  # only the tangential part was out: it meets the cone's edge
        assert abs(lx) == pytest.approx(mu * ly, rel=1e-7)
    other = [2 * (1 - leg), 2 * (1 - leg) + 1]
    assert np.array_equal(tau[other], tau0[other])


def test_the_guard_acts_on_the_ground_the_controller_believes():
    """A foot falling onto a level the controller has learnt: the guard fires within the
    window above that level, and also at or below it while the controller still flies (a
    contact not yet detected), never above the window."""
    q, v, leg = _pre_touchdown_state()
    T = kernel.all_terms(q, v, TAB)
    feet, Jfeet = T[6], T[7]
    y = feet[leg, 1]
    assert predicted_touchdown(feet, Jfeet, v, leg, 1e-3, 0.0)
    assert not predicted_touchdown(feet, Jfeet, v, leg, 1e-3, y - 0.05)  # 5 cm above it
    assert predicted_touchdown(feet, Jfeet, v, leg, 1e-3, y + 0.05)  # below a raised level
    assert not predicted_touchdown(feet, Jfeet, -v, leg, 1e-3, y + 0.05)  # rising: no


def test_the_guard_stays_off_below_the_contact_it_could_have_missed():
    """Below the believed level the guard acts only as far as the foot fell within its
    ``depth`` plus ``lookback`` (a contact not yet seen); further down the ground is lower
    than believed, and a guard there pushed the leg into the void (in MuJoCo, a step down:
    the foot accelerated downward at 57 m/s^2 and landed at 2.5 m/s)."""
    q, v, leg = _pre_touchdown_state()
    T = kernel.all_terms(q, v, TAB)
    feet, Jfeet = T[6], T[7]
    y = feet[leg, 1]
    vy = float(Jfeet[leg, 1] @ v)
    assert vy < 0.0
    band = 0.002 + 2e-3 * -vy  # depth 2 mm, lookback 2 ms at the foot's fall speed
    for below, fires in ((0.5 * band, True), (0.99 * band, True), (1.01 * band, False),
                         (0.05, False)):  # fmt: skip
        level = y + below  # the foot is ``below`` under the believed level
        assert predicted_touchdown(feet, Jfeet, v, leg, 1e-3, level, 0.002, 2e-3) == fires
        assert predicted_touchdown(feet, Jfeet, v, leg, 1e-3, level)  # no band: it fires
    tau = np.array([-4.0, -6.0, 7.0, 4.0])
    assert not landing_guard(tau, q, v, leg, TAB, feet, Jfeet, 1e-3, 100.0, y + 0.05, 0.0,
                             0.002, 2e-3)  # fmt: skip


@pytest.mark.parametrize("speed", [4.0])
def test_strict_hold_needs_the_guard(speed):
    """Without the guard a strict hold bounces off the ground (``no_apex``): measured at 4
    m/s, after 6 strides with ``release_load`` 0 and after 18 with 0.05."""
    targets = [ApexState(0.8, speed)] * 10
    bare = biped.run(ROBOT, [targets[0]] * 30, controller=ControllerParams(landing_window=0.0),
                     options=STRICT)  # fmt: skip
    assert bare.fell and bare.failure.reason == "no_apex"  # a bounce right after touchdown
    runs = [biped.run(ROBOT, targets, controller=GUARD,
                      options=SimOptions(update_on_event=False, engine=e))
            for e in ("python", "compiled")]  # fmt: skip
    assert not runs[0].fell
    for name in ("t", "q", "v", "tau"):
        assert np.array_equal(getattr(runs[0].sim, name), getattr(runs[1].sim, name)), name


def test_strict_fig5_transient_with_the_guard():
    r = biped.run(ROBOT, transient_fig5(), start=ApexState(0.9, 0.0), controller=GUARD,
                  options=STRICT)  # fmt: skip
    assert not r.fell and len(r.strides) > 50
    k = r.sim.control_t / STRICT.dt
    assert np.all(np.abs(k - np.round(k)) < 1e-6)  # every torque change at a tick


@HYP
@given(w=st.lists(st.floats(-30, 30), min_size=4, max_size=4),
       tau=st.lists(st.floats(-800, 800), min_size=4, max_size=4))  # fmt: skip
def test_torque_box_is_the_envelope(w, tau):
    v = np.zeros(7)
    v[3:] = w
    lo, hi = torque_box(v, ACT.as_array())
    cap = ACT.limit(np.array(tau), np.array(w))
    for i, t in enumerate(tau):
        assert (lo[i] <= t <= hi[i]) == (abs(t) <= cap[i])
    lo, hi = torque_box(v, NO_LIMITS.as_array())
    assert np.all(lo == -np.inf) and np.all(hi == np.inf)


@HYP
@given(seed=st.integers(0, 10**6))
def test_limited_solve_is_the_weighted_box_least_squares(seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(4, 4)) + 3 * np.eye(4)
    d = rng.normal(scale=2000.0, size=4)
    v = np.zeros(7)
    v[3:] = rng.uniform(-25, 25, size=4)
    tau, fits = limited_solve(A, d, v, ACT.as_array())
    lo, hi = torque_box(v, ACT.as_array())
    free = np.linalg.solve(A, d)
    if fits:
        assert np.array_equal(tau, free)
        return
    assert np.all(tau >= lo - 1e-9) and np.all(tau <= hi + 1e-9)
    sw = np.array([np.sqrt(PRIMARY_WEIGHT)] * 2 + [1.0] * 2)
    ref = lsq_linear(A * sw[:, None], d * sw, bounds=(lo, hi), tol=1e-12,
                     lsmr_tol="auto", method="bvls").x  # fmt: skip

    def cost(x):
        return float(np.sum((sw * (A @ x - d)) ** 2))

    assert cost(tau) <= cost(ref) * (1 + 1e-9) + 1e-9


def test_a_limit_aware_controller_keeps_within_the_box():
    """The controller given the actuators commands torques inside their box itself, so the
    plant's clipping has nothing left to clip."""
    act = ActuatorParams(peak_torque=1500.0, motor_stall_torque=30.0)
    targets = [ApexState(0.8, 2.0)] * 3
    ctrl = default_controller(ROBOT, targets, actuators=act)
    sim = biped.run(ROBOT, targets, controller=ctrl, options=SimOptions(actuators=act)).sim
    assert np.all(np.abs(sim.tau) <= act.limit(sim.tau, sim.v[:, 3:7]) + 1e-9)
    ctrl = default_controller(ROBOT, targets, actuators=act)
    ctrl.start(0.0, sim.q[0], sim.v[0])
    stance = np.flatnonzero(sim.mode != FLIGHT)
    k = stance[len(stance) // 2]
    tau = ctrl.control(sim.t[k], sim.q[k], sim.v[k], int(sim.mode[k]))
    lo, hi = torque_box(sim.v[k], act.as_array())
    assert np.all(tau >= lo - 1e-9) and np.all(tau <= hi + 1e-9)

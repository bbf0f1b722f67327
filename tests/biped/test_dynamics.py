"""Impact map (Eq. 10) and stance dynamics (Eqs. 6-8) of the point feet.

Momenta and kinetic energies come from the hand-written reference model; ``lambda`` of
Eq. (8) and the impact's projection are recomputed here with explicit inverses, not with
the block system that :mod:`runlab.biped.contact` solves.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from runlab.biped import (
    PlanarBiped,
    SimOptions,
    default_controller,
    dynamics,
    initial_state,
    kernel,
    model,
    simulate,
    standing_configuration,
)
from runlab.biped.dynamics import BipedDynamics
from runlab.biped.model import Terms
from runlab.biped.osc import osc_affine
from runlab.errors import InvalidParameter
from runlab.slip import ApexState
from support import biped_reference as ref
from support.biped_helpers import (
    PARAM_IDS,
    PARAMS,
    close,
    configurations,
    robot,
    torques,
    velocities,
)
from support.kkt import impact_map, stance_acceleration

SETTINGS = settings(derandomize=True, max_examples=30, deadline=None)
S_HAND = np.hstack([np.zeros((4, 3)), np.eye(4)])  # torques on a1, b1, a2, b2


def test_selection_matrix():
    np.testing.assert_array_equal(model.S, S_HAND)


# --- impact ------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities(), leg=st.sampled_from([0, 1]))
def test_impact_map(name, q, v, leg):
    r, p = robot(name), PARAMS[name]
    M, J = r.mass_matrix(q), r.foot_jacobian(q, leg)
    if (J @ v)[1] > 0:
        v = -v  # the foot moves into the ground
    assume((J @ v)[1] < -1e-3)
    v_plus, impulse = impact_map(M, J, v)
    assert v_plus.shape == (7,)
    assert impulse.shape == (2,)
    vscale = float(np.abs(v).max())

    # The foot stops.
    np.testing.assert_allclose(J @ v_plus, 0.0, atol=1e-10 * vscale)
    np.testing.assert_allclose(ref.foot_jacobian(p, q, leg) @ v_plus, 0.0, atol=1e-10 * vscale)

    # Independent projection: v+ = (I - M^-1 J^T (J M^-1 J^T)^-1 J) v-.
    Minv = np.linalg.inv(M)
    lam = np.linalg.inv(J @ Minv @ J.T) @ (J @ v)
    close(v_plus, v - Minv @ J.T @ lam, rtol=1e-9, atol_scale=vscale)
    close(impulse, -lam, rtol=1e-9, atol_scale=p.total_mass * vscale)
    close(M @ (v_plus - v), J.T @ impulse, rtol=1e-9, atol_scale=p.total_mass * vscale)

    # Angular momentum about the contact point is conserved (impulse acts there).
    foot = ref.foot(p, q, leg)
    H_minus = ref.angular_momentum_about(p, q, v, foot)
    H_plus = ref.angular_momentum_about(p, q, v_plus, foot)
    assert H_plus == pytest.approx(H_minus, rel=1e-9, abs=1e-9 * p.total_mass * vscale)

    # Linear momentum changes by the impulse.
    close(ref.linear_momentum(p, q, v_plus) - ref.linear_momentum(p, q, v), impulse,
          rtol=1e-9, atol_scale=p.total_mass * vscale)  # fmt: skip

    # Kinetic energy decreases, by 1/2 (J v-)^T (J M^-1 J^T)^-1 (J v-) > 0.
    ke_minus, ke_plus = ref.kinetic(p, q, v), ref.kinetic(p, q, v_plus)
    loss = 0.5 * float((J @ v) @ lam)
    assert loss > 0.0
    assert ke_plus < ke_minus
    assert ke_minus - ke_plus == pytest.approx(loss, rel=1e-8, abs=1e-12 * ke_minus)


def test_impact_of_a_foot_at_rest_changes_nothing():
    r = robot("paper")
    q = standing_configuration(PARAMS["paper"], hip_height=0.9, leg_length=0.9)
    J = r.foot_jacobian(q, 0)
    # A velocity that keeps foot 0 still: in the null space of J.
    null = np.linalg.svd(J)[2][2:].T
    v = null @ np.linspace(-1.0, 1.0, 5)
    np.testing.assert_allclose(J @ v, 0.0, atol=1e-14)
    v_plus, impulse = impact_map(r.mass_matrix(q), J, v)
    np.testing.assert_allclose(v_plus, v, atol=1e-12)
    np.testing.assert_allclose(impulse, 0.0, atol=1e-10)


def test_vertical_drop_on_symmetric_stance():
    """A rigid vertical fall onto a foot straight below the hip: by symmetry there is no
    horizontal impulse and no pitching; the free knees flex symmetrically (a' = -b')."""
    p = PARAMS["paper"]
    r = robot("paper")
    q = standing_configuration(p, hip_height=0.9, leg_length=0.9)
    v = np.array([0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    v_plus, impulse = impact_map(r.mass_matrix(q), r.foot_jacobian(q, 0), v)
    assert impulse[0] == pytest.approx(0.0, abs=1e-10)
    assert 0.0 < impulse[1] < p.total_mass * 1.0
    assert v_plus[0] == pytest.approx(0.0, abs=1e-12)
    assert v_plus[2] == pytest.approx(0.0, abs=1e-12)
    assert -1.0 < v_plus[1] < 0.0  # the hip keeps sinking as the stance leg folds
    assert v_plus[3] == pytest.approx(-v_plus[4], abs=1e-12)
    assert v_plus[3] > 0.0  # a opens towards the front, b towards the back: the knee flexes
    assert v_plus[5] == pytest.approx(-v_plus[6], abs=1e-12)


# --- stance ------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities(), tau=torques(), leg=st.sampled_from([0, 1]))
def test_stance_acceleration(name, q, v, tau, leg):
    r, p = robot(name), PARAMS[name]
    M, h = r.mass_matrix(q), r.bias_forces(q, v)
    J, dJv = r.foot_jacobian(q, leg), r.foot_jacobian_dot_v(q, v, leg)
    qdd, lam = stance_acceleration(M, h, J, dJv, tau)
    assert qdd.shape == (7,)
    assert lam.shape == (2,)
    ascale = 1.0 + float(v @ v) + float(np.abs(tau).max()) / p.total_mass
    fscale = p.total_mass * ascale

    # The foot does not accelerate.
    np.testing.assert_allclose(J @ qdd + dJv, 0.0, atol=1e-9 * ascale)
    np.testing.assert_allclose(
        ref.foot_jacobian(p, q, leg) @ qdd + ref.foot_dj_v(p, q, v, leg), 0.0, atol=1e-9 * ascale
    )

    # Eq. (8) with explicit inverses, and Eq. (6) for qdd.
    Minv = np.linalg.inv(M)
    lam_ref = np.linalg.inv(J @ Minv @ J.T) @ (J @ Minv @ (h - model.S.T @ tau) - dJv)
    close(lam, lam_ref, rtol=1e-8, atol_scale=fscale)
    close(qdd, Minv @ (model.S.T @ tau - h + J.T @ lam_ref), rtol=1e-8, atol_scale=ascale)

    # Newton for the whole robot: m (com_acc + [0, g]) = lambda.
    com_acc = ref.com_jacobian(p, q) @ qdd + ref.com_dj_v(p, q, v)
    close(p.total_mass * (com_acc + np.array([0.0, p.gravity])), lam, rtol=1e-8,
          atol_scale=fscale)  # fmt: skip

    # Euler about the COM: dL/dt = (r_foot - r_com) x lambda (gravity has no moment there).
    dt = 1e-6

    def momentum(s):
        return ref.angular_momentum_about(p, q + s * v, v + s * qdd, ref.com(p, q + s * v))

    dL = (momentum(dt) - momentum(-dt)) / (2 * dt)
    moment = ref.cross2(ref.foot(p, q, leg) - ref.com(p, q), lam)
    assert dL == pytest.approx(moment, rel=1e-5, abs=1e-6 * fscale)


@pytest.mark.parametrize("name", ["paper", "custom"])
@pytest.mark.parametrize("leg", [0, 1])
def test_stance_constraint_drift_and_power(name, leg):
    """Integrated stance with a PD joint hold: the foot stays put to < 1e-6 m and
    the energy changes by exactly the work of the joint torques (the contact does none)."""
    r, p = robot(name), PARAMS[name]
    q0 = standing_configuration(p, hip_height=0.85, leg_length=0.85, pitch=0.05)
    q0[3:] += np.array([0.05, -0.05, 0.3, -0.2]) * (1 if leg == 0 else -1)
    # Put the stance foot at the origin and start with a velocity that keeps it still.
    q0[:2] -= r.foot_position(q0, leg)
    J0 = r.foot_jacobian(q0, leg)
    v0 = np.linalg.svd(J0)[2][2:].T @ np.array([0.8, -0.5, 1.2, 0.3, -0.7])
    foot0 = r.foot_position(q0, leg)
    kp, kd = 800.0, 40.0

    def torque(q, v):
        return -kp * (q[3:] - q0[3:]) - kd * v[3:]

    def rhs(_t, s):
        q, v = s[:7], s[7:14]
        t = r.terms(q, v)
        M, h, J, dJv = t.M, t.h, t.Jfeet[leg], t.dJfeet_v[leg]
        tau = torque(q, v)
        qdd, _ = stance_acceleration(M, h, J, dJv, tau)
        return np.concatenate([v, qdd, [tau @ v[3:]]])

    t_end = 0.3
    sol = solve_ivp(rhs, (0.0, t_end), np.concatenate([q0, v0, [0.0]]), method="DOP853",
                    rtol=1e-10, atol=1e-12, t_eval=np.linspace(0.0, t_end, 31))  # fmt: skip
    assert sol.success, sol.message
    e0 = r.energy(q0, v0)
    ke0 = ref.kinetic(p, q0, v0)
    for s in sol.y.T:
        q, v, work = s[:7], s[7:14], s[14]
        assert np.linalg.norm(r.foot_position(q, leg) - foot0) < 1e-6
        assert np.linalg.norm(r.foot_jacobian(q, leg) @ v) < 1e-6
        assert r.energy(q, v) - e0 == pytest.approx(work, abs=1e-8 * max(ke0, 1.0))
    # The robot really moved (it sags and rocks on its stance foot).
    assert np.ptp(sol.y[1]) > 1e-3
    assert np.ptp(sol.y[2]) > 1e-3


@pytest.mark.parametrize("name", ["paper", "custom"])
@SETTINGS
@given(q=configurations(), v=velocities(), tau=torques())
def test_compiled_accelerations_and_impact_match_the_numpy_kkt_solvers(name, q, v, tau):
    p, r = PARAMS[name], robot(name)
    tab = kernel.tables(p)
    t = r.terms(q, v)
    M, h = t.M, t.h
    qdd, lam = dynamics.accel(q, v, tau, -1, tab)
    close(qdd, np.linalg.solve(M, np.concatenate([np.zeros(3), tau]) - h), rtol=1e-9)
    assert np.all(lam == 0.0)
    for leg in (0, 1):
        J, dJv = t.Jfeet[leg], t.dJfeet_v[leg]
        want_qdd, want_lam = stance_acceleration(M, h, J, dJv, tau)
        qdd, lam = dynamics.accel(q, v, tau, leg, tab)
        close(qdd, want_qdd, rtol=1e-8)
        close(lam, want_lam, rtol=1e-8)
        vp, imp = dynamics.impact(q, v, leg, tab)
        want_vp, want_imp = impact_map(M, J, v)
        close(vp, want_vp, rtol=1e-9)
        close(imp, want_imp, rtol=1e-9)


@SETTINGS
@given(q=configurations(), v=velocities(), tau=torques())
def test_plants_agree_on_steps_and_events(q, v, tau):
    r = robot("paper")
    a, b = BipedDynamics(r, "compiled"), BipedDynamics(r, "pinocchio")
    for mode in (-1, 0, 1):
        close(np.concatenate(a.rk4(q, v, 1e-3, tau, mode)),
              np.concatenate(b.rk4(q, v, 1e-3, tau, mode)), rtol=1e-10)  # fmt: skip
        close(a.events(q, v, tau, mode), b.events(q, v, tau, mode), rtol=1e-8)
        close(a.accel(q, v, tau, mode)[0], b.accel(q, v, tau, mode)[0], rtol=1e-8)
    close(a.feet(q), b.feet(q), rtol=1e-12, atol_scale=1.0)
    close(a.com(q, v), b.com(q, v), rtol=1e-12, atol_scale=1.0)
    close(a.impact(q, v, 0), b.impact(q, v, 0), rtol=1e-9)


@SETTINGS
@given(q=configurations(), v=velocities())
def test_osc_affine_is_the_task_acceleration(q, v):
    """``wdd = A tau + b`` equals ``Jw qdd + Jdot_w v`` of the true (constrained) dynamics."""
    p = PARAMS["paper"]
    tab = kernel.tables(p)
    t = Terms(*kernel.all_terms(q, v, tab))
    Jw = np.vstack([t.Jcom - t.Jfeet[0], t.Jcom - t.Jfeet[1]])
    dJw = np.concatenate([t.dJcom_v - t.dJfeet_v[0], t.dJcom_v - t.dJfeet_v[1]])
    tau = np.array([3.0, -20.0, 7.0, 11.0])
    for mode in (-1, 0, 1):
        A, b = osc_affine(t.M, t.h, Jw, dJw, t.Jfeet, t.dJfeet_v, mode)
        qdd, _ = dynamics.accel(q, v, tau, mode, tab)
        close(A @ tau + b, Jw @ qdd + dJw, rtol=1e-7)


def test_backends_give_the_same_closed_loop_run():
    """Two strides at 2 m/s with Pinocchio and with the compiled plant and controller terms."""
    robot_ = PlanarBiped()
    runs = []
    for dyn in ("compiled", "pinocchio"):
        ctrl = default_controller(robot_, [ApexState(0.8, 2.0)] * 3, dynamics=dyn)
        q0, v0 = initial_state(robot_, ApexState(0.8, 2.0))
        runs.append(simulate(robot_, ctrl, q0, v0, 1.2, options=SimOptions(dynamics=dyn)))
    a, b = runs
    assert a.failure is None and b.failure is None
    ev_a = [(k, leg) for _, k, leg in a.events if k != "apex"]
    ev_b = [(k, leg) for _, k, leg in b.events if k != "apex"]
    assert ev_a == ev_b and len(ev_a) >= 4
    np.testing.assert_allclose([e[0] for e in a.events if e[1] != "apex"],
                               [e[0] for e in b.events if e[1] != "apex"], atol=1e-9)  # fmt: skip
    assert a.q.shape == b.q.shape
    np.testing.assert_allclose(a.q, b.q, atol=1e-7)


def test_bad_backend_names():
    with pytest.raises(InvalidParameter, match="dynamics"):
        SimOptions(dynamics="mujoco")
    with pytest.raises(InvalidParameter, match="dynamics"):
        default_controller(PlanarBiped(), [ApexState(0.8, 1.0)], dynamics="fast")

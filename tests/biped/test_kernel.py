"""The compiled closed-form dynamics (runlab.biped.kernel) against the hand-written
reference, Pinocchio, and the numpy contact solvers; the two simulator backends agree."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

from runlab.biped import PlanarBiped, kernel
from runlab.biped.contact import impact_map, stance_acceleration
from runlab.biped.controller import SlipEmbeddingController, initial_state
from runlab.biped.simulate import CompiledPlant, PinocchioPlant, SimOptions, simulate
from runlab.errors import InvalidParameter
from runlab.slip import ApexState

from .helpers import (
    PARAM_IDS,
    PARAMS,
    check_terms,
    close,
    configurations,
    robot,
    torques,
    velocities,
)

SETTINGS = settings(derandomize=True, max_examples=30, deadline=None)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_compiled_terms_match_reference_and_pinocchio(name, q, v):
    p = PARAMS[name]
    t = kernel.CompiledDynamics(p).terms(q, v)
    pin_t = robot(name).terms(q, v)
    scale = 1.0 + float(v @ v)
    check_terms(t, p, q, v)
    for key, val in pin_t.items():
        close(t[key], val, rtol=1e-11, atol_scale=scale)
    tab = kernel.tables(p)
    close(kernel.feet(q, tab), t["feet"], rtol=1e-12, atol_scale=1.0)
    close(kernel.com_velocity(q, v, tab), t["vcom"], rtol=1e-12, atol_scale=scale)


@pytest.mark.parametrize("name", ["paper", "custom"])
@SETTINGS
@given(q=configurations(), v=velocities(), tau=torques())
def test_compiled_accelerations_and_impact_match_numpy_solvers(name, q, v, tau):
    p, r = PARAMS[name], robot(name)
    tab = kernel.tables(p)
    M, h, _, _ = r.dynamics_terms(q, v, None)
    qdd, lam, _ = kernel.accel(q, v, tau, -1, tab)
    close(qdd, np.linalg.solve(M, np.concatenate([np.zeros(3), tau]) - h), rtol=1e-9)
    assert np.all(lam == 0.0)
    for leg in (0, 1):
        M, h, J, dJv = r.dynamics_terms(q, v, leg)
        want_qdd, want_lam = stance_acceleration(M, h, J, dJv, tau)
        qdd, lam, _ = kernel.accel(q, v, tau, leg, tab)
        close(qdd, want_qdd, rtol=1e-8)
        close(lam, want_lam, rtol=1e-8)
        vp, imp = kernel.impact(q, v, leg, tab)
        want_vp, want_imp = impact_map(M, J, v)
        close(vp, want_vp, rtol=1e-9)
        close(imp, want_imp, rtol=1e-9)


@SETTINGS
@given(q=configurations(), v=velocities(), tau=torques())
def test_plants_agree_on_steps_and_events(q, v, tau):
    r = robot("paper")
    a, b = CompiledPlant(r), PinocchioPlant(r)
    for mode in (-1, 0, 1):
        close(np.concatenate(a.rk4(q, v, 1e-3, tau, mode)),
              np.concatenate(b.rk4(q, v, 1e-3, tau, mode)), rtol=1e-10)  # fmt: skip
        close(a.events(q, v, tau, mode), b.events(q, v, tau, mode), rtol=1e-8)
    close(a.feet(q), b.feet(q), rtol=1e-12, atol_scale=1.0)


@SETTINGS
@given(q=configurations(), v=velocities())
def test_osc_affine_is_the_task_acceleration(q, v):
    """``wdd = A tau + b`` equals ``Jw qdd + Jdot_w v`` of the true (constrained) dynamics."""
    p = PARAMS["paper"]
    tab = kernel.tables(p)
    t = kernel.CompiledDynamics(p).terms(q, v)
    Jw = np.vstack([t["Jcom"] - t["Jfeet"][0], t["Jcom"] - t["Jfeet"][1]])
    dJw = np.concatenate([t["dJcom_v"] - t["dJfeet_v"][0], t["dJcom_v"] - t["dJfeet_v"][1]])
    tau = np.array([3.0, -20.0, 7.0, 11.0])
    for mode in (-1, 0, 1):
        A, b = kernel.osc_affine(t["M"], t["h"], Jw, dJw, t["Jfeet"], t["dJfeet_v"], mode)
        qdd, _, _ = kernel.accel(q, v, tau, mode, tab)
        close(A @ tau + b, Jw @ qdd + dJw, rtol=1e-7)


def test_backends_give_the_same_closed_loop_run():
    """Two strides at 2 m/s with Pinocchio and with the compiled plant and controller terms."""
    robot_ = PlanarBiped()
    runs = []
    for dyn in ("compiled", "pinocchio"):
        ctrl = SlipEmbeddingController(robot_, [ApexState(0.8, 2.0)] * 3, dynamics=dyn)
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
        SlipEmbeddingController(PlanarBiped(), [ApexState(0.8, 1.0)], dynamics="fast")

"""The point-mass plant: ballistic flight, the touchdown guard, Eq. (29), RK4, disturbances."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from runlab.bid.plant import (
    COM_BELOW_FLOOR,
    NON_FINITE_STATE,
    ConstantForce,
    WindowForce,
    applied_leg_force,
    flight_advance,
    sample_force,
    stance_rk4,
    state_status,
    touchdown_within,
)
from runlab.errors import InvalidParameter

finite = dict(allow_nan=False, allow_infinity=False)
M, G = 50.0, 9.81
vec3 = st.tuples(*[st.floats(-5.0, 5.0, **finite)] * 3)


@settings(derandomize=True, max_examples=100, deadline=None)
@given(pos=vec3, vel=vec3, f=st.tuples(*[st.floats(-2000.0, 2000.0, **finite)] * 3),
       h=st.floats(0.0, 2.0, **finite))  # fmt: skip
def test_flight_is_the_closed_form_parabola(pos, vel, f, h):
    """Eqs. (3)-(4) with the external force: x(h) = x0 + v0 h + a h^2 / 2, v(h) = v0 + a h."""
    s = np.array([*pos, *vel])
    flight_advance(s, h, np.array(f), M, G)
    a = np.array(f) / M - np.array([0.0, 0.0, G])
    want = np.concatenate([np.array(pos) + np.array(vel) * h + 0.5 * a * h * h,
                           np.array(vel) + a * h])  # fmt: skip
    np.testing.assert_allclose(s, want, rtol=1e-12, atol=1e-11)


def _first_crossing(z, vz, az, z_td, h, n=200_001):
    """Brute force: the first grid time in [0, h] at which the CoM is at or below ``z_td``
    while descending, or None."""
    tau = np.linspace(0.0, h, n)
    zz = z + vz * tau + 0.5 * az * tau * tau
    hit = (zz <= z_td) & (vz + az * tau < 0.0)
    return tau[np.argmax(hit)] if hit.any() else None


@settings(derandomize=True, max_examples=150, deadline=None)
@given(z=st.floats(0.5, 1.5, **finite), vz=st.floats(-4.0, 4.0, **finite),
       az=st.sampled_from([-G, -G - 20.0, -G + 5.0, -2.0, 0.0, 3.0]),
       z_td=st.floats(0.6, 1.2, **finite), h=st.floats(1e-3, 1.0, **finite))  # fmt: skip
def test_touchdown_within_agrees_with_a_brute_force_scan(z, vz, az, z_td, h):
    # The guard reports crossings from above. A CoM that is below z_td and not yet
    # descending (or whose apex just touches z_td) is reported only at the next step, at 0:
    # those cases are checked in test_touchdown_within_special_cases.
    assume(not (z <= z_td and vz >= 0.0))
    assume(vz * vz - 2.0 * az * (z - z_td) != 0.0)
    tau = touchdown_within(z, vz, az, z_td, h)
    scan = _first_crossing(z, vz, az, z_td, h)
    step = h / 200_000
    if scan is None:
        # no grid point crossed; only a crossing inside the last grid cell could be missed
        assert tau < 0.0 or tau > h - step
        return
    assert 0.0 <= tau <= h
    assert scan - step <= tau <= scan + 1e-15
    assert z + vz * tau + 0.5 * az * tau * tau == pytest.approx(z_td, abs=1e-9) or tau == 0.0


def test_touchdown_within_special_cases():
    assert touchdown_within(0.9, -1.0, -G, 1.0, 0.01) == 0.0  # already below and descending
    assert touchdown_within(0.9, 1.0, -G, 1.0, 0.01) == -1.0  # below but rising, no crossing
    assert touchdown_within(1.2, -1.0, 0.0, 1.0, 1.0) == pytest.approx(0.2)  # no net force
    assert touchdown_within(1.2, 0.0, 0.0, 1.0, 1.0) == -1.0
    assert touchdown_within(1.1, 0.0, -G, 1.0, 0.1) == -1.0  # the crossing lies after h
    # below z_td at the apex: not reported in this step, but at 0 in the next (descending)
    assert touchdown_within(0.9, 0.5, -G, 1.0, 0.2) == -1.0
    s = np.array([0.0, 0.0, 0.9, 0.0, 0.0, 0.5])
    flight_advance(s, 0.2, np.zeros(3), M, G)
    assert s[5] < 0.0 and touchdown_within(s[2], s[5], -G, 1.0, 0.2) == 0.0


@settings(derandomize=True, max_examples=200, deadline=None)
@given(com=vec3, foot=vec3, f=st.tuples(*[st.floats(-3000.0, 3000.0, **finite)] * 3))
def test_projection_is_along_the_leg_and_only_pushes(com, foot, f):
    """Eq. (29): F = u u^T F_des with u from the CoM to the foot, and zero if it would pull."""
    u = np.array(foot) - np.array(com)
    if np.linalg.norm(u) < 1e-6:
        return
    u /= np.linalg.norm(u)
    got = np.array(applied_leg_force(*f, *com, np.array(foot), True))
    along = u @ np.array(f)
    if along < 0.0:  # pushes the CoM away from the foot: the projection itself
        np.testing.assert_allclose(got, along * u, atol=1e-9)
    else:  # would pull toward the foot
        np.testing.assert_array_equal(got, 0.0)
    assert np.linalg.norm(np.cross(got, u)) <= 1e-9 * max(np.linalg.norm(f), 1.0)
    assert got @ u <= 0.0
    assert np.linalg.norm(got) <= np.linalg.norm(f) * (1 + 1e-12)


def test_projection_off_and_degenerate_leg():
    f = (10.0, -20.0, 700.0)
    assert applied_leg_force(*f, 0.0, 0.0, 1.0, np.zeros(3), False) == f
    assert applied_leg_force(*f, 0.0, 0.0, 0.0, np.zeros(3), True) == (0.0, 0.0, 0.0)
    # a vertical leg under the CoM passes only the vertical component
    got = applied_leg_force(*f, 0.0, 0.0, 1.0, np.zeros(3), True)
    np.testing.assert_allclose(got, (0.0, 0.0, 700.0), atol=1e-12)


def _force_profile(t):
    """A time-varying commanded leg force [N], like Eq. (28)'s polynomial."""
    return np.array([80.0 * t - 400.0 * t * t, -30.0 + 200.0 * t, 1500.0 - 3000.0 * t * t])


def _rk4_run(h, T, s0, foot, fext, projection):
    s = s0.copy()
    work = np.zeros((5, 6))
    t = 0.0
    for _ in range(round(T / h)):
        f_leg = np.array([_force_profile(t), _force_profile(t + 0.5 * h), _force_profile(t + h)])
        stance_rk4(s, h, f_leg, foot, fext, M, G, projection, work)
        t += h
    return s


def test_stance_rk4_converges_at_fourth_order_to_the_ode():
    s0 = np.array([-0.2, 0.05, 1.0, 2.0, 0.1, -1.4])
    foot, fext, T = np.array([0.05, 0.0, 0.0]), np.array([20.0, -50.0, 0.0]), 0.15

    def rhs(t, s):
        f = applied_leg_force(*_force_profile(t), s[0], s[1], s[2], foot, True)
        return [*s[3:], *((np.array(f) + fext) / M - np.array([0.0, 0.0, G]))]

    ref = solve_ivp(rhs, (0.0, T), s0, method="DOP853", rtol=1e-13, atol=1e-13).y[:, -1]
    errs = [np.abs(_rk4_run(h, T, s0, foot, fext, True) - ref).max() for h in (0.01, 0.005)]
    assert errs[1] < 1e-7
    assert 10.0 < errs[0] / errs[1] < 22.0  # 2^4 = 16


def test_stance_rk4_is_exact_for_a_constant_force():
    """Without projection and with a constant force the motion is a parabola; RK4 is exact."""
    s = np.array([0.0, 0.0, 1.0, 1.0, 0.5, -1.0])
    f = np.array([100.0, -50.0, 900.0])
    stance_rk4(s, 0.05, np.tile(f, (3, 1)), np.zeros(3), np.zeros(3), M, G, False,
               np.zeros((5, 6)))  # fmt: skip
    a = f / M - np.array([0.0, 0.0, G])
    want = np.concatenate([[0.0, 0.0, 1.0] + np.array([1.0, 0.5, -1.0]) * 0.05 + 0.5 * a * 0.05**2,
                           np.array([1.0, 0.5, -1.0]) + a * 0.05])  # fmt: skip
    np.testing.assert_allclose(s, want, rtol=1e-13, atol=1e-14)


def test_state_status():
    assert state_status(np.array([0.0, 0.0, 0.5, 0.0, 0.0, 0.0]), 0.0) == 0
    assert state_status(np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), 0.0) == COM_BELOW_FLOOR
    assert state_status(np.array([0.0, 0.0, 0.4, 0.0, 0.0, 0.0]), 0.5) == COM_BELOW_FLOOR
    assert state_status(np.array([0.0, 0.0, 0.5, math.nan, 0.0, 0.0]), 0.0) == NON_FINITE_STATE
    assert state_status(np.array([0.0, 0.0, -1.0, math.inf, 0.0, 0.0]), 0.0) == NON_FINITE_STATE


def test_external_forces_at_the_ticks():
    t = np.arange(11) * 0.1
    np.testing.assert_array_equal(sample_force(None, t), np.zeros((11, 3)))
    np.testing.assert_array_equal(sample_force((1.0, 2.0, 3.0), t), np.tile([1, 2, 3], (11, 1)))
    np.testing.assert_array_equal(sample_force(ConstantForce((0.0, -5.0, 0.0)), t),
                                  np.tile([0, -5, 0], (11, 1)))  # fmt: skip
    w = WindowForce((0.0, 0.0, -50.0), 0.3, 0.6)
    got = sample_force(w, t)
    on = (t >= 0.3) & (t < 0.6)
    assert on.sum() == 3
    np.testing.assert_array_equal(got[on], np.tile([0, 0, -50], (3, 1)))
    np.testing.assert_array_equal(got[~on], 0.0)
    np.testing.assert_array_equal(got, [w(float(ti)) for ti in t])  # same as calling it
    np.testing.assert_array_equal(sample_force(lambda s: (s, 0.0, -s), t)[:, 0], t)
    for bad in ((1.0, 2.0), (0.0, math.nan, 0.0), lambda s: (0.0, 0.0)):
        with pytest.raises(InvalidParameter, match="external_force"):
            sample_force(bad, t)

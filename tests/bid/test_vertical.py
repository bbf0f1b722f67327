"""Vertical plan, Eqs. (8)-(17), and flight prediction, Eqs. (5)-(7)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from runlab.bid import BIDParams, plan_vertical
from runlab.bid.flight import predict_touchdown, time_to_touchdown, touchdown_height
from runlab.bid.vertical import vertical_boundary_matrix

from .reference import rows

CASES = [(1.0, -1.4, 0.0), (0.95, -2.5, 0.0), (1.0, -0.3, 0.2), (0.7, -4.0, -0.1)]


def apex_after(p, pz):
    pos, vel, _ = rows(p.T_s, 4)
    z, zd = pos @ pz, vel @ pz
    return z + zd**2 / (2 * p.g), zd


def test_public_api_example():
    p = BIDParams()
    pz = plan_vertical(p, z_td=1.0, zdot_td=-1.4, z_floor=0.0)
    assert pz.shape == (5,)


@pytest.mark.parametrize("z_td,zdot_td,z_floor", CASES)
def test_four_linear_conditions_and_apex(z_td, zdot_td, z_floor):
    p = BIDParams()
    pz = plan_vertical(p, z_td, zdot_td, z_floor)
    p0, v0, a0 = rows(0.0, 4)
    _, _, aT = rows(p.T_s, 4)
    np.testing.assert_allclose([p0 @ pz, v0 @ pz, a0 @ pz, aT @ pz],
                               [z_td, zdot_td, -p.g, -p.g], atol=1e-9)  # fmt: skip
    apex, zd_to = apex_after(p, pz)
    assert apex == pytest.approx(z_floor + p.dz_apex, abs=1e-9)
    assert zd_to > 0


@pytest.mark.parametrize("z_td,zdot_td,z_floor", CASES)
def test_closed_form_17_equals_numerical_root_of_16(z_td, zdot_td, z_floor):
    """Eq. (16) built literally from (10) and (11), solved numerically."""
    p = BIDParams()
    T, g = p.T_s, p.g
    B = np.array([rows(0.0, 4)[0], rows(0.0, 4)[1], rows(0.0, 4)[2], rows(T, 4)[2]])
    np.testing.assert_allclose(B, vertical_boundary_matrix(T))
    b = np.array([z_td, zdot_td, -g, -g])
    p0 = B.T @ np.linalg.solve(B @ B.T, b)  # Eq. (10)
    r = np.append(-np.linalg.solve(B[:, :4], B[:, 4]), 1.0)  # Eq. (11)
    np.testing.assert_allclose(B @ r, 0.0, atol=1e-12)
    pos, vel, _ = rows(T, 4)
    za = z_floor + p.dz_apex

    def residual(s):  # Eqs. (12)-(14) with (9): z_apex(p~) - z_apex,des
        q = p0 + r * s
        return pos @ q + (vel @ q) ** 2 / (2 * g) - za

    # the root with the positive take-off velocity: zdot_TO decreases with p~ (vel @ r < 0),
    # so bracket from far below up to the vertex of the quadratic.
    vertex = -(pos @ r + (vel @ p0) * (vel @ r) / g) / ((vel @ r) ** 2 / g)
    s_num = brentq(residual, vertex - 1e6, vertex, xtol=1e-14, rtol=1e-15)
    assert vel @ (p0 + r * s_num) > 0
    pz = plan_vertical(p, z_td, zdot_td, z_floor)
    np.testing.assert_allclose(pz, p0 + r * s_num, rtol=1e-9, atol=1e-8)
    # Eq. (17) is the quartic coefficient: p~ of the pseudo-inverse form is shifted by p0[4].
    c17 = (2 * zdot_td - g * T - np.sqrt(g * (g * T**2 - 4 * zdot_td * T + 8 * (za - z_td)))) / (
        4 * T**3)  # fmt: skip
    assert s_num + p0[4] == pytest.approx(c17, rel=1e-9)


def test_flight_prediction_matches_ballistic_integration():
    p = BIDParams()
    for z, zd in [(1.3, 0.5), (1.1, 0.0), (1.05, -0.4), (1.0, 1.2)]:
        z_td, dt, zd_td = predict_touchdown(z, zd, 0.0, p.dz_TD, p.d_apex_TD_min, p.g)
        assert z_td == pytest.approx(min(p.dz_TD, z + zd**2 / (2 * p.g) - p.d_apex_TD_min))
        assert z + zd * dt - 0.5 * p.g * dt**2 == pytest.approx(z_td, abs=1e-12)
        assert zd_td == pytest.approx(zd - p.g * dt) and zd_td <= 0
    # Eq. (7) lowers the touchdown height below a low apex
    assert touchdown_height(0.8, 0.0, 0.0, 1.0, 0.05, 9.81) == pytest.approx(0.75)
    assert time_to_touchdown(1.1, 0.0, 1.0, 9.81) == pytest.approx(np.sqrt(0.2 / 9.81))

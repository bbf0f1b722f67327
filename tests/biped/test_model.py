"""PlanarBiped (Pinocchio) against the hand-written reference model and finite differences.

The reference (:mod:`.biped_reference`) shares no code with :mod:`runlab.biped.model`: it
writes the nine bodies' COM positions, Jacobians and angular-velocity rows out by hand from
the spec (issue 3, section 1), builds ``M = sum m J_c^T J_c + I J_w^T J_w``, and gets
``C v`` and ``G`` from complex-step derivatives of its own ``M`` and potential energy.
Jacobians and ``Jdot v`` are also checked against central finite differences of the
robot's own functions.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings

from runlab.biped import BipedParams, PlanarBiped, standing_configuration
from support import biped_reference as ref
from support.biped_helpers import (
    PARAM_IDS,
    PARAMS,
    check_terms,
    close,
    configurations,
    robot,
    velocities,
)

SETTINGS = settings(derandomize=True, max_examples=30, deadline=None)
FD_H = 1e-6


def central_fd(f, q: np.ndarray, h: float = FD_H) -> np.ndarray:
    """Central finite-difference Jacobian of ``f`` at ``q``, shape (len(f(q)), len(q))."""
    cols = []
    for k in range(q.size):
        dq = np.zeros_like(q)
        dq[k] = h
        cols.append((np.asarray(f(q + dq)) - np.asarray(f(q - dq))) / (2 * h))
    return np.stack(cols, axis=-1)


def fd_along(f, q: np.ndarray, v: np.ndarray, h: float = FD_H) -> np.ndarray:
    """``d/dt f(q + v t)`` at ``t = 0`` by central differences."""
    return (np.asarray(f(q + h * v)) - np.asarray(f(q - h * v))) / (2 * h)


# --- the reference itself ---------------------------------------------------------------------


@SETTINGS
@given(q=configurations(), v=velocities())
def test_reference_jacobians_are_derivatives_of_its_positions(q, v):
    """Self-check of the reference: analytic J_c and Jdot v are derivatives of the COMs."""
    p = PARAMS["custom"]
    h = ref.CSTEP
    bs = ref.bodies(p, q)
    for k in range(ref.NQ):
        dq = 1j * h * ref.unit(k)
        for b, bc in zip(bs, ref.bodies(p, q + dq), strict=True):
            close(bc.com.imag / h, b.jac[:, k], rtol=1e-13)
    # d/dt (J(q + v t) v) by the complex step along v.
    for b, bc in zip(bs, ref.bodies(p, q + 1j * h * v), strict=True):
        close((bc.jac @ v).imag / h, b.dj_v(v), rtol=1e-12)
    for leg in (0, 1):
        close(
            np.stack([ref.foot(p, q + 1j * h * ref.unit(k), leg).imag / h for k in range(7)], 1),
            ref.foot_jacobian(p, q, leg),
            rtol=1e-13,
        )
    # A leg's two lower links end at the same point: the parallelogram closes at the foot.
    for leg in (0, 1):
        lower_a, lower_b = bs[1 + 4 * leg + 1], bs[1 + 4 * leg + 3]
        tip_a = lower_a.com + p.link_length / 2 * ref.e(q[2] + q[ref.LEGS[leg][1]])
        tip_b = lower_b.com + p.link_length / 2 * ref.e(q[2] + q[ref.LEGS[leg][0]])
        close(tip_a, ref.foot(p, q, leg), rtol=1e-14)
        close(tip_b, ref.foot(p, q, leg), rtol=1e-14)


# --- dynamics ---------------------------------------------------------------------------------


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations())
def test_mass_matrix_matches_sum_over_bodies(name, q):
    M = robot(name).mass_matrix(q)
    assert M.shape == (7, 7)
    close(M, ref.mass_matrix(PARAMS[name], q), rtol=1e-9)
    close(M, M.T, rtol=1e-12)
    assert np.linalg.eigvalsh(M).min() > 0.0


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_bias_forces_match_christoffel_and_potential(name, q, v):
    """``h = C(q, v) v + G(q)`` with ``C v = Mdot v - 1/2 d/dq (v^T M v)`` and ``G = dV/dq``."""
    p = PARAMS[name]
    h = robot(name).bias_forces(q, v)
    assert h.shape == (7,)
    close(h, ref.bias(p, q, v), rtol=1e-9)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations())
def test_gravity_forces_are_potential_gradient(name, q):
    r, p = robot(name), PARAMS[name]
    g = r.gravity_forces(q)
    assert g.shape == (7,)
    close(g, ref.gravity_vector(p, q), rtol=1e-9)
    close(g, r.bias_forces(q, np.zeros(7)), rtol=1e-12)
    # Only y feels gravity among the base coordinates: G_x = 0, G_y = m g.
    assert abs(g[0]) <= 1e-9 * p.total_mass * p.gravity
    assert g[1] == pytest.approx(p.total_mass * p.gravity, rel=1e-12)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_velocity_quadratic_part_scales_with_v_squared(name, q, v):
    """``h(q, v) - G(q)`` is quadratic in ``v``."""
    r = robot(name)
    g = r.gravity_forces(q)
    c1 = r.bias_forces(q, v) - g
    c3 = r.bias_forces(q, 3.0 * v) - g
    close(c3, 9.0 * c1, rtol=1e-9, atol_scale=max(1.0, float(np.abs(c3).max())))


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_energy_is_kinetic_plus_potential(name, q, v):
    p = PARAMS[name]
    expected = ref.kinetic(p, q, v) + float(ref.potential(p, q))
    assert robot(name).energy(q, v) == pytest.approx(expected, rel=1e-9, abs=1e-9)


# --- kinematics -------------------------------------------------------------------------------


@pytest.mark.parametrize("name", PARAM_IDS)
def test_total_mass(name):
    p = PARAMS[name]
    assert robot(name).total_mass == pytest.approx(p.trunk_mass + 8 * p.link_mass, rel=1e-15)
    assert robot(name).total_mass == pytest.approx(ref.total_mass(p), rel=1e-15)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations())
def test_com_and_feet_match_hand_formulas(name, q):
    r, p = robot(name), PARAMS[name]
    c = r.com(q)
    assert c.shape == (2,)
    close(c, ref.com(p, q), rtol=1e-12, atol_scale=1.0)
    for leg in (0, 1):
        f = r.foot_position(q, leg)
        assert f.shape == (2,)
        close(f, ref.foot(p, q, leg), rtol=1e-12, atol_scale=1.0)


def test_feet_written_out_for_one_configuration():
    """One state by hand with the spec's formula ``foot = hip + d_l (e(th+a) + e(th+b))``."""
    r = robot("paper")
    q = np.array([0.3, 1.1, 0.2, -1.0, -2.4, 0.4, -0.9])
    for (ia, ib), leg in (((3, 4), 0), ((5, 6), 1)):
        ta, tb = q[2] + q[ia], q[2] + q[ib]
        expected = [
            0.3 + 0.5 * (math.cos(ta) + math.cos(tb)),
            1.1 + 0.5 * (math.sin(ta) + math.sin(tb)),
        ]
        close(r.foot_position(q, leg), expected, rtol=1e-14, atol_scale=1.0)
    # Trunk COM at hip + d_b [-sin th, cos th]; with zero-mass-like links it dominates COM.
    m_b, m_l, d, db = 60.0, 0.5, 0.5, 0.15
    hip = q[:2]
    trunk = hip + db * np.array([-math.sin(q[2]), math.cos(q[2])])
    links = []
    for ia, ib in ((3, 4), (5, 6)):
        ea = np.array([math.cos(q[2] + q[ia]), math.sin(q[2] + q[ia])])
        eb = np.array([math.cos(q[2] + q[ib]), math.sin(q[2] + q[ib])])
        links += [hip + d / 2 * ea, hip + d * ea + d / 2 * eb,
                  hip + d / 2 * eb, hip + d * eb + d / 2 * ea]  # fmt: skip
    expected_com = (m_b * trunk + m_l * sum(links)) / (m_b + 8 * m_l)
    close(r.com(q), expected_com, rtol=1e-14, atol_scale=1.0)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_com_velocity_is_com_jacobian_times_v(name, q, v):
    r, p = robot(name), PARAMS[name]
    vc = r.com_velocity(q, v)
    assert vc.shape == (2,)
    close(vc, r.com_jacobian(q) @ v, rtol=1e-12, atol_scale=float(np.abs(v).max()))
    close(vc, ref.linear_momentum(p, q, v) / p.total_mass, rtol=1e-12,
          atol_scale=float(np.abs(v).max()))  # fmt: skip


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations())
def test_jacobians_match_finite_differences(name, q):
    r, p = robot(name), PARAMS[name]
    Jc = r.com_jacobian(q)
    assert Jc.shape == (2, 7)
    close(Jc, central_fd(r.com, q), rtol=1e-8, atol_scale=1.0)
    close(Jc, ref.com_jacobian(p, q), rtol=1e-12, atol_scale=1.0)
    for leg in (0, 1):
        Jf = r.foot_jacobian(q, leg)
        assert Jf.shape == (2, 7)
        close(Jf, central_fd(lambda x, leg=leg: r.foot_position(x, leg), q), rtol=1e-8,
              atol_scale=1.0)  # fmt: skip
        close(Jf, ref.foot_jacobian(p, q, leg), rtol=1e-12, atol_scale=1.0)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_jacobian_dot_v_matches_finite_differences(name, q, v):
    """``Jdot v = d/dt (J(q + v t) v)``, by central differences of the robot's own J."""
    r, p = robot(name), PARAMS[name]
    scale = 1.0 + float(v @ v)
    a = r.com_jacobian_dot_v(q, v)
    assert a.shape == (2,)
    close(a, fd_along(lambda x: r.com_jacobian(x) @ v, q, v), rtol=1e-7, atol_scale=scale)
    close(a, ref.com_dj_v(p, q, v), rtol=1e-11, atol_scale=scale)
    for leg in (0, 1):
        af = r.foot_jacobian_dot_v(q, v, leg)
        assert af.shape == (2,)
        fd = fd_along(lambda x, leg=leg: r.foot_jacobian(x, leg) @ v, q, v)
        close(af, fd, rtol=1e-7, atol_scale=scale)
        close(af, ref.foot_dj_v(p, q, v, leg), rtol=1e-11, atol_scale=scale)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_centroidal_angular_momentum_matches_sum_over_bodies(name, q, v):
    r, p = robot(name), PARAMS[name]
    L = r.centroidal_angular_momentum(q, v)
    assert isinstance(L, float)
    expected = ref.angular_momentum_about(p, q, v, ref.com(p, q))
    scale = 1.0 + p.total_mass * float(np.abs(v).max())
    assert L == pytest.approx(expected, rel=1e-10, abs=1e-10 * scale)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_terms_bundle_matches_reference(name, q, v):
    """The one-pass bundle (``terms``) agrees with the reference model and with the API."""
    r, p = robot(name), PARAMS[name]
    t = r.terms(q, v)
    check_terms(t, p, q, v)
    close(t.M, r.mass_matrix(q), rtol=1e-12)
    close(t.h, r.bias_forces(q, v), rtol=1e-12)
    close(t.feet, r.feet(q), rtol=1e-12, atol_scale=1.0)
    for leg in (0, 1):
        close(t.Jfeet[leg], r.foot_jacobian(q, leg), rtol=1e-12, atol_scale=1.0)


def test_methods_do_not_alias_internal_buffers():
    """Returned arrays are copies: a later call must not change an earlier result."""
    r = robot("paper")
    q1 = np.array([0.0, 1.0, 0.1, -1.2, -2.0, -1.0, -2.2])
    q2 = q1 + 0.3
    v = np.linspace(-1, 1, 7)
    calls = {
        "mass_matrix": lambda q: r.mass_matrix(q),
        "bias_forces": lambda q: r.bias_forces(q, v),
        "com": lambda q: r.com(q),
        "com_velocity": lambda q: r.com_velocity(q, v),
        "com_jacobian": lambda q: r.com_jacobian(q),
        "com_jacobian_dot_v": lambda q: r.com_jacobian_dot_v(q, v),
        "foot_position": lambda q: r.foot_position(q, 0),
        "foot_jacobian": lambda q: r.foot_jacobian(q, 1),
        "foot_jacobian_dot_v": lambda q: r.foot_jacobian_dot_v(q, v, 0),
    }
    for name, f in calls.items():
        first = f(q1)
        kept = np.copy(first)
        f(q2)
        np.testing.assert_array_equal(first, kept, err_msg=name)


# --- standing configuration -------------------------------------------------------------------


@pytest.mark.parametrize("name", PARAM_IDS)
@pytest.mark.parametrize("frac", [0.1, 0.5, 0.9, 0.999])
@pytest.mark.parametrize("pitch", [0.0, 0.25, -0.4])
def test_standing_configuration_puts_feet_below_hip(name, frac, pitch):
    p = PARAMS[name]
    length = frac * 2 * p.link_length
    q = standing_configuration(p, hip_height=1.3, leg_length=length, x=-0.7, pitch=pitch)
    assert q.shape == (7,)
    np.testing.assert_allclose(q[:3], [-0.7, 1.3, pitch], rtol=0, atol=0)
    r = robot(name)
    for leg in (0, 1):
        close(r.foot_position(q, leg), [-0.7, 1.3 - length], rtol=1e-12, atol_scale=1.0)
        close(ref.foot(p, q, leg), [-0.7, 1.3 - length], rtol=1e-12, atol_scale=1.0)
    # The spec's form relative to the trunk: a = -pi/2 + phi - th, b = -pi/2 - phi - th.
    phi = math.acos(length / (2 * p.link_length))
    assert q[3] + pitch == pytest.approx(-math.pi / 2 + phi, abs=1e-14)
    assert q[4] + pitch == pytest.approx(-math.pi / 2 - phi, abs=1e-14)
    np.testing.assert_array_equal(q[3:5], q[5:7])


def test_standing_configuration_default_parameters():
    q = standing_configuration(BipedParams(), hip_height=0.9, leg_length=0.9)
    r = PlanarBiped()
    for leg in (0, 1):
        close(r.foot_position(q, leg), [0.0, 0.0], rtol=1e-12, atol_scale=1.0)
    # Upright trunk and symmetric legs: the COM is straight above the hip.
    assert r.com(q)[0] == pytest.approx(0.0, abs=1e-14)

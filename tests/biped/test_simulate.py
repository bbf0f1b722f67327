"""Passive flight (zero torque, Eq. 9): energy, COM parabola and centroidal angular momentum.

``M(q) qdd = -h(q, v)`` is integrated with SciPy's DOP853 at tight tolerances; the checks
use the robot's own ``energy`` and ``centroidal_angular_momentum`` and, independently, the
hand-written reference model.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from runlab.biped import standing_configuration
from support import biped_reference as ref
from support.biped_helpers import PARAMS, robot
from support.controllers import ZeroTorque
from support.kkt import flight_acceleration

T_END = 0.5
TIMES = np.linspace(0.0, T_END, 26)

CASES = {
    "paper": (
        dict(hip_height=1.0, leg_length=0.85, x=0.2, pitch=0.15),
        np.array([0.3, -0.2, 0.05, 0.4, 0.2, -0.3, 0.1]),
        np.array([2.0, 1.5, 0.8, 3.0, -2.0, -4.0, 1.0]),
    ),
    "heavy_links": (
        dict(hip_height=0.9, leg_length=0.7, pitch=-0.1),
        np.array([0.0, 0.0, 0.0, 0.6, -0.3, -0.5, 0.25]),
        np.array([-1.0, 3.0, -1.5, -2.0, 4.0, 2.5, -3.0]),
    ),
    "custom": (
        dict(hip_height=1.2, leg_length=0.6, pitch=0.3),
        np.array([0.0, 0.0, 0.1, -0.2, 0.3, 0.5, -0.4]),
        np.array([0.5, 0.0, 2.0, -1.0, -1.0, 3.0, 3.5]),
    ),
}


@pytest.fixture(scope="module", params=list(CASES))
def flight(request):
    name = request.param
    r, p = robot(name), PARAMS[name]
    pose, dq, v0 = CASES[name]
    q0 = standing_configuration(p, **pose) + dq
    zero = np.zeros(4)

    def rhs(_t, s):
        q, v = s[:7], s[7:]
        return np.concatenate([v, flight_acceleration(r.mass_matrix(q), r.bias_forces(q, v), zero)])

    sol = solve_ivp(rhs, (0.0, T_END), np.concatenate([q0, v0]), method="DOP853",
                    rtol=1e-10, atol=1e-12, t_eval=TIMES)  # fmt: skip
    assert sol.success, sol.message
    return name, sol


def test_motion_is_not_trivial(flight):
    """The legs really swing: relative joint angles move over the flight."""
    _, sol = flight
    swing = np.ptp(sol.y[3:7], axis=1)
    assert swing.min() > 0.05
    assert swing.max() > 0.5


def test_energy_is_conserved(flight):
    name, sol = flight
    r, p = robot(name), PARAMS[name]
    e = np.array([r.energy(s[:7], s[7:]) for s in sol.y.T])
    e_ref = np.array(
        [ref.kinetic(p, s[:7], s[7:]) + float(ref.potential(p, s[:7])) for s in sol.y.T]
    )
    np.testing.assert_allclose(e, e_ref, rtol=1e-12)
    assert np.max(np.abs(e - e[0])) <= 1e-8 * abs(e[0])
    # Stricter, against the kinetic energy alone (independent of the potential's datum).
    ke0 = ref.kinetic(p, sol.y[:7, 0], sol.y[7:, 0])
    assert np.max(np.abs(e - e[0])) <= 1e-8 * ke0


def test_com_follows_a_parabola(flight):
    name, sol = flight
    r, p = robot(name), PARAMS[name]
    q0, v0 = sol.y[:7, 0], sol.y[7:, 0]
    c0, vc0 = r.com(q0), r.com_velocity(q0, v0)
    g = np.array([0.0, -p.gravity])
    for t, s in zip(sol.t, sol.y.T, strict=True):
        q, v = s[:7], s[7:]
        np.testing.assert_allclose(r.com(q), c0 + vc0 * t + 0.5 * g * t**2, rtol=0, atol=1e-8)
        np.testing.assert_allclose(ref.com(p, q), c0 + vc0 * t + 0.5 * g * t**2, rtol=0,
                                   atol=1e-8)  # fmt: skip
        np.testing.assert_allclose(r.com_velocity(q, v), vc0 + g * t, rtol=0, atol=1e-8)


def test_centroidal_angular_momentum_is_constant(flight):
    name, sol = flight
    r, p = robot(name), PARAMS[name]
    L = np.array([r.centroidal_angular_momentum(s[:7], s[7:]) for s in sol.y.T])
    L_ref = np.array(
        [ref.angular_momentum_about(p, s[:7], s[7:], ref.com(p, s[:7])) for s in sol.y.T]
    )
    np.testing.assert_allclose(L, L_ref, rtol=1e-10, atol=1e-10)
    assert np.max(np.abs(L - L[0])) <= 1e-8 * max(1.0, abs(L[0]))




@pytest.mark.parametrize("dynamics", ["compiled", "pinocchio"])
def test_simulator_passive_flight_matches_a_reference_integration(dynamics):
    """``simulate`` (fixed-step RK4 at 1 kHz, either backend) with zero torque follows a
    DOP853 integration of Eq. (9), and keeps the energy and the centroidal angular momentum."""
    from runlab.biped.simulate import SimOptions, simulate

    r, p = robot("heavy_links"), PARAMS["heavy_links"]
    q0 = standing_configuration(p, hip_height=1.3, leg_length=0.7, pitch=0.05)
    q0[3:] += np.array([0.3, -0.2, -0.4, 0.1])
    v0 = np.array([1.5, 2.0, 0.6, 1.0, -0.8, -1.0, 0.6])
    t_end = 0.3
    zero = np.zeros(4)

    def rhs(_t, s):
        q, v = s[:7], s[7:]
        return np.concatenate([v, flight_acceleration(r.mass_matrix(q), r.bias_forces(q, v), zero)])

    times = np.linspace(0.0, t_end, 16)
    sol = solve_ivp(rhs, (0.0, t_end), np.concatenate([q0, v0]), method="DOP853",
                    rtol=1e-11, atol=1e-12, t_eval=times)  # fmt: skip
    res = simulate(r, ZeroTorque(), q0, v0, t_end, options=SimOptions(dynamics=dynamics))
    assert res.failure is None and not any(k == "touchdown" for _, k, _ in res.events)
    assert np.ptp(res.q[:, 2]) > 0.05  # the legs' motion turns the trunk
    for k, tk in enumerate(times):
        j = int(np.argmin(np.abs(res.t - tk)))
        assert abs(res.t[j] - tk) < 1e-9
        np.testing.assert_allclose(res.q[j], sol.y[:7, k], atol=1e-8)
        np.testing.assert_allclose(res.v[j], sol.y[7:, k], atol=1e-7)
    e = [r.energy(q, v) for q, v in zip(res.q, res.v, strict=True)]
    L = [r.centroidal_angular_momentum(q, v) for q, v in zip(res.q, res.v, strict=True)]
    assert np.ptp(e) < 1e-7 * abs(e[0])
    assert np.ptp(L) < 1e-9 * max(1.0, abs(L[0]))

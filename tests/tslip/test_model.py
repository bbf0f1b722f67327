"""TSLIP-VPPC formulas (Secer & Cinar Sec. IV-A, READING-NOTES item 7): the derived hip
torque against the paper's printed one, the GRF through the VPP, and the stance dynamics
against the paper's generalized-coordinate form."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.tslip import to_paper
from runlab.tslip.model import hip_state, paper_hip_torque, stance_forces, stance_rhs, vpp_point

from .reference import paper_accel

M, I, K, L0, DH, G = 64.0, 4.5, 25_000.0, 0.52, 0.13, 9.81
SEEDED = settings(max_examples=200, derandomize=True, deadline=None)
angle = st.floats(-0.4, 0.4)
states = st.tuples(st.floats(-0.3, 0.3), st.floats(0.45, 0.7), angle, st.floats(-4.0, 4.0),
                   st.floats(-2.0, 2.0), st.floats(-3.0, 3.0))  # fmt: skip
commands = st.tuples(angle, st.floats(-0.2, 0.2), st.floats(-500.0, 500.0), st.floats(-1, 1))


@SEEDED
@given(states, commands)
def test_derived_hip_torque_is_the_papers_formula(s, c) -> None:
    av, dv, d, rdot_td = c
    f, _, _, tau = stance_forces(*s, K, L0, DH, d, rdot_td, dv, av)
    hx, hy, _, _ = hip_state(*s, DH)
    theta, theta_vpp = to_paper(s[2], av)
    ref = paper_hip_torque(f, math.hypot(hx, hy), math.atan2(hy, hx), theta, DH, dv, theta_vpp)
    assert math.isclose(tau, ref, rel_tol=1e-9, abs_tol=1e-9 * abs(f) * L0)


@SEEDED
@given(states, commands)
def test_grf_points_through_the_vpp_and_has_the_leg_force_along_the_leg(s, c) -> None:
    av, dv, d, rdot_td = c
    f, gx, gy, _ = stance_forces(*s, K, L0, DH, d, rdot_td, dv, av)
    px, py = vpp_point(s[0], s[1], s[2], dv, av)  # foot at the origin
    hx, hy, _, _ = hip_state(*s, DH)
    norm = math.hypot(gx, gy) * math.hypot(px, py)
    assert abs(px * gy - py * gx) <= 1e-12 * norm
    assert math.isclose((gx * hx + gy * hy) / math.hypot(hx, hy), f, rel_tol=1e-12,
                        abs_tol=1e-9)  # fmt: skip


@SEEDED
@given(states, commands)
def test_stance_dynamics_equal_the_papers_generalized_form(s, c) -> None:
    av, dv, d, rdot_td = c
    ax, ay, al = stance_rhs(*s, M, I, K, L0, DH, G, d, rdot_td, dv, av)
    theta, theta_vpp = to_paper(s[2], av)
    q = np.array([s[0], s[1], theta])
    qd = np.array([s[3], s[4], -s[5]])
    qdd, _ = paper_accel(q, qd, M, I, K, L0, DH, G, d, rdot_td, dv, theta_vpp)
    scale = 1.0 + abs(ax) + abs(ay) + abs(al)
    assert np.allclose([ax, ay, -al], qdd, rtol=1e-9, atol=1e-9 * scale)


def test_vpp_at_the_com_gives_a_pure_leg_force_and_no_pitch_acceleration() -> None:
    s = (0.1, 0.6, 0.0, 1.0, -0.5, 0.3)
    f, gx, gy, tau = stance_forces(*s, K, 0.65, 0.0, 0.0, 0.0, 0.0, 0.0)
    r = math.hypot(s[0], s[1])
    assert np.allclose([gx, gy], [f * s[0] / r, f * s[1] / r], rtol=1e-14)
    assert abs(tau) < 1e-9
    assert abs(stance_rhs(*s, M, I, K, 0.65, 0.0, G, 0.0, 0.0, 0.0, 0.0)[2]) < 1e-12

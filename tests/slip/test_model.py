"""The model's formulas (leg force of Eq. 1, flights, touchdown and apex) against first principles.

Each reference is derived independently of the kernel under test: the spring force from a
finite difference of the spring energy, the leg length rate from a finite difference of the
leg length along the motion, flights from the kinematics of constant acceleration.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.slip import ApexState, SlipParams, paper_alpha, touchdown_angle_from_paper
from runlab.slip.model import (
    apex_to_touchdown,
    fall_to_touchdown,
    flight,
    leg_force,
    leg_kinematics,
    leg_length_force,
    liftoff_to_apex,
    stance_accel,
    travel_direction,
)

HUMAN = SlipParams.human()
ROBOT = SlipParams.robot()
RNG = np.random.default_rng(7)
# Foot-relative stance states [x, y, vx, vy] around a compressed leg, in both directions.
STATES = np.column_stack([RNG.uniform(-0.5, 0.5, 40), RNG.uniform(0.5, 1.1, 40),
                          RNG.uniform(-6.0, 6.0, 40), RNG.uniform(-3.0, 3.0, 40)])  # fmt: skip


def spring_energy(p: SlipParams, r: float) -> float:
    return 0.5 * p.stiffness * (r - p.rest_length) ** 2


@pytest.mark.parametrize("p", [HUMAN, ROBOT], ids=["human", "robot"])
@pytest.mark.parametrize(("d", "rdot_td"), [(0.0, 0.0), (350.0, -1.3), (-200.0, 0.8)])
def test_leg_force_is_spring_gradient_plus_shifted_damper(p, d, rdot_td) -> None:
    """F = -dV/dr - d (r' - r'_td), with V the spring energy and r' = d|r|/dt (Eq. 1)."""
    eps = 1e-6
    for x, y, vx, vy in STATES:
        r = math.hypot(x, y)
        spring = -(spring_energy(p, r + eps) - spring_energy(p, r - eps)) / (2 * eps)
        rdot = (math.hypot(x + vx * eps, y + vy * eps)
                - math.hypot(x - vx * eps, y - vy * eps)) / (2 * eps)  # fmt: skip
        want = spring - d * (rdot - rdot_td)
        r_got, f_got = leg_length_force(x, y, vx, vy, p.stiffness, p.rest_length, d, rdot_td)
        assert r_got == pytest.approx(r, rel=1e-15)
        assert leg_kinematics(x, y, vx, vy)[1] == pytest.approx(rdot, rel=1e-8, abs=1e-9)
        assert f_got == pytest.approx(want, rel=1e-7, abs=1e-6)


def test_leg_force_is_zero_at_touchdown_and_at_rest() -> None:
    """Shifted damping: F(t_td) = 0 whatever d (READING-NOTES item 1); at rest length F = 0."""
    a = 1.2
    _, x, y, vx, vy = apex_to_touchdown(HUMAN.rest_length, HUMAN.gravity, 1.0, 5.0, a)
    rdot_td = leg_kinematics(x, y, vx, vy)[1]
    for d in (-500.0, 0.0, 2000.0):
        f = leg_length_force(x, y, vx, vy, HUMAN.stiffness, HUMAN.rest_length, d, rdot_td)[1]
        assert f == pytest.approx(0.0, abs=1e-9 * HUMAN.stiffness)
    # Compressed by 1 cm, moving perpendicular to the leg: only the spring pushes.
    f = leg_length_force(0.0, 0.99, 3.0, 0.0, HUMAN.stiffness, 1.0, 700.0, 0.0)[1]
    assert f == pytest.approx(0.01 * HUMAN.stiffness, rel=1e-12)


def test_vectorised_leg_force_matches_the_scalar_formula_and_keeps_shape() -> None:
    d, rdot_td = 120.0, -0.4
    want = [leg_length_force(*s, HUMAN.stiffness, HUMAN.rest_length, d, rdot_td)[1]
            for s in STATES]  # fmt: skip
    got = leg_force(HUMAN, STATES.reshape(8, 5, 4), d, rdot_td)
    assert got.shape == (8, 5)
    assert np.array_equal(got.reshape(-1), want)
    one = leg_force(HUMAN, STATES[3], d, rdot_td)
    assert np.ndim(one) == 0 and one == want[3]


@pytest.mark.parametrize(("d", "rdot_td"), [(0.0, 0.0), (300.0, -1.0)])
def test_stance_accel_is_newton_with_the_leg_force_along_the_leg(d, rdot_td) -> None:
    """m (r'' + g e_y) = F r / |r|: the leg force acts along the foot-to-COM line."""
    p = HUMAN
    for x, y, vx, vy in STATES:
        ax, ay = stance_accel(x, y, vx, vy, p.mass, p.stiffness, p.rest_length, p.gravity,
                              d, rdot_td)  # fmt: skip
        fx, fy = p.mass * ax, p.mass * (ay + p.gravity)
        f = leg_length_force(x, y, vx, vy, p.stiffness, p.rest_length, d, rdot_td)[1]
        r = math.hypot(x, y)
        assert fx * y - fy * x == pytest.approx(0.0, abs=1e-9 * (abs(f) + 1))  # parallel
        assert fx * x + fy * y == pytest.approx(f * r, rel=1e-12, abs=1e-9)  # magnitude, sign


def test_flight_is_constant_gravity_kinematics() -> None:
    g = 9.81
    s0 = (0.3, 1.1, 4.0, 2.5)
    for u in (0.0, 0.05, 0.4, 1.3):
        x, y, vx, vy = flight(*s0, g, u)
        assert (x, vx) == pytest.approx((0.3 + 4.0 * u, 4.0), rel=1e-15)
        assert vy == pytest.approx(2.5 - g * u, rel=1e-15, abs=1e-15)
        # Energy per unit mass is conserved.
        e0 = g * s0[1] + 0.5 * (s0[2] ** 2 + s0[3] ** 2)
        assert g * y + 0.5 * (vx**2 + vy**2) == pytest.approx(e0, rel=1e-14)
        # Velocity is the time derivative of position (central difference, exact on a quadratic).
        h = 1e-3
        xp, yp, _, _ = flight(*s0, g, u + h)
        xm, ym, _, _ = flight(*s0, g, u - h)
        assert ((xp - xm) / (2 * h), (yp - ym) / (2 * h)) == pytest.approx((vx, vy), rel=1e-9)
    # Flying u1 then u2 is flying u1 + u2.
    mid = flight(*s0, g, 0.2)
    assert flight(*mid, g, 0.3) == pytest.approx(flight(*s0, g, 0.5), rel=1e-14)


FALLS = [(HUMAN, 1.0, 5.0, 1.187), (ROBOT, 0.9, 0.0, math.pi / 2), (ROBOT, 0.72, -4.0, 2.0)]


@pytest.mark.parametrize(("p", "y0", "v0", "a"), FALLS)
def test_fall_reaches_the_touchdown_geometry_of_eq_3(p, y0, v0, a) -> None:
    t_td, s_td = fall_to_touchdown(p, ApexState(y0, v0), a)
    assert (t_td, *s_td) == apex_to_touchdown(p.rest_length, p.gravity, y0, v0, a)
    # The foot-to-COM vector is rho_td = l0 [cos(alpha_td), sin(alpha_td)] (Eq. 3).
    alpha = paper_alpha(a)
    assert s_td[:2] == pytest.approx(p.rest_length * np.array([math.cos(alpha), math.sin(alpha)]),
                                     abs=1e-15)  # fmt: skip
    assert touchdown_angle_from_paper(alpha) == pytest.approx(a, abs=1e-15)
    # Ballistic flight from the apex for t_td lands exactly there, with that velocity.
    _, y, vx, vy = flight(0.0, y0, v0, 0.0, p.gravity, t_td)
    assert y == pytest.approx(s_td[1], abs=1e-12)
    assert (vx, vy) == pytest.approx((s_td[2], s_td[3]), abs=1e-12)


def test_fall_of_zero_height_is_immediate() -> None:
    a = 1.2
    t_td, s_td = fall_to_touchdown(HUMAN, ApexState(HUMAN.rest_length * math.sin(a), 4.0), a)
    assert t_td == 0.0 and s_td[3] == 0.0


def test_rise_to_apex_stops_the_vertical_motion() -> None:
    g = 9.81
    lo = (0.9, 3.2, 1.7)  # y, vx, vy at liftoff
    t_up, height, speed = liftoff_to_apex(*lo, g)
    _, y, vx, vy = flight(0.0, lo[0], lo[1], lo[2], g, t_up)
    assert vy == pytest.approx(0.0, abs=1e-15)
    assert (height, speed) == pytest.approx((y, vx), rel=1e-14)
    # The apex is the top: slightly before and after it the COM is lower.
    for du in (-1e-3, 1e-3):
        assert flight(0.0, lo[0], lo[1], lo[2], g, t_up + du)[1] < height


def test_travel_direction_counts_tiny_speeds_as_forward() -> None:
    assert travel_direction(2.0) == 1.0 and travel_direction(-2.0) == -1.0
    assert travel_direction(-1e-12) == 1.0 and travel_direction(-1e-6) == -1.0

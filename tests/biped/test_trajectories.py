"""Point-to-point references: quintics, blends and the shaped swing path."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.biped.trajectories import Blend, Quintic, SwingPath

SETTINGS = settings(derandomize=True, max_examples=60, deadline=None)
F = st.floats(-3.0, 3.0, allow_nan=False)


def fd_rates(path, t: float, h: float = 1e-6):
    p1, v1, _ = path(t + h)
    p0, v0, _ = path(t - h)
    return (p1 - p0) / (2 * h), (v1 - v0) / (2 * h)


@SETTINGS
@given(p0=F, v0=F, a0=F, p1=F, v1=F, a1=F, T=st.floats(0.05, 2.0))
def test_quintic_meets_its_boundary_values_and_rates_are_derivatives(p0, v0, a0, p1, v1, a1, T):
    q = Quintic.fit(0.3, 0.3 + T, p0, v0, a0, p1, v1, a1)
    eps = 1e-12  # just before the end: the path is held (zero rates) from t1 on
    # Over eps the state moves by up to |jerk| eps (the acceleration) and less: bound the jerk
    # of the fitted quintic by its coefficients.
    c = q.coeffs[:, 0]
    jerk = 6 * abs(c[3]) + 24 * abs(c[4]) * T + 60 * abs(c[5]) * T**2
    for t, want in ((0.3, (p0, v0, a0)), (0.3 + T - eps, (p1, v1, a1))):
        got = [x[0] for x in q(t)]
        np.testing.assert_allclose(got, want, atol=1e-6 * (1 + max(map(abs, want))) + jerk * eps)
    tm = 0.3 + 0.37 * T
    dp, dv = fd_rates(q, tm)
    _, v, a = q(tm)
    np.testing.assert_allclose([dp[0], dv[0]], [v[0], a[0]], rtol=1e-5, atol=1e-5)
    # Held, with zero rates, after the end.
    p, v, a = q(0.3 + T + 1.0)
    assert p[0] == pytest.approx(p1, abs=1e-9 * (1 + abs(p1))) and v[0] == 0.0 and a[0] == 0.0


def test_blend_starts_at_the_offset_and_vanishes():
    b = Blend(1.0, 0.04, [0.02, -0.01], [0.5, 0.3])
    p, v, a = b(1.0)
    np.testing.assert_allclose(p, [0.02, -0.01])
    np.testing.assert_allclose(v, [0.5, 0.3])
    np.testing.assert_allclose(a, 0.0, atol=1e-12)
    for x in b(1.04 + 1e-9):
        np.testing.assert_allclose(x, 0.0, atol=1e-9)


@SETTINGS
@given(u0=st.floats(-0.35, 0.35), du0=st.floats(-6.0, 6.0), u1=st.floats(-0.35, 0.35),
       du1=st.floats(-6.0, 6.0), T=st.floats(0.1, 0.6))  # fmt: skip
def test_swing_path_boundary_values_continuity_and_reach(u0, du0, u1, du1, T):
    reach = 0.45
    path = SwingPath.fit(0.0, T, u0, du0, 0.0, u1, du1, reach)
    np.testing.assert_allclose([x[0] for x in path(0.0)], [u0, du0, 0.0], atol=1e-9)
    np.testing.assert_allclose([x[0] for x in path(T - 1e-12)], [u1, du1, 0.0], atol=1e-6)
    # C2 at the junctions.
    for seg in path.segments[:-1]:
        left = [x[0] for x in path(seg.t1 - 1e-10)]
        right = [x[0] for x in path(seg.t1 + 1e-10)]
        np.testing.assert_allclose(left, right, atol=1e-6)
    ts = np.linspace(0.0, T, 400)
    u = np.array([path(t)[0][0] for t in ts])
    single = Quintic.fit(0.0, T, u0, du0, 0.0, u1, du1, 0.0)
    peak_single = max(abs(single(t)[0][0]) for t in ts)
    if len(path.segments) == 1:
        assert peak_single <= reach + 1e-9 or T < 0.06
    else:
        # Shaped: it never goes further out than the single quintic would, and it stays
        # within reach whenever the braking distance allows it at the shortest shaping time.
        assert np.max(np.abs(u)) <= peak_single + 1e-9
        brake = 0.5 * 0.02 * max(abs(du0), abs(du1))
        if max(abs(u0), abs(u1)) + brake <= reach:
            assert np.max(np.abs(u)) <= reach + 1e-9


def test_swing_path_at_4_m_s_stays_within_reach():
    """The case that motivated it: foot 0.27 m ahead, +4 m/s relative at liftoff, and -4 m/s
    (zero ground speed) at touchdown 0.35 s later."""
    single = Quintic.fit(0.0, 0.35, 0.27, 4.0, 0.0, 0.27, -4.0, 0.0)
    ts = np.linspace(0, 0.35, 200)
    assert max(single(t)[0][0] for t in ts) > 0.6
    path = SwingPath.fit(0.0, 0.35, 0.27, 4.0, 0.0, 0.27, -4.0, 0.45)
    assert len(path.segments) == 3
    assert max(path(t)[0][0] for t in ts) <= 0.45 + 1e-12

"""Swing-foot reference (Sec. III-E): from the lift-off point to the target, over the floor."""

from __future__ import annotations

import numpy as np
import pytest

from runlab.bid.swing import SWING_CLEARANCE, swing_reference

LO, TARGET, T0, T1, ZF = (0.2, -0.1), (0.9, 0.15), 1.0, 1.4, 0.3


def ref(t):
    return np.array(swing_reference(*LO, T0, *TARGET, T1, t, ZF))


def test_ends_on_the_floor_at_lift_off_and_target():
    np.testing.assert_allclose(ref(T0), (*LO, ZF), atol=1e-15)
    np.testing.assert_allclose(ref(T1), (*TARGET, ZF), atol=1e-15)
    np.testing.assert_allclose(ref(T0 - 0.5), (*LO, ZF), atol=1e-15)  # before: at rest
    np.testing.assert_allclose(ref(T1 + 0.5), (*TARGET, ZF), atol=1e-15)  # after: at rest


def test_mid_swing_clearance_and_straight_ground_track():
    mid = ref(0.5 * (T0 + T1))
    np.testing.assert_allclose(mid, (0.55, 0.025, ZF + SWING_CLEARANCE), atol=1e-12)
    t = np.linspace(T0, T1, 401)
    p = np.array([ref(ti) for ti in t])
    # ground track on the segment, monotone from lift-off to target
    d = np.array(TARGET) - np.array(LO)
    frac = (p[:, :2] - LO) @ d / (d @ d)
    np.testing.assert_allclose(p[:, :2], np.array(LO) + frac[:, None] * d, atol=1e-12)
    assert np.all(np.diff(frac) >= -1e-15)
    assert np.all(p[:, 2] >= ZF - 1e-15) and p[:, 2].max() == pytest.approx(ZF + SWING_CLEARANCE)


def test_starts_and_arrives_with_zero_velocity():
    eps = 1e-6
    for t in (T0, T1):
        v = (ref(t + eps) - ref(t - eps)) / (2 * eps)
        np.testing.assert_allclose(v[:2], 0.0, atol=1e-4)


def test_a_target_time_not_after_lift_off_means_at_the_target():
    np.testing.assert_allclose(swing_reference(*LO, T0, *TARGET, T0, T0, ZF), (*TARGET, ZF))

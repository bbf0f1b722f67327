"""Joystick steering (Sec. III-G): piecewise commands, sampling and the nominal path."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.bid.steering import Piecewise, constant, integrate_joystick, sample_joystick
from runlab.errors import InvalidParameter

finite = dict(allow_nan=False, allow_infinity=False)


def test_piecewise_holds_each_command_from_its_start_time():
    j = Piecewise((0.5, 1.0, 2.0), ((1.0, 0.0, 0.0), (2.0, 0.5, 0.1), (0.0, -1.0, -0.2)))
    assert j(0.0) == (1.0, 0.0, 0.0)  # before the first time: the first segment
    assert j(0.5) == (1.0, 0.0, 0.0)
    assert j(0.999) == (1.0, 0.0, 0.0)
    assert j(1.0) == (2.0, 0.5, 0.1)  # a segment starts at its time
    assert j(1.5) == (2.0, 0.5, 0.1)
    assert j(2.0) == (0.0, -1.0, -0.2)
    assert j(1e6) == (0.0, -1.0, -0.2)


@pytest.mark.parametrize("times,commands", [
    ((), ()), ((0.0, 1.0), ((1.0, 0.0, 0.0),)), ((1.0, 1.0), ((1, 0, 0), (2, 0, 0))),
    ((2.0, 1.0), ((1, 0, 0), (2, 0, 0))),
])  # fmt: skip
def test_piecewise_rejects_bad_schedules(times, commands):
    with pytest.raises(InvalidParameter):
        Piecewise(times, commands)


def test_constant_and_sampling():
    t = np.linspace(0.0, 3.0, 31)
    np.testing.assert_array_equal(sample_joystick(constant(1.5, -0.2, 0.3), t),
                                  np.tile([1.5, -0.2, 0.3], (31, 1)))  # fmt: skip
    np.testing.assert_array_equal(sample_joystick(None, t), np.zeros((31, 3)))
    with pytest.raises(InvalidParameter, match="joystick"):
        sample_joystick(lambda t: (1.0, math.nan, 0.0), t)
    with pytest.raises(InvalidParameter, match="joystick"):
        sample_joystick(lambda t: (1.0, 0.0), t)


@settings(derandomize=True, max_examples=30, deadline=None)
@given(cmd=st.lists(st.tuples(st.floats(-3, 3, **finite), st.floats(-3, 3, **finite),
                              st.floats(-1, 1, **finite)), min_size=1, max_size=60),
       dt=st.floats(1e-4, 0.01, **finite), x0=st.floats(-5, 5, **finite),
       y0=st.floats(-5, 5, **finite), phi0=st.floats(-3, 3, **finite))  # fmt: skip
def test_integration_is_a_zero_order_hold(cmd, dt, x0, y0, phi0):
    """Against a hand integration: tick k's command moves the nominal state over [t_k, t_k+1)."""
    cmd = np.array(cmd)
    pos, phi = integrate_joystick(cmd, dt, (x0, y0), phi0)
    x, y, h = x0, y0, phi0
    for k in range(cmd.shape[0]):
        assert pos[k, 0] == pytest.approx(x, abs=1e-12)
        assert pos[k, 1] == pytest.approx(y, abs=1e-12)
        assert phi[k] == pytest.approx(h, abs=1e-12)
        x, y, h = x + cmd[k, 0] * dt, y + cmd[k, 1] * dt, h + cmd[k, 2] * dt


def test_integration_of_a_constant_command_is_linear_in_time():
    n, dt = 1001, 1e-3
    cmd = np.tile([2.0, -0.5, 0.25], (n, 1))
    pos, phi = integrate_joystick(cmd, dt, (1.0, 2.0), 0.3)
    t = np.arange(n) * dt
    np.testing.assert_allclose(pos, np.stack([1.0 + 2.0 * t, 2.0 - 0.5 * t], axis=1), atol=1e-12)
    np.testing.assert_allclose(phi, 0.3 + 0.25 * t, atol=1e-12)


def test_piecewise_sample_is_the_per_call_lookup():
    joy = Piecewise((0.0, 0.5, 1.25), ((1.0, 0.0, 0.1), (-1.0, 0.5, 0.0), (0.0, 0.0, -0.2)))
    t = np.concatenate([np.arange(0, 2, 1e-3), [-1.0, 0.5, 1.25, 1.2499999]])
    vec = sample_joystick(joy, t)
    ref = np.array([joy(float(ti)) for ti in t])
    assert np.array_equal(vec, ref)

"""The one polynomial evaluation: values against numpy, and its floating-point order pinned."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.polynomial import Polynomial

from runlab.bid.poly import poly

finite = dict(allow_nan=False, allow_infinity=False)
coef = st.floats(-50.0, 50.0, **finite)


@settings(derandomize=True, max_examples=200, deadline=None)
@given(c=st.lists(coef, min_size=1, max_size=7), t=st.floats(-2.0, 2.0, **finite),
       d=st.integers(0, 3), a=st.one_of(st.none(), coef))  # fmt: skip
def test_matches_numpy_derivative(c, t, d, a):
    c = np.array(c)
    want = Polynomial(c).deriv(d)(t) + (0.0 if a is None else a)
    got = poly(c, t, d) if a is None else poly(c, t, d, a)
    scale = np.sum(np.abs(Polynomial(c).deriv(d).coef) * max(abs(t), 1.0) ** np.arange(
        Polynomial(c).deriv(d).coef.size)) + (0.0 if a is None else abs(a))  # fmt: skip
    assert got == pytest.approx(want, abs=1e-13 * max(scale, 1.0))


def _literal(c, t, d, g):
    """The expressions BID evaluated by hand before the helper existed (their exact order)."""
    if c.size == 6 and d == 0:
        return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
    if c.size == 6 and d == 1:
        return c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
    if c.size == 6 and d == 2:
        return 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]))
    if c.size == 5 and d == 0:
        return c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])))
    if c.size == 5 and d == 1:
        return c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * 4.0 * c[4]))
    if c.size == 5 and d == 2 and g is None:
        return 2.0 * c[2] + t * (6.0 * c[3] + t * 12.0 * c[4])
    if c.size == 5 and d == 2:
        return 2.0 * c[2] + g + t * (6.0 * c[3] + t * 12.0 * c[4])
    if c.size == 3 and d == 0:  # the swing smoothstep, 10 - 15 tau + 6 tau^2
        return c[0] + t * (c[1] + t * c[2])
    raise AssertionError


CASES = [(6, 0, None), (6, 1, None), (6, 2, None), (5, 0, None), (5, 1, None), (5, 2, None),
         (5, 2, 9.81), (3, 0, None)]  # fmt: skip


@pytest.mark.parametrize("size,d,g", CASES)
def test_reproduces_the_hand_written_order_bit_for_bit(size, d, g):
    """The planner's numbers depend on the order of the operations: pin it exactly."""
    rng = np.random.default_rng(size * 10 + d)
    for _ in range(2000):
        c = rng.normal(size=size) * 10.0 ** rng.uniform(-3, 3, size=size)
        t = rng.uniform(0.0, 0.3)
        got = poly(c, t, d) if g is None else poly(c, t, d, g)
        assert got == _literal(c, t, d, g)


def test_constant_and_vanishing_derivatives():
    c = np.array([1.5, -2.0, 3.0])
    assert poly(c, 0.7, 2) == 6.0
    assert poly(c, 0.7, 3) == 0.0
    assert poly(c, 0.7, 3, 9.81) == 9.81
    assert poly(c, 0.7, 1) == pytest.approx(-2.0 + 6.0 * 0.7)
    assert poly(np.array([4.0]), 3.0, 0) == 4.0

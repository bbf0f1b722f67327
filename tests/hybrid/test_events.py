"""The shared Illinois event search."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.hybrid import illinois


@settings(derandomize=True, max_examples=50, deadline=None)
@given(root=st.floats(0.01, 0.99), curv=st.floats(-3.0, 3.0))
def test_finds_the_crossing_of_a_smooth_decreasing_function(root, curv):
    calls = []

    def g(h):
        calls.append(h)
        return (root - h) * (1.0 + curv * h * h / 4.0 + 0.5)

    h = illinois(g, 1.0, g(0.0), g(1.0))
    assert g(h) <= 0.0
    assert h == pytest.approx(root, abs=1e-9)
    assert len(calls) < 40  # superlinear, not bisection's ~33 plus the stalls of regula falsi


def test_stiff_one_sided_function():
    """Plain regula falsi stalls on this; Illinois converges."""
    g = lambda h: math.exp(-40.0 * h) - 0.5  # noqa: E731
    h = illinois(g, 1.0, g(0.0), g(1.0))
    assert h == pytest.approx(math.log(2.0) / 40.0, abs=1e-9)

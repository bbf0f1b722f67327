"""Compiled dense output: the quintic Hermite interpolation and the scalar/vectorised paths."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Polynomial

from runlab.slip import ApexState, SlipParams, simulate_step
from runlab.slip._dense import com_state_at, com_states, hermite5


@pytest.mark.parametrize("seed", range(5))
def test_hermite5_reproduces_any_quintic(seed: int) -> None:
    """Position, velocity and acceleration at both ends determine a quintic exactly."""
    rng = np.random.default_rng(seed)
    q = Polynomial(rng.normal(size=6))
    t0, h = rng.uniform(-1.0, 1.0), rng.uniform(0.01, 0.5)
    # On [t0, t0 + h]; the polynomial in t is the quintic in s = (t - t0) / h.
    dq, ddq = q.deriv(1), q.deriv(2)
    ends = (q(t0), dq(t0), ddq(t0), q(t0 + h), dq(t0 + h), ddq(t0 + h))
    scale = max(abs(c) for c in ends)
    for s in np.linspace(0.0, 1.0, 17):
        p, v = hermite5(s, h, *ends)
        t = t0 + s * h
        assert p == pytest.approx(q(t), abs=1e-13 * scale)
        assert v == pytest.approx(dq(t), abs=1e-11 * scale / h)


def test_hermite5_is_not_exact_for_a_sextic() -> None:
    """Degree 6 is outside the interpolation space: the error is t^3 (t - 1)^3 on [0, 1]."""
    q = Polynomial([0, 0, 0, 0, 0, 0, 1.0])
    p, _ = hermite5(0.5, 1.0, q(0), 0.0, 0.0, q(1), q.deriv()(1), q.deriv(2)(1))
    # q - interpolant is monic of degree 6 with triple roots at both ends.
    assert q(0.5) - p == pytest.approx(0.5**3 * (0.5 - 1.0) ** 3, rel=1e-12)


def test_vectorised_and_scalar_dense_outputs_are_the_same_numbers() -> None:
    step = simulate_step(SlipParams.robot(), ApexState(0.8, 2.0), 150.0, 1.25, x0=0.4)
    args = step._dense_args
    ts = np.linspace(-0.01, step.t_apex + 0.01, 301)
    pos, vel, acc = com_states(ts, *args)
    for j, t in enumerate(ts):
        p1, v1, a1 = com_state_at(t, *args)
        assert np.array_equal(p1, pos[j]) and np.array_equal(v1, vel[j])
        assert np.array_equal(a1, acc[j])

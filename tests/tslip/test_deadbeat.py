"""Dead-beat TSLIP-VPPC (Secer & Cinar Eq. 15).

Reachable targets are made independently of the solver: a start apex and a command are
drawn and the target is their return map. The solver must find a command (not necessarily
the drawn one) that reaches it in one step, checked by re-running the return map.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.errors import InvalidParameter, StepFailure
from runlab.tslip import TslipApex, TslipParams, VppCommand, deadbeat_step, return_map

from .test_step import _command

P = TslipParams()
SEEDED = settings(max_examples=20, derandomize=True, deadline=None)
cases = st.tuples(st.floats(0.74, 0.9), st.floats(0.5, 4.0), st.floats(-0.05, 0.05),
                  st.floats(-0.3, 0.3), st.floats(-0.05, 0.05), st.floats(-0.1, 0.1),
                  st.floats(-200.0, 200.0))  # fmt: skip


@SEEDED
@given(cases)
def test_dead_beat_reaches_a_reachable_target_in_one_step(case) -> None:
    y, v, th, w, av, dv, d = case
    apex = TslipApex(y, v, th, w)
    try:
        target = return_map(P, apex, _command(y, v, av, dv, d))
    except StepFailure:
        return
    sol = deadbeat_step(P, apex, target)
    assert sol.exact
    nxt = return_map(P, apex, sol)
    assert np.allclose(nxt.as_tuple(), target.as_tuple(), rtol=0, atol=1e-9)
    assert np.allclose(sol.residual, np.subtract(nxt.as_tuple(), target.as_tuple()), atol=1e-15)


def test_the_issue_example_is_exact_and_a_warm_start_is_cheaper() -> None:
    apex = TslipApex(height=0.8, speed=2.0, pitch=-0.02, pitch_rate=0.0)
    target = TslipApex(0.8, 2.0, 0.0, 0.0)
    sol = deadbeat_step(P, apex, target)
    assert sol.exact and max(abs(r) for r in sol.residual) < 1e-9
    warm = deadbeat_step(P, apex, target, guess=sol.command())
    assert warm.exact and warm.iterations < sol.iterations


def test_a_pitch_rate_correction_puts_the_vpp_below_the_com_and_the_bound_refuses_it() -> None:
    apex = TslipApex(0.8, 2.0, 0.0, 0.3)
    target = TslipApex(0.8, 2.0, 0.0, 0.0)
    sol = deadbeat_step(P, apex, target)
    assert sol.exact and sol.vpp_distance < -0.05
    above = deadbeat_step(P, apex, target, vpp_above=True)
    assert above.vpp_distance >= 0
    assert not above.exact and max(abs(r) for r in above.residual) > 1e-6


def test_steady_running_needs_no_moment_the_vpp_sits_at_the_com() -> None:
    apex = TslipApex(0.8, 2.0, 0.0, 0.0)
    sol = deadbeat_step(P, apex, apex)
    assert sol.exact and abs(sol.vpp_distance) < 1e-6


def test_vpp_distance_grows_toward_zero_speed() -> None:
    """A pitch correction needs a VPP further from the COM as the speed drops."""
    dist = []
    for v in (2.0, 1.0, 0.5):
        apex = TslipApex(0.8, v, 0.03, 0.0)
        sol = deadbeat_step(P, apex, TslipApex(0.8, v, 0.0, 0.0))
        assert sol.exact
        dist.append(abs(sol.vpp_distance))
    assert dist[0] < dist[1] < dist[2]


def test_an_unreachable_target_returns_the_least_squares_best() -> None:
    apex = TslipApex(0.8, 2.0, 0.0, 0.0)
    far = TslipApex(0.8, 2.0, 1.0, 0.0)  # a 57 degree pitch change in one step
    sol = deadbeat_step(P, apex, far)
    assert not sol.exact
    assert all(math.isfinite(r) for r in sol.residual)
    # It is the best that Eq. (15) can do: no command of a coarse grid does better.
    best = np.linalg.norm(np.array(sol.residual) / np.array([0.65, 2.5, 1.0, 3.9]))
    rng = np.random.default_rng(0)
    for _ in range(40):
        cmd = VppCommand(rng.uniform(-1, 1), rng.uniform(-0.5, 0.5), rng.uniform(-800, 800),
                         sol.touchdown_angle + rng.uniform(-0.1, 0.1))  # fmt: skip
        try:
            z = np.array(return_map(P, apex, cmd).as_tuple()) - np.array(far.as_tuple())
        except StepFailure:
            continue
        assert np.linalg.norm(z / np.array([0.65, 2.5, 1.0, 3.9])) >= best - 1e-9


def test_bad_inputs() -> None:
    apex = TslipApex(0.8, 2.0, 0.0, 0.0)
    with pytest.raises(InvalidParameter, match="target"):
        deadbeat_step(P, apex, (0.8, 2.0, 0.0, 0.0))
    with pytest.raises(InvalidParameter, match="tol"):
        deadbeat_step(P, apex, apex, tol=0.0)
    with pytest.raises(InvalidParameter, match="guess"):
        deadbeat_step(P, apex, apex, guess=(0.0, 0.05, 0.0, 1.3))

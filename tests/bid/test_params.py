"""BIDParams: paper defaults, bounds, and invalid inputs raising InvalidParameter."""

from __future__ import annotations

import math

import pytest

from runlab.bid import BIDParams, InfeasiblePlan, plan_horizontal, plan_vertical, simulate
from runlab.errors import InvalidParameter


def test_paper_defaults():
    p = BIDParams()
    assert (p.m, p.dz_apex, p.dz_TD, p.T_s, p.dx_com_TD, p.d_apex_TD_min) == (
        50.0, 1.1, 1.0, 0.15, 0.06, 0.05)  # fmt: skip
    assert p.n_cmp == 10 and p.projection is True and p.z_floor == 0.0


@pytest.mark.parametrize("T_s", [0.0, -0.1, math.nan, math.inf])
def test_stance_time_must_be_positive(T_s):
    with pytest.raises(InvalidParameter, match="T_s"):
        BIDParams(T_s=T_s)


def test_touchdown_above_apex_rejected():
    with pytest.raises(InvalidParameter, match="dz_TD"):
        BIDParams(dz_TD=1.2, dz_apex=1.1)


@pytest.mark.parametrize("kw", [{"m": 0.0}, {"n_cmp": 1}, {"n_cmp": 2.5}, {"projection": 1},
                                {"g": -9.81}, {"d_apex_TD_min": 0.0}])  # fmt: skip
def test_other_bad_parameters(kw):
    with pytest.raises(InvalidParameter):
        BIDParams(**kw)


@pytest.mark.parametrize("kw", [{"z_td": math.nan}, {"zdot_td": math.inf}, {"z_floor": math.nan}])
def test_non_finite_state_vertical(kw):
    args = {"z_td": 1.0, "zdot_td": -1.4, "z_floor": 0.0, **kw}
    with pytest.raises(InvalidParameter):
        plan_vertical(BIDParams(), **args)


def test_non_finite_state_horizontal():
    p = BIDParams()
    pz = plan_vertical(p, 1.0, -1.4, 0.0)
    with pytest.raises(InvalidParameter, match="chidot_td"):
        plan_horizontal(p, 0.0, math.nan, 0.8, 0.35, pz, 0.0)
    with pytest.raises(InvalidParameter, match="flight_time"):
        plan_horizontal(p, 0.0, 2.0, 0.8, -0.1, pz, 0.0)


def test_non_finite_initial_state_simulate():
    with pytest.raises(InvalidParameter, match="vel0"):
        simulate(BIDParams(), duration=0.1, vel0=(0.0, math.nan, 0.0))
    with pytest.raises(InvalidParameter, match="pos0"):
        simulate(BIDParams(), duration=0.1, pos0=(0.0, 0.0, -1.0))


def test_unreachable_apex_is_a_clear_error():
    # Touching down 0.5 m above the apex target while rising: the apex cannot be reached with
    # a positive take-off velocity.
    with pytest.raises(InfeasiblePlan, match="apex height"):
        plan_vertical(BIDParams(), z_td=1.6, zdot_td=0.5, z_floor=0.0)

"""Issue 12's API reproducers: each gives a RunlabError (or TypeError for a wrong type) that
names the parameter, or a finite result; none crashes inside SciPy, overflows or hangs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.bid.horizontal import plan_horizontal
from runlab.bid.params import BIDParams
from runlab.bid.vertical import plan_vertical
from runlab.biped import PlanarBiped
from runlab.errors import InvalidParameter
from runlab.slip import ApexState, SlipParams, return_map
from runlab.slip.deadbeat import deadbeat_step

H = SlipParams.human()
Q0 = np.array([0.0, 1.0, 0.0, -1.0, -2.2, -1.3, -2.0])


def test_an_apex_below_the_lowest_touchdown_height_is_named():
    with pytest.raises(InvalidParameter, match=r"apex\.height.*l0 sin\(0\.1\)"):
        deadbeat_step(H, ApexState(0.05, 5.0), ApexState(1.0, 5.0))


@pytest.mark.parametrize(("field", "value"), [("stiffness", 5e-324), ("stiffness", 1e300),
                                              ("mass", 1e-300), ("mass", 1e308),
                                              ("gravity", 1e-300)])  # fmt: skip
def test_implausible_slip_parameters_are_refused_up_front(field, value):
    with pytest.raises(InvalidParameter, match=f"SlipParams.{field}"):
        SlipParams(**{field: value})


def test_a_leg_too_soft_to_hold_the_body_is_refused():
    with pytest.raises(InvalidParameter, match=r"k l0 / \(m g\)"):
        SlipParams(stiffness=50.0)


def test_huge_apex_speeds_are_refused_not_overflowed():
    with pytest.raises(InvalidParameter, match="apex"):
        deadbeat_step(H, ApexState(1.0, 1e200), ApexState(1.0, 5.0))
    with pytest.raises(InvalidParameter, match="apex"):
        return_map(H, ApexState(1.0, 1e200), 0.0, 1.2)


def test_wrong_types_are_type_errors():
    with pytest.raises(TypeError, match="apex"):
        deadbeat_step(H, (1.0, 5.0), ApexState(1.0, 5.0))
    with pytest.raises(TypeError, match="touchdown_angle"):
        return_map(H, ApexState(1.0, 5.0), 0.0, "1.2")
    with pytest.raises(TypeError, match="zdot_td"):
        plan_vertical(BIDParams(), 1.0, "-1.4")
    with pytest.raises(InvalidParameter, match="q"):
        PlanarBiped().com(["a"] * 7)


def test_bid_time_scale_is_bounded():
    with pytest.raises(InvalidParameter, match="T_s"):
        BIDParams(T_s=1e-120)


@pytest.mark.parametrize("kwargs", [dict(z_td=-1e308, zdot_td=-1.4),
                                    dict(z_td=1.0, zdot_td=1e308)])  # fmt: skip
def test_extreme_finite_bid_inputs_are_refused(kwargs):
    with pytest.raises(InvalidParameter):
        plan_vertical(BIDParams(), **kwargs)


def test_plan_horizontal_validates_its_inputs():
    p = BIDParams()
    pz = plan_vertical(p, 1.0, -1.4)
    with pytest.raises(InvalidParameter, match="chi_td2_des"):
        plan_horizontal(p, 0.0, 1.0, 1e308, 0.3, pz)
    for bad in (float("nan"), 2.9, 10**9, 1):
        with pytest.raises(InvalidParameter, match="n = "):
            plan_horizontal(p, 0.0, 1.0, 0.5, 0.3, pz, n=bad)
    for bad in ("10", True):
        with pytest.raises(TypeError, match="n must be an integer"):
            plan_horizontal(p, 0.0, 1.0, 0.5, 0.3, pz, n=bad)
    out = plan_horizontal(p, 0.0, 1.0, 0.5, 0.3, pz, n=np.int64(10))
    assert np.all(np.isfinite(out))


def test_huge_biped_states_are_refused_not_overflowed():
    r = PlanarBiped()
    with pytest.raises(InvalidParameter, match="v"):
        r.bias_forces(Q0, [1e154] * 7)
    with pytest.raises(InvalidParameter, match="q"):
        r.com([1e308, 0, 0, 0, 0, 0, 0])
    assert all(math.isfinite(x) for x in r.com(Q0))


def test_tslip_deadbeat_without_any_feasible_step_raises():
    """Found by the slow fuzz: every trial step failed, and the command came back with a
    NaN residual."""
    from runlab.errors import StepFailure
    from runlab.tslip import TslipApex, TslipParams
    from runlab.tslip import deadbeat_step as tslip_deadbeat

    with pytest.raises(StepFailure, match="no_feasible_step"):
        tslip_deadbeat(TslipParams(), TslipApex(0.5, 0.0, 0.0, -2.0), TslipApex(1.0, 0, 0, 0))

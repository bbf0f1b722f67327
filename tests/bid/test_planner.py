"""Two-stance preview (Secs. III-B to III-G): the plans meet their boundary conditions."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from runlab.bid import BIDParams, InfeasiblePlan, plan_preview
from runlab.errors import InvalidParameter

from .reference import rows

finite = dict(allow_nan=False, allow_infinity=False)
P = BIDParams()


def touchdown_ref(p, z, vz):
    """Eqs. (5)-(7) from scratch: touchdown height, the later root of the parabola, velocity."""
    z_td = p.z_floor + min(p.dz_TD, z - p.z_floor + vz**2 / (2 * p.g) - p.d_apex_TD_min)
    roots = np.roots([-0.5 * p.g, vz, z - z_td]).real
    dt = max(roots.max(), 0.0)
    return z_td, dt, vz - p.g * dt


def mean_cmp_ref(p, pchi, pz):
    """Eqs. (21)-(22) over the n midpoints of the stance, with the rows of Eq. (2)."""
    c = []
    for t in (np.arange(p.n_cmp) + 0.5) * p.T_s / p.n_cmp:
        pc, _, ac = rows(t, 5)
        pzr, _, azr = rows(t, 4)
        c.append(pc @ pchi - (pzr @ pz - p.z_floor) * (ac @ pchi) / (azr @ pz + p.g))
    return float(np.mean(c))


def end_state(pchi, deg, T):
    pos, vel, acc = rows(T, deg)
    return pos @ pchi, vel @ pchi, acc @ pchi


flight_states = dict(
    x=st.floats(-1.0, 1.0, **finite), y=st.floats(-1.0, 1.0, **finite),
    z=st.floats(1.0, 1.6, **finite), vx=st.floats(-3.0, 3.0, **finite),
    vy=st.floats(-2.0, 2.0, **finite), vz=st.floats(-1.5, 2.0, **finite),
    jx=st.floats(-3.0, 3.0, **finite), jy=st.floats(-1.0, 1.0, **finite),
    yaw=st.floats(-0.5, 0.5, **finite), heading=st.floats(-3.0, 3.0, **finite),
    side=st.sampled_from([1, -1]),
)  # fmt: skip


@settings(derandomize=True, max_examples=60, deadline=None)
@given(**flight_states)
def test_preview_meets_its_boundary_conditions(x, y, z, vx, vy, vz, jx, jy, yaw, heading, side):
    p = P
    nominal = (0.3 * x, -0.2 * y)
    pv = plan_preview(p, (x, y, z), (vx, vy, vz), nominal=nominal, joystick=(jx, jy, yaw),
                      heading=heading, side=side)  # fmt: skip
    T, g = p.T_s, p.g
    # TD1: ballistic prediction, Eqs. (5)-(7)
    z1, dt1, vz1 = touchdown_ref(p, z, vz)
    assert pv.dt_td1 == pytest.approx(dt1, abs=1e-9)
    np.testing.assert_allclose(pv.x_td1, (x + vx * dt1, y + vy * dt1, z1), atol=1e-9)
    np.testing.assert_allclose(pv.v_td1, (vx, vy, vz1), atol=1e-9)
    # stance 1, vertical: Eq. (8) and the apex of Eq. (15)
    p0, v0, a0 = rows(0.0, 4)
    assert (p0 @ pv.pz1, v0 @ pv.pz1, a0 @ pv.pz1) == pytest.approx((z1, vz1, -g), abs=1e-9)
    zto, vzto, azto = end_state(pv.pz1, 4, T)
    assert azto == pytest.approx(-g, abs=1e-9)
    assert zto + vzto**2 / (2 * g) == pytest.approx(p.z_floor + p.dz_apex, abs=1e-9)
    # flight 1 reaches TD2 after flight_time1
    z2, tf1, vz2 = touchdown_ref(p, zto, vzto)
    assert pv.flight_time1 == pytest.approx(tf1, abs=1e-9)
    # joystick target at TD2 (Sec. III-G): extrapolated nominal CoM plus the sway of leg 2
    d2 = dt1 + T + tf1
    h2 = heading + yaw * d2
    want2 = (np.array(nominal) + np.array([jx, jy]) * d2
             - side * p.dx_com_TD * np.array([-np.sin(h2), np.cos(h2)]))  # fmt: skip
    np.testing.assert_allclose(pv.target2, want2, atol=1e-9)
    # stance 1, horizontal: Eq. (19) with Eq. (18) at the TD2 target
    for i, pchi in enumerate((pv.px1, pv.py1)):
        p0, v0, a0 = rows(0.0, 5)
        chi_to, chid_to, chidd_to = end_state(pchi, 5, T)
        assert (p0 @ pchi, v0 @ pchi, a0 @ pchi, chidd_to) == pytest.approx(
            (pv.x_td1[i], pv.v_td1[i], 0.0, 0.0), abs=1e-9)  # fmt: skip
        assert chi_to + tf1 * chid_to == pytest.approx(pv.target2[i], abs=1e-9)
    # stance 2 starts from the predicted TD2 state and ends at the TD3 target
    p0, v0, _ = rows(0.0, 4)
    assert (p0 @ pv.pz2, v0 @ pv.pz2) == pytest.approx((z2, vz2), abs=1e-9)
    zto2, vzto2, _ = end_state(pv.pz2, 4, T)
    _, tf2, _ = touchdown_ref(p, zto2, vzto2)
    for i, (p1, p2) in enumerate(((pv.px1, pv.px2), (pv.py1, pv.py2))):
        _, chid_to, _ = end_state(p1, 5, T)
        p0, v0, _ = rows(0.0, 5)
        assert (p0 @ p2, v0 @ p2) == pytest.approx((pv.target2[i], chid_to), abs=1e-9)
        chi3, chid3, _ = end_state(p2, 5, T)
        assert chi3 + tf2 * chid3 == pytest.approx(pv.target3[i], abs=1e-9)
    # foot targets: the mean CMPs of the stances (Sec. III-E, Eq. 22)
    assert pv.foot1 == pytest.approx([mean_cmp_ref(p, pv.px1, pv.pz1),
                                      mean_cmp_ref(p, pv.py1, pv.pz1)], abs=1e-9)  # fmt: skip
    assert pv.foot2 == pytest.approx([mean_cmp_ref(p, pv.px2, pv.pz2),
                                      mean_cmp_ref(p, pv.py2, pv.pz2)], abs=1e-9)  # fmt: skip


def test_at_touchdown_the_state_itself_is_touchdown():
    pv = plan_preview(P, (0.1, 0.0, 1.0), (2.0, 0.0, -1.4), at_touchdown=True)
    assert pv.dt_td1 == 0.0
    np.testing.assert_array_equal(pv.x_td1, (0.1, 0.0, 1.0))
    np.testing.assert_array_equal(pv.v_td1, (2.0, 0.0, -1.4))


def test_standing_still_hops_in_place_with_sway():
    """No joystick: the CoM at TD2 is the nominal point offset by the sway of the next leg."""
    pv = plan_preview(P, (0.0, 0.0, 1.1), (0.0, 0.0, 0.0), side=1)
    np.testing.assert_allclose(pv.target2, (0.0, -P.dx_com_TD), atol=1e-12)
    np.testing.assert_allclose(pv.target3, (0.0, P.dx_com_TD), atol=1e-12)


def test_invalid_and_infeasible_inputs():
    with pytest.raises(InvalidParameter, match="side"):
        plan_preview(P, (0, 0, 1.1), (0, 0, 0), side=0)
    with pytest.raises(InvalidParameter, match="vel"):
        plan_preview(P, (0, 0, 1.1), (0, float("nan"), 0))
    with pytest.raises(InfeasiblePlan, match="touchdown_below_floor"):
        plan_preview(P, (0, 0, 0.04), (0, 0, 0))

"""BIDController from a user's own loop: it reproduces simulate(), and its events behave."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.bid import BIDController, BIDParams, InfeasiblePlan, simulate
from runlab.bid.controller import FLIGHT, STANCE
from runlab.bid.plant import WindowForce
from runlab.bid.steering import Piecewise, constant
from runlab.errors import InvalidParameter

from .reference import rows


# ------------------------------------------------------------------ a user's own simulator
# Plain Python: its own ballistic flight, guard crossing, point-foot projection and RK4.
def own_ballistic(s, h, fe, m, g):
    a = (fe[0] / m, fe[1] / m, fe[2] / m - g)
    pos = [s[i] + h * (s[3 + i] + 0.5 * a[i] * h) for i in range(3)]
    vel = [s[3 + i] + a[i] * h for i in range(3)]
    return np.array(pos + vel)


def own_crossing(z, vz, az, z_td, h):
    """First time in [0, h] at which z(t) reaches z_td from above, or None."""
    if z <= z_td and vz < 0.0:
        return 0.0
    if az == 0.0:
        tau = (z_td - z) / vz if vz < 0.0 else -1.0
        return tau if 0.0 <= tau <= h else None
    disc = vz * vz - 2.0 * az * (z - z_td)
    if disc < 0.0:
        return None
    roots = sorted([(-vz - math.sqrt(disc)) / az, (-vz + math.sqrt(disc)) / az])
    return next((r for r in roots if 0.0 <= r <= h and vz + az * r < 0.0), None)


def own_leg(f, s, foot, projection):
    """A massless point-foot leg can only push along itself (Eq. 29)."""
    if not projection:
        return tuple(f)
    u = [foot[i] - s[i] for i in range(3)]
    norm = math.sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
    u = [c / norm for c in u]
    along = min(u[0] * f[0] + u[1] * f[1] + u[2] * f[2], 0.0)
    return tuple(along * c for c in u)


def own_rk4(s, h, forces, foot, fe, m, g, projection):
    def deriv(x, f):
        fl = own_leg(f, x, foot, projection)
        return np.array([x[3], x[4], x[5], (fl[0] + fe[0]) / m, (fl[1] + fe[1]) / m,
                         (fl[2] + fe[2]) / m - g])  # fmt: skip

    k1 = deriv(s, forces[0])
    k2 = deriv(s + 0.5 * h * k1, forces[1])
    k3 = deriv(s + 0.5 * h * k2, forces[1])
    k4 = deriv(s + h * k3, forces[2])
    return s + h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0


def own_loop(p, duration, dt, joystick, force, pos0, vel0, first_leg=0, heading0=0.0,
             touchdown_guard="predicted"):  # fmt: skip
    m, g = p.m, p.g
    ctrl = BIDController(p, joystick, first_leg=first_leg, heading0=heading0, dt=dt,
                         touchdown_guard=touchdown_guard)  # fmt: skip
    s = np.array([*pos0, *vel0], dtype=float)
    ctrl.start(0.0, s)
    log = {k: [] for k in ("t", "state", "phase", "leg", "feet", "targets", "fcmd", "fleg",
                           "nominal", "t_td", "td_state", "foot", "t_to")}  # fmt: skip
    n = round(duration / dt)
    for k in range(n + 1):
        t = k * dt
        cmd = ctrl.control(t, s)
        fleg = own_leg(cmd.force, s, ctrl.foot, p.projection) if cmd.phase == STANCE else (
            0.0, 0.0, 0.0)  # fmt: skip
        for key, v in (("t", t), ("state", s.copy()), ("phase", cmd.phase), ("leg", cmd.leg),
                       ("feet", cmd.feet), ("targets", cmd.foot_targets), ("fcmd", cmd.force),
                       ("fleg", fleg), ("nominal", ctrl.nominal)):  # fmt: skip
            log[key].append(v)
        if k == n:
            break
        fe = np.asarray(force(t), dtype=float)  # held over the tick
        rem, tt = dt, t
        while rem > 1e-14:
            if ctrl.phase == FLIGHT:
                tau = own_crossing(s[2], s[5], fe[2] / m - g, ctrl.touchdown_height(s), rem)
                h = rem if tau is None else tau
                s = own_ballistic(s, h, fe, m, g)
                tt += h
                rem -= h
                if tau is None:
                    break
                log["foot"].append(ctrl.touchdown(tt, s))
                log["t_td"].append(tt)
                log["td_state"].append(s.copy())
            else:
                ts = ctrl.stance_time
                h = min(rem, ctrl.stance_time_left)
                forces = [ctrl.leg_force(ts), ctrl.leg_force(ts + 0.5 * h), ctrl.leg_force(ts + h)]
                s = own_rk4(s, h, forces, ctrl.foot, fe, m, g, p.projection)
                tt += h
                rem -= h
                if ctrl.advance(tt, h):
                    log["t_to"].append(tt)
    return {k: np.array(v) for k, v in log.items()}


SCENARIOS = {
    "joystick and push, Eq. (29)": dict(
        p=BIDParams(), duration=4.0, dt=1e-3,
        joystick=Piecewise((0.0, 1.0, 2.5), ((0.0, 0.0, 0.0), (2.0, 0.3, 0.3),
                                             (1.0, -0.4, -0.4))),
        force=WindowForce((40.0, -60.0, -80.0), 1.2, 2.8), pos0=(0.1, -0.2, 1.25),
        vel0=(0.4, 0.1, -0.3), first_leg=1, heading0=0.2),
    "no projection, desired guard, 2 ms": dict(
        p=BIDParams(projection=False, T_s=0.2, n_cmp=7), duration=3.0, dt=2e-3,
        joystick=constant(1.5, 0.0, 0.4), force=WindowForce((0.0, 30.0, 0.0), 0.5, 2.0),
        pos0=(0.0, 0.0, 1.1), vel0=(0.0, 0.0, 0.0), touchdown_guard="desired"),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_own_loop_reproduces_simulate(name):
    """The controller taken into another simulator: same ticks, states, forces, events."""
    c = SCENARIOS[name]
    run = simulate(c["p"], duration=c["duration"], dt=c["dt"], joystick=c["joystick"],
                   external_force=c["force"], pos0=c["pos0"], vel0=c["vel0"],
                   heading0=c.get("heading0", 0.0), first_leg=c.get("first_leg", 0),
                   touchdown_guard=c.get("touchdown_guard", "predicted"))  # fmt: skip
    own = own_loop(c["p"], c["duration"], c["dt"], c["joystick"], c["force"], c["pos0"],
                   c["vel0"], c.get("first_leg", 0), c.get("heading0", 0.0),
                   c.get("touchdown_guard", "predicted"))  # fmt: skip
    assert not run.fell and run.stances["t_td"].size >= 6
    tol = dict(rtol=0.0, atol=1e-9)
    np.testing.assert_array_equal(own["t"], run.t)
    np.testing.assert_array_equal(own["phase"], run.phase)
    np.testing.assert_array_equal(own["leg"], run.leg)
    np.testing.assert_allclose(own["state"], np.hstack([run.pos, run.vel]), **tol)
    np.testing.assert_allclose(own["feet"], run.feet, **tol)
    np.testing.assert_allclose(own["targets"], run.foot_targets, **tol)
    np.testing.assert_allclose(own["fcmd"], run.force_cmd, rtol=0.0, atol=1e-7)  # [N]
    np.testing.assert_allclose(own["fleg"], run.force_leg, rtol=0.0, atol=1e-7)
    np.testing.assert_allclose(own["nominal"][:, :2], run.ref_pos, **tol)
    np.testing.assert_allclose(own["nominal"][:, 2], run.ref_heading, **tol)
    st = run.stances
    np.testing.assert_allclose(own["t_td"], st["t_td"], **tol)
    np.testing.assert_allclose(own["td_state"], st["td_state"], **tol)
    np.testing.assert_allclose(own["foot"], st["foot"], **tol)
    np.testing.assert_allclose(own["t_to"], st["t_to"][: own["t_to"].size], **tol)


# ------------------------------------------------------------------ events and commands
def _flight_to_touchdown(p=None, state=(0.0, 0.0, 1.3, 1.0, 0.2, 0.0), joystick=None):
    """Drive the controller with exact ballistics (no disturbance) to its first touchdown."""
    p = BIDParams() if p is None else p
    ctrl = BIDController(p, joystick)
    s = np.array(state)
    ctrl.start(0.0, s)
    ctrl.control(0.0, s)
    z_td = ctrl.touchdown_height(s)
    tau = own_crossing(s[2], s[5], -p.g, z_td, 10.0)
    s = own_ballistic(s, tau, np.zeros(3), p.m, p.g)
    return ctrl, s, tau


def test_touchdown_plans_from_the_touchdown_state_and_puts_the_foot_at_the_mean_cmp():
    p = BIDParams()
    ctrl, s, tau = _flight_to_touchdown(p, joystick=constant(1.0))
    foot = ctrl.touchdown(tau, s)
    assert ctrl.phase == STANCE and ctrl.stance_time == 0.0 and ctrl.touchdown_time == tau
    plan = ctrl.plan
    pz, px, py = plan[:5], plan[5:11], plan[11:]
    p0, v0, a0 = rows(0.0, 4)
    assert (p0 @ pz, v0 @ pz, a0 @ pz) == pytest.approx((s[2], s[5], -p.g), abs=1e-12)
    p0, v0, _ = rows(0.0, 5)
    assert (p0 @ px, v0 @ px, p0 @ py, v0 @ py) == pytest.approx((s[0], s[3], s[1], s[4]))
    # the foot is on the floor at the mean CMP of the plan (Eqs. 21-22)
    tm = (np.arange(p.n_cmp) + 0.5) * p.T_s / p.n_cmp
    cmp = [[(rows(t, 5)[0] @ c) - (rows(t, 4)[0] @ pz - p.z_floor) * (rows(t, 5)[2] @ c)
            / (rows(t, 4)[2] @ pz + p.g) for t in tm] for c in (px, py)]  # fmt: skip
    np.testing.assert_allclose(foot, (np.mean(cmp[0]), np.mean(cmp[1]), p.z_floor), atol=1e-12)
    np.testing.assert_array_equal(ctrl.feet[ctrl.leg], foot)


def test_leg_force_is_eq_28():
    p = BIDParams()
    ctrl, s, tau = _flight_to_touchdown(p)
    ctrl.touchdown(tau, s)
    plan = ctrl.plan
    for ts in np.linspace(0.0, p.T_s, 7):
        acc = [rows(ts, 4)[2] @ plan[:5], rows(ts, 5)[2] @ plan[5:11], rows(ts, 5)[2] @ plan[11:]]
        want = p.m * np.array([acc[1], acc[2], acc[0] + p.g])
        np.testing.assert_allclose(ctrl.leg_force(ts), want, rtol=1e-12, atol=1e-9)
    # zero at touchdown and take-off: the boundary conditions of Eqs. (8), (19)
    np.testing.assert_allclose(ctrl.leg_force(0.0), 0.0, atol=1e-9)
    np.testing.assert_allclose(ctrl.leg_force(p.T_s), 0.0, atol=1e-9)


def test_advance_takes_off_after_the_stance_time_and_switches_legs():
    p = BIDParams()
    ctrl, s, tau = _flight_to_touchdown(p)
    foot = ctrl.touchdown(tau, s)
    leg = ctrl.leg
    t = tau
    steps = 0
    while True:
        h = min(0.01, ctrl.stance_time_left)
        t += h
        steps += 1
        if ctrl.advance(t, h):
            break
        assert ctrl.phase == STANCE
    assert steps == 15 and ctrl.phase == FLIGHT and ctrl.leg == 1 - leg
    assert t == pytest.approx(tau + p.T_s)
    # the stance foot lifts off at take-off: the next flight tick swings it from there
    cmd = ctrl.control(t, s)
    np.testing.assert_allclose(cmd.feet[leg], foot, atol=1e-12)


def test_guard_heights():
    p = BIDParams()
    s = np.array([0.0, 0.0, 1.05, 0.0, 0.0, 0.0])  # apex 1.05 m: Eq. (7) lowers z_TD to 1.0
    ctrl = BIDController(p)
    ctrl.start(0.0, s)
    assert ctrl.touchdown_height(s) == pytest.approx(min(p.dz_TD, 1.05 - p.d_apex_TD_min))
    s[2] = 0.9  # below the desired height: the apex rule of Eq. (7)
    assert ctrl.touchdown_height(s) == pytest.approx(0.9 - p.d_apex_TD_min)
    desired = BIDController(p, touchdown_guard="desired")
    desired.start(0.0, s)
    assert desired.touchdown_height(s) == p.z_floor + p.dz_TD


def test_misuse_and_infeasible_states_raise():
    ctrl = BIDController()
    s = np.array([0.0, 0.0, 1.1, 0.0, 0.0, 0.0])
    with pytest.raises(InvalidParameter, match="start"):
        ctrl.control(0.0, s)
    ctrl.start(0.0, s)
    for call in (lambda: ctrl.leg_force(0.0), lambda: ctrl.advance(0.0, 1e-3)):
        with pytest.raises(InvalidParameter, match="stance"):
            call()
    with pytest.raises(InvalidParameter, match="state"):
        ctrl.control(0.0, (0.0, 0.0, math.nan, 0.0, 0.0, 0.0))
    low = np.array([0.0, 0.0, 0.04, 0.0, 0.0, 0.0])  # the apex is too low for any touchdown
    ctrl.start(0.0, low)
    with pytest.raises(InfeasiblePlan, match="touchdown_below_floor"):
        ctrl.control(0.0, low)
    for kw in ({"dt": 0.0}, {"dt": 1.0}, {"first_leg": 2}, {"touchdown_guard": "x"},
               {"heading0": math.inf}):  # fmt: skip
        with pytest.raises(InvalidParameter):
            BIDController(BIDParams(), **kw)

"""Extended-SLIP return map and single-step simulation against independent references.

The reference here integrates the stance ODE of Eq. (1) with shifted damping
(READING-NOTES item 1) with SciPy's DOP853 at tight tolerances, from a touchdown state
built from the closed-form flight (READING-NOTES item 3), and shares no code with the
compiled Dormand-Prince integrator under test. The state is augmented with the work of
the damper, ``W' = F_damper r'`` with ``F_damper = -d (r' - r'_td)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from runlab.errors import InvalidParameter, RunlabError
from runlab.slip import (
    ApexState,
    SlipParams,
    StanceOptions,
    StepFailure,
    return_map,
    simulate_step,
)
from runlab.slip.model import apex_energy, leg_force, stance_energy

HUMAN = SlipParams.human()
ROBOT = SlipParams.robot()


# --- independent reference ------------------------------------------------------------------


def ref_touchdown(p: SlipParams, apex: ApexState, a: float) -> np.ndarray:
    """Foot-relative touchdown state from the closed-form fall (foot ahead by l0 cos a)."""
    l0, g = p.rest_length, p.gravity
    drop = apex.height - l0 * math.sin(a)
    return np.array([-l0 * math.cos(a), l0 * math.sin(a), apex.speed, -math.sqrt(2 * g * drop)])


@dataclass
class RefStance:
    sol: object  # OdeResult with dense output
    rdot_td: float
    t_lo: float | None  # liftoff time (event F = 0, falling), None if no liftoff
    z_lo: np.ndarray | None  # [x, y, vx, vy, W] at liftoff
    p: SlipParams
    d: float

    def force(self, z: np.ndarray) -> np.ndarray:
        """Leg force of Eq. (1) for states z[:4, ...]."""
        x, y, vx, vy = z[0], z[1], z[2], z[3]
        r = np.hypot(x, y)
        rdot = (x * vx + y * vy) / r
        return -self.p.stiffness * (r - self.p.rest_length) - self.d * (rdot - self.rdot_td)

    def force_at(self, t: float) -> float:
        return float(self.force(self.sol.sol(t)))

    def rhs(self, z: np.ndarray) -> np.ndarray:
        p = self.p
        x, y, vx, vy = z[0], z[1], z[2], z[3]
        r = np.hypot(x, y)
        rdot = (x * vx + y * vy) / r
        f = -p.stiffness * (r - p.rest_length) - self.d * (rdot - self.rdot_td)
        return np.array([vx, vy, f * x / (p.mass * r), f * y / (p.mass * r) - p.gravity])


def ref_stance(
    p: SlipParams, s0: np.ndarray, d: float, t_end: float | None = None, terminal: bool = True
) -> RefStance:
    """Stance from foot-relative touchdown state ``s0`` with SciPy DOP853 (rtol = atol = 1e-12).

    Liftoff is the first falling zero of F after a short blind interval (F(0) = 0 is the
    touchdown itself); a terminal event on ``y = 0`` marks the COM reaching the ground.
    With ``terminal=False`` the integration runs on past liftoff to ``t_end``.
    """
    m, k, l0, g = p.mass, p.stiffness, p.rest_length, p.gravity
    rdot_td = float((s0[0] * s0[2] + s0[1] * s0[3]) / math.hypot(s0[0], s0[1]))
    tau = math.sqrt(m / k)

    def fun(t, z):
        x, y, vx, vy = z[:4]
        r = math.hypot(x, y)
        rdot = (x * vx + y * vy) / r
        f_damp = -d * (rdot - rdot_td)
        f = -k * (r - l0) + f_damp
        return [vx, vy, f * x / (m * r), f * y / (m * r) - g, f_damp * rdot]

    def liftoff(t, z):
        if t < 1e-6 * tau:
            return 1.0
        x, y, vx, vy = z[:4]
        r = math.hypot(x, y)
        return -k * (r - l0) - d * ((x * vx + y * vy) / r - rdot_td)

    liftoff.terminal = terminal
    liftoff.direction = -1

    def ground(t, z):
        return z[1]

    ground.terminal = True
    ground.direction = -1

    sol = solve_ivp(
        fun,
        (0.0, 50 * tau if t_end is None else t_end),
        np.r_[s0, 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        dense_output=True,
        events=[liftoff, ground],
    )
    assert sol.status in (0, 1), sol.message
    if len(sol.t_events[0]):
        t_lo, z_lo = float(sol.t_events[0][0]), sol.y_events[0][0]
    else:
        t_lo, z_lo = None, None
    return RefStance(sol=sol, rdot_td=rdot_td, t_lo=t_lo, z_lo=z_lo, p=p, d=d)


def bisect_liftoff(ref: RefStance, lo: float, hi: float, iters: int = 80) -> float:
    """Plain bisection of F(t) = 0 on the reference's dense solution, in [lo, hi]."""
    assert ref.force_at(lo) > 0.0 > ref.force_at(hi)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if ref.force_at(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def foot_frame(step) -> np.ndarray:
    return step.stance_states - np.array([step.foot_x, 0.0, 0.0, 0.0])


# Standard cases: (params, apex, touchdown angle).
CASES = {
    "human-1m-5ms": (HUMAN, ApexState(1.0, 5.0), 1.187),
    "robot-0.8m-2ms": (ROBOT, ApexState(0.8, 2.0), 1.25),
}
DAMPED = [
    ("human-1m-5ms", 300.0),
    ("human-1m-5ms", -300.0),
    ("human-1m-5ms", 100.0),
    ("robot-0.8m-2ms", 500.0),
    ("robot-0.8m-2ms", -200.0),
]


# --- energy ---------------------------------------------------------------------------------


@pytest.mark.parametrize("case", list(CASES))
def test_energy_conserved_without_damping(case: str) -> None:
    p, apex, a = CASES[case]
    step = simulate_step(p, apex, 0.0, a)
    e = stance_energy(p, foot_frame(step))
    e0 = apex_energy(p, apex)
    assert len(e) > 20
    np.testing.assert_allclose(e, e0, rtol=1e-8, atol=0)
    assert apex_energy(p, step.next_apex) == pytest.approx(e0, rel=1e-8, abs=0)
    # Independent bookkeeping of the same energy, from the world-frame states.
    s = step.stance_states
    r = np.hypot(s[:, 0] - step.foot_x, s[:, 1])
    e_world = (
        0.5 * p.mass * (s[:, 2] ** 2 + s[:, 3] ** 2)
        + p.mass * p.gravity * s[:, 1]
        + 0.5 * p.stiffness * (r - p.rest_length) ** 2
    )
    np.testing.assert_allclose(e_world, e0, rtol=1e-8, atol=0)


@pytest.mark.parametrize(("case", "d"), DAMPED)
def test_damper_work_matches_independent_integral(case: str, d: float) -> None:
    """Energy change of a damped step equals the work of F_damper = -d (r' - r'_td).

    Over stance, the mechanical energy (kinetic + gravity + spring) changes by exactly the
    damper work ``W = int F_damper r' dt``. The apex energy changes by ``W`` minus the spring
    energy left in the leg at liftoff: with ``d != 0`` liftoff (``F = 0``) happens at
    ``k (l0 - r) = d (r' - r'_td) != 0``, not at ``r = l0``, and the massless leg takes that
    energy away.
    """
    p, apex, a = CASES[case]
    ref = ref_stance(p, ref_touchdown(p, apex, a), d)
    assert ref.t_lo is not None
    work = ref.z_lo[4]
    r_lo = math.hypot(ref.z_lo[0], ref.z_lo[1])
    spring_lo = 0.5 * p.stiffness * (r_lo - p.rest_length) ** 2
    assert spring_lo > 1e-3 * abs(work)  # the correction is not negligible here

    step = simulate_step(p, apex, d, a)
    de_apex = apex_energy(p, step.next_apex) - apex_energy(p, apex)
    # Positive damping removes energy, negative damping injects it.
    assert np.sign(de_apex) == -np.sign(d)
    assert np.sign(work) == -np.sign(d)
    assert de_apex == pytest.approx(work - spring_lo, rel=1e-6)

    # Stance energy along the recorded steps tracks the cumulative damper work.
    e = stance_energy(p, foot_frame(step))
    w_ref = ref.sol.sol(step.stance_t)[4]
    np.testing.assert_allclose(e - e[0], w_ref, rtol=0, atol=1e-6 * abs(work))
    assert e[-1] - e[0] == pytest.approx(work, rel=1e-6)


# --- events ---------------------------------------------------------------------------------


@pytest.mark.parametrize(("case", "d"), [("human-1m-5ms", 0.0), ("robot-0.8m-2ms", 0.0), *DAMPED])
def test_event_times_match_independent_bisection(case: str, d: float) -> None:
    p, apex, a = CASES[case]
    x0 = 2.5
    step = simulate_step(p, apex, d, a, x0=x0)
    g, l0 = p.gravity, p.rest_length

    # Touchdown: closed-form fall to l0 sin(a).
    t_td = math.sqrt(2 * (apex.height - l0 * math.sin(a)) / g)
    assert step.t_touchdown == pytest.approx(t_td, abs=1e-12, rel=0)
    s_td = ref_touchdown(p, apex, a)
    assert step.foot_x == pytest.approx(x0 + apex.speed * t_td + l0 * math.cos(a), abs=1e-12)
    shift = np.array([step.foot_x, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(step.touchdown_state, s_td + shift, rtol=0, atol=1e-12)
    assert step.rdot_td == pytest.approx(
        -math.cos(a) * apex.speed + math.sin(a) * s_td[3], abs=1e-12
    )

    # Liftoff: bisection of F(t) = 0 on the reference dense solution.
    t_guess = ref_stance(p, s_td, d).t_lo
    ref = ref_stance(p, s_td, d, t_end=1.3 * t_guess, terminal=False)
    assert ref.sol.t[-1] == 1.3 * t_guess
    t_lo = bisect_liftoff(ref, 0.7 * t_guess, 1.3 * t_guess)
    assert step.t_liftoff - step.t_touchdown == pytest.approx(t_lo, abs=1e-9, rel=0)
    np.testing.assert_allclose(step.liftoff_state, ref.sol.sol(t_lo)[:4] + shift, rtol=0, atol=1e-9)
    f_lo = leg_force(p, step.liftoff_state - shift, d, step.rdot_td)
    assert abs(f_lo) < 1e-6 * p.stiffness * p.rest_length

    # Next apex: ballistic rise from the reference liftoff state.
    z = ref.sol.sol(t_lo)
    assert z[3] > 0
    y1 = z[1] + z[3] ** 2 / (2 * g)
    assert step.next_apex.height == pytest.approx(y1, rel=1e-9)
    assert step.next_apex.speed == pytest.approx(z[2], rel=1e-9)
    assert step.t_apex - step.t_liftoff == pytest.approx(z[3] / g, rel=1e-9)
    pos, vel, _ = step.com_state(step.t_apex)
    assert vel[1] == pytest.approx(0.0, abs=1e-12)
    assert pos[1] == pytest.approx(step.next_apex.height, abs=1e-12)


# --- integrator independence ----------------------------------------------------------------


@pytest.mark.parametrize(
    "options",
    [StanceOptions(rtol=1e-13, atol=1e-14), StanceOptions(max_step_scale=0.005)],
    ids=["tight-tol", "small-steps"],
)
@pytest.mark.parametrize(("case", "d"), [("human-1m-5ms", 0.0), ("robot-0.8m-2ms", 0.0), *DAMPED])
def test_return_map_independent_of_integrator_options(case, d, options) -> None:
    p, apex, a = CASES[case]
    base = return_map(p, apex, d, a)
    fine = return_map(p, apex, d, a, options=options)
    assert fine.height == pytest.approx(base.height, rel=1e-8)
    assert fine.speed == pytest.approx(base.speed, rel=1e-8)


@pytest.mark.parametrize(("case", "d"), [("human-1m-5ms", 0.0), ("robot-0.8m-2ms", 0.0), *DAMPED])
def test_return_map_equals_simulate_step_exactly(case: str, d: float) -> None:
    p, apex, a = CASES[case]
    r = return_map(p, apex, d, a)
    step = simulate_step(p, apex, d, a, x0=-1.25)
    assert r.height == step.next_apex.height
    assert r.speed == step.next_apex.speed


# --- dense output ---------------------------------------------------------------------------


@pytest.mark.parametrize(("case", "d"), [("human-1m-5ms", 0.0), *DAMPED[:2], DAMPED[3]])
def test_com_state_interpolation_matches_reference(case: str, d: float) -> None:
    p, apex, a = CASES[case]
    step = simulate_step(p, apex, d, a, x0=0.7)
    ref = ref_stance(p, ref_touchdown(p, apex, a), d)
    tm = 0.5 * (step.stance_t[1:] + step.stance_t[:-1])
    pos, vel, acc = step.com_state(step.t_touchdown + tm)
    z = ref.sol.sol(tm)
    np.testing.assert_allclose(pos[:, 0] - step.foot_x, z[0], rtol=0, atol=1e-8)
    np.testing.assert_allclose(pos[:, 1], z[1], rtol=0, atol=1e-8)
    np.testing.assert_allclose(vel, z[2:4].T, rtol=0, atol=1e-7)
    acc_ref = np.array([ref.rhs(z[:, i])[2:] for i in range(z.shape[1])])
    np.testing.assert_allclose(acc, acc_ref, rtol=0, atol=1e-5)
    # Recorded nodes themselves.
    zn = ref.sol.sol(step.stance_t)
    np.testing.assert_allclose(foot_frame(step), zn[:4].T, rtol=0, atol=1e-8)
    # Leg force along the step: zero in flight, F of Eq. (1) in stance.
    f = step.leg_force(step.t_touchdown + tm)
    np.testing.assert_allclose(f, np.maximum(ref.force(z), 0), rtol=0, atol=1e-4)
    assert np.all(f[1:-1] > 0)


@pytest.mark.parametrize(("case", "d"), [("human-1m-5ms", 0.0), *DAMPED])
def test_com_state_at_equals_the_vectorised_dense_output(case: str, d: float) -> None:
    """The compiled scalar path gives the numbers of ``com_state``, and clamps."""
    p, apex, a = CASES[case]
    step = simulate_step(p, apex, d, a, x0=0.3)
    ts = np.concatenate([np.linspace(0.0, step.t_apex, 401), step.t_touchdown + step.stance_t,
                         [step.t_touchdown, step.t_liftoff]])  # fmt: skip
    ts = np.clip(ts, 0.0, step.t_apex)
    pos, vel, acc = step.com_state(ts)
    for i, t in enumerate(ts):
        for got, want in zip(step.com_state_at(t), (pos, vel, acc), strict=True):
            assert np.array_equal(got, want[i])
    # Any shape of times: t.shape + (2,).
    grid = ts[: ts.size // 6 * 6].reshape(2, 3, -1)
    for got, want in zip(step.com_state(grid), (pos, vel, acc), strict=True):
        assert got.shape == (*grid.shape, 2)
        assert np.array_equal(got.reshape(-1, 2), want[: grid.size])
    for t_out, t_in in [(-1.0, 0.0), (step.t_apex + 1.0, step.t_apex)]:
        for got, want in zip(step.com_state_at(t_out), step.com_state(t_in), strict=True):
            assert np.array_equal(got, want)


def test_com_state_flight_is_ballistic() -> None:
    p, apex, a = CASES["human-1m-5ms"]
    step = simulate_step(p, apex, 200.0, a, x0=1.0)
    g = p.gravity
    t = np.linspace(0, step.t_touchdown, 7)[:-1]
    pos, vel, acc = step.com_state(t)
    np.testing.assert_allclose(pos[:, 0], 1.0 + apex.speed * t, atol=1e-12)
    np.testing.assert_allclose(pos[:, 1], apex.height - 0.5 * g * t**2, atol=1e-12)
    np.testing.assert_allclose(vel[:, 1], -g * t, atol=1e-12)
    np.testing.assert_allclose(acc, np.tile([0.0, -g], (len(t), 1)), atol=1e-12)
    lo = step.liftoff_state
    t = np.linspace(step.t_liftoff, step.t_apex, 7)[1:]
    tu = t - step.t_liftoff
    pos, vel, acc = step.com_state(t)
    np.testing.assert_allclose(pos[:, 0], lo[0] + lo[2] * tu, atol=1e-12)
    np.testing.assert_allclose(pos[:, 1], lo[1] + lo[3] * tu - 0.5 * g * tu**2, atol=1e-12)
    np.testing.assert_allclose(vel[:, 1], lo[3] - g * tu, atol=1e-12)
    np.testing.assert_allclose(step.leg_force(t), 0.0)


@pytest.mark.parametrize(("case", "d"), [("human-1m-5ms", 0.0), *DAMPED])
def test_com_state_continuous_at_touchdown_and_liftoff(case: str, d: float) -> None:
    p, apex, a = CASES[case]
    step = simulate_step(p, apex, d, a)
    eps = 1e-9
    for t_ev, s_ev in [
        (step.t_touchdown, step.touchdown_state),
        (step.t_liftoff, step.liftoff_state),
    ]:
        pos, vel, acc = step.com_state(np.array([t_ev - eps, t_ev, t_ev + eps]))
        np.testing.assert_allclose(pos[1], s_ev[:2], rtol=0, atol=1e-10)
        np.testing.assert_allclose(vel[1], s_ev[2:], rtol=0, atol=1e-8)
        np.testing.assert_allclose(pos, np.tile(s_ev[:2], (3, 1)), rtol=0, atol=10 * eps)
        np.testing.assert_allclose(vel, np.tile(s_ev[2:], (3, 1)), rtol=0, atol=1e-6)
        # F = 0 at both events, so the acceleration is continuous too: (0, -g).
        np.testing.assert_allclose(acc, np.tile([0.0, -p.gravity], (3, 1)), rtol=0, atol=1e-3)
        assert step.leg_force(t_ev) == pytest.approx(0.0, abs=1e-6 * p.stiffness)


def test_sample_includes_events_and_flags_stance() -> None:
    p, apex, a = CASES["robot-0.8m-2ms"]
    step = simulate_step(p, apex, 100.0, a)
    s = step.sample(dt=2e-3)
    t = s["t"]
    assert np.all(np.diff(t) > 0)
    for t_ev in (0.0, step.t_touchdown, step.t_liftoff, step.t_apex):
        assert np.any(t == t_ev)
    assert np.array_equal(s["stance"], (t >= step.t_touchdown) & (t <= step.t_liftoff))
    assert np.all(s["leg_force"][~s["stance"]] == 0.0)
    assert np.all(s["leg_force"] >= 0.0)
    assert s["pos"].shape == (len(t), 2) and s["vel"].shape == (len(t), 2)


# --- failures -------------------------------------------------------------------------------

SOFT = SlipParams(mass=80.0, stiffness=500.0, rest_length=1.0)

FAILURES = {
    # A very soft leg cannot stop the fall: the COM reaches the ground in stance.
    "soft-leg": (SOFT, ApexState(2.0, 1.0), 0.0, 1.2, "com_hits_ground"),
    # Strong damping and a flat leg: the COM still falls at liftoff (vy < 0).
    "flat-damped": (HUMAN, ApexState(1.0, 5.0), 1e4, 1.0, "no_apex"),
    # Flat leg at low speed, no damping: liftoff while descending.
    "flat-slow": (HUMAN, ApexState(1.0, 1.0), 0.0, 0.9, "no_apex"),
    # Huge damping at a fast touchdown: F' < 0 at F = 0 right after touchdown.
    "huge-damping": (HUMAN, ApexState(1.0, 5.0), 1e5, 1.2, "leg_would_pull"),
    # Large negative damping on a vertical hop: rddot = -g makes -d rddot < 0 dominate.
    "neg-damping-vertical": (HUMAN, ApexState(1.0, 0.0), -1e4, math.pi / 2, "leg_would_pull"),
    # Over-damped vertical hop: the COM creeps to the static equilibrium, F never returns to 0.
    "overdamped-vertical": (HUMAN, ApexState(1.0, 0.0), 1e5, math.pi / 2, "no_liftoff"),
    # Strongly negative damping (real positive roots): the leg runs away.
    "runaway": (HUMAN, ApexState(1.0, 5.0), -1e4, 1.0, "non_finite_state"),
    # Steep forward foot placement at 1 m/s: the mass is thrown backwards.
    "reversal": (HUMAN, ApexState(1.0, 1.0), 0.0, 1.0, "speed_reversal"),
}


@pytest.mark.parametrize("name", list(FAILURES))
def test_failures_raise_step_failure_with_reason(name: str) -> None:
    p, apex, d, a, reason = FAILURES[name]
    t_td = math.sqrt(2 * (apex.height - p.rest_length * math.sin(a)) / p.gravity)
    for fn in (return_map, simulate_step):
        with pytest.raises(StepFailure) as info:
            fn(p, apex, d, a)
        err = info.value
        assert isinstance(err, RunlabError)
        assert err.reason == reason
        assert str(err).startswith(reason)
        assert err.time is not None and err.time >= t_td - 1e-12


def test_failure_reasons_agree_with_reference_physics() -> None:
    """Each failure case really fails that way in the independent reference."""
    # com_hits_ground: the reference reaches y = 0 before any liftoff.
    p, apex, d, a, _ = FAILURES["soft-leg"]
    ref = ref_stance(p, ref_touchdown(p, apex, a), d)
    assert ref.t_lo is None and len(ref.sol.t_events[1]) == 1
    # no_apex: liftoff with vy <= 0.
    for name in ("flat-damped", "flat-slow"):
        p, apex, d, a, _ = FAILURES[name]
        ref = ref_stance(p, ref_touchdown(p, apex, a), d)
        assert ref.t_lo is not None and ref.z_lo[3] < 0
    # leg_would_pull: dF/dt at touchdown, from rddot = (|v|^2 - r'^2) / r - g sin(a).
    for name in ("huge-damping", "neg-damping-vertical"):
        p, apex, d, a, _ = FAILURES[name]
        s = ref_touchdown(p, apex, a)
        rdot = (s[0] * s[2] + s[1] * s[3]) / p.rest_length
        rddot = (s[2] ** 2 + s[3] ** 2 - rdot**2) / p.rest_length - p.gravity * math.sin(a)
        assert -p.stiffness * rdot - d * rddot < 0
    # no_liftoff: F stays positive for 50 sqrt(m/k) (the stance time bound).
    p, apex, d, a, _ = FAILURES["overdamped-vertical"]
    ref = ref_stance(p, ref_touchdown(p, apex, a), d)
    assert ref.t_lo is None and ref.sol.status == 0
    assert np.all(ref.force(ref.sol.y)[1:] > 0)
    # speed_reversal: liftoff rising, with negative forward speed.
    p, apex, d, a, _ = FAILURES["reversal"]
    ref = ref_stance(p, ref_touchdown(p, apex, a), d)
    assert ref.z_lo[3] > 0 and ref.z_lo[2] < 0


def test_allow_reversal_returns_reversed_apex() -> None:
    p, apex, d, a, _ = FAILURES["reversal"]
    r = return_map(p, apex, d, a, options=StanceOptions(allow_reversal=True))
    step = simulate_step(p, apex, d, a, options=StanceOptions(allow_reversal=True))
    ref = ref_stance(p, ref_touchdown(p, apex, a), d)
    z = ref.z_lo
    assert r.speed < 0
    assert r.speed == pytest.approx(z[2], rel=1e-8)
    assert r.height == pytest.approx(z[1] + z[3] ** 2 / (2 * p.gravity), rel=1e-8)
    assert step.next_apex == r


def test_reversal_check_is_on_sign_change_only() -> None:
    """Backward running (negative speed, foot behind) is fine: mirror of a forward step."""
    p, apex, a = CASES["human-1m-5ms"]
    fwd = return_map(p, apex, 150.0, a)
    bwd = return_map(p, ApexState(apex.height, -apex.speed), 150.0, math.pi - a)
    assert bwd.height == pytest.approx(fwd.height, rel=1e-10)
    assert bwd.speed == pytest.approx(-fwd.speed, rel=1e-10)


# --- invalid inputs -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("factory", "name"),
    [
        # Apex below the touchdown height l0 sin(a) = sin(1.2) = 0.932.
        (lambda: return_map(HUMAN, ApexState(0.9, 3.0), 0.0, 1.2), "apex.height"),
        (lambda: simulate_step(HUMAN, ApexState(0.9, 3.0), 0.0, 1.2), "apex.height"),
        (lambda: return_map(HUMAN, ApexState(1.0, 5.0), float("nan"), 1.2), "damping"),
        (lambda: return_map(HUMAN, ApexState(1.0, 5.0), float("inf"), 1.2), "damping"),
        (lambda: simulate_step(HUMAN, ApexState(1.0, 5.0), -float("inf"), 1.2), "damping"),
        (lambda: return_map(HUMAN, ApexState(1.0, 5.0), 0.0, 0.0), "touchdown_angle"),
        (lambda: return_map(HUMAN, ApexState(1.0, 5.0), 0.0, math.pi), "touchdown_angle"),
        (lambda: return_map(HUMAN, ApexState(1.0, 5.0), 0.0, -0.5), "touchdown_angle"),
        (lambda: return_map(HUMAN, ApexState(1.0, 5.0), 0.0, 4.0), "touchdown_angle"),
        (lambda: simulate_step(HUMAN, ApexState(1.0, 5.0), 0.0, math.nan), "touchdown_angle"),
        (lambda: simulate_step(HUMAN, ApexState(1.0, 5.0), 0.0, 1.2, x0=math.inf), "x0"),
    ],
)
def test_invalid_inputs_name_the_field(factory, name: str) -> None:
    with pytest.raises(InvalidParameter) as info:
        factory()
    err = info.value
    assert err.name == name
    assert name in str(err)
    assert isinstance(err, RunlabError)


def test_apex_at_touchdown_height_is_valid() -> None:
    """Touchdown right at the apex (zero fall) is allowed: l0 sin(a) == y0."""
    a = 1.2
    apex = ApexState(HUMAN.rest_length * math.sin(a), 4.0)
    step = simulate_step(HUMAN, apex, 0.0, a)
    assert step.t_touchdown == 0.0 and step.touchdown_state[3] == 0.0
    assert return_map(HUMAN, apex, 0.0, a) == step.next_apex


def test_com_state_rejects_times_outside_step() -> None:
    step = simulate_step(HUMAN, ApexState(1.0, 5.0), 0.0, 1.187)
    for t in (-1e-3, step.t_apex + 1e-3, math.nan):
        with pytest.raises(InvalidParameter) as info:
            step.com_state(t)
        assert info.value.name == "t"
    with pytest.raises(InvalidParameter) as info:
        step.sample(dt=0.0)
    assert info.value.name == "dt"

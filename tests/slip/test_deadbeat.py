"""Shifted-damping dead-beat policy (Secer & Cinar Eq. 5; READING-NOTES item 2).

Targets are reachable by construction, independently of the solver: a start apex and a
command ``(d, a)`` are drawn, and the target is the return map of that command. The solver
then has to find *a* command (not necessarily the drawn one) that reaches the target in
one step, which is checked by re-running the return map.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from runlab.errors import InvalidParameter, RunlabError, UnreachableTarget
from runlab.slip import ApexState, SlipParams, StepFailure, return_map
from runlab.slip.deadbeat import MIN_ANGLE, ZETA_BOUNDS, DeadbeatCommand, deadbeat_step

HUMAN = SlipParams.human()
ROBOT = SlipParams.robot()

# Operating ranges (brief; Secer & Cinar Fig. 5 for the robot).
RANGES = {
    "human": (HUMAN, (0.8, 1.3), (0.0, 6.0)),
    "robot": (ROBOT, (0.72, 0.9), (0.0, 4.0)),
}
ZETA = (-0.25, 0.25)  # drawn damping d / sqrt(k m) (critical damping is 2)
ANGLE_SPREAD = 0.15  # drawn angle: +-0.15 rad around a symmetric-stance angle
# [rad] below the angle that touches down at the apex. Closer than this the solver can miss
# reachable targets (test_near_apex_touchdown_targets, a known limitation).
TOUCHDOWN_MARGIN = 2e-3


def plausible_angle(p: SlipParams, y0: float, v0: float, frac: float) -> float | None:
    """A touchdown angle within ANGLE_SPREAD of the symmetric-stance angle for speed v0.

    Symmetric stance puts the foot half a stance ahead, ``l0 cos(a) = v T_st / 2`` with the
    vertical spring-mass stance time ``T_st = pi sqrt(m/k)``. The angle must let the foot
    touch down below the apex (``l0 sin(a) < y0``). ``frac`` in [0, 1] picks the angle.
    """
    t_st = math.pi * math.sqrt(p.mass / p.stiffness)
    a_sym = math.acos(min(0.95, v0 * t_st / (2 * p.rest_length)))
    lo, hi = a_sym - ANGLE_SPREAD, a_sym + ANGLE_SPREAD
    ratio = y0 / p.rest_length
    if ratio < 1.0:  # keep TOUCHDOWN_MARGIN from touching down at the apex (see the xfail)
        hi = min(hi, math.asin(ratio) - TOUCHDOWN_MARGIN)
    if hi <= lo:
        return None
    return lo + frac * (hi - lo)


def reachable_case(p, hr, vr, y0, v0, zeta, frac):
    """(start, target, drawn command) or None if the drawn step fails or leaves the ranges."""
    a = plausible_angle(p, y0, v0, frac)
    if a is None:
        return None
    start = ApexState(y0, v0)
    d = zeta * math.sqrt(p.stiffness * p.mass)
    try:
        target = return_map(p, start, d, a)
    except StepFailure:
        return None
    if not (hr[0] <= target.height <= hr[1] and vr[0] <= target.speed <= vr[1]):
        return None
    return start, target, (d, a)


def check_reaches(p: SlipParams, start: ApexState, target: ApexState) -> DeadbeatCommand:
    cmd = deadbeat_step(p, start, target)
    assert cmd.exact is True
    reached = return_map(p, start, cmd.damping, cmd.touchdown_angle)
    assert reached.height == pytest.approx(target.height, rel=1e-6, abs=0)
    assert reached.speed == pytest.approx(target.speed, rel=1e-6, abs=1e-6)
    # The prediction is the plant's own return map, and the residual is its error.
    assert cmd.predicted == reached
    assert cmd.residual[0] == pytest.approx(reached.height - target.height, abs=1e-15)
    assert cmd.residual[1] == pytest.approx(reached.speed - target.speed, abs=1e-15)
    return cmd


unit = st.floats(0.0, 1.0)
HYP = settings(
    max_examples=200,
    derandomize=True,
    deadline=None,
)


@HYP
@given(
    y0=st.floats(*RANGES["human"][1]),
    v0=st.floats(*RANGES["human"][2]),
    zeta=st.floats(*ZETA),
    frac=unit,
)
def test_deadbeat_one_step_human(y0, v0, zeta, frac) -> None:
    p, hr, vr = RANGES["human"]
    case = reachable_case(p, hr, vr, y0, v0, zeta, frac)
    assume(case is not None)
    start, target, _ = case
    check_reaches(p, start, target)


@HYP
@given(
    y0=st.floats(*RANGES["robot"][1]),
    v0=st.floats(*RANGES["robot"][2]),
    zeta=st.floats(*ZETA),
    frac=unit,
)
def test_deadbeat_one_step_robot(y0, v0, zeta, frac) -> None:
    p, hr, vr = RANGES["robot"]
    case = reachable_case(p, hr, vr, y0, v0, zeta, frac)
    assume(case is not None)
    start, target, _ = case
    check_reaches(p, start, target)


# Reachable targets that the first dead-beat solver (commit 90be128) declared unreachable:
# its energy-based damping guess made every start's step fail (or Newton stalled in a local
# minimum), and the angle fan reused that damping. (start height, start speed, zeta, angle).
REGRESSIONS = [
    (1.0, 1.0, 0.25, 1.32),  # shrunk by hypothesis: target ~ (0.983 m, 0.353 m/s)
    (0.9999537059474017, 0.871389860257413, 0.04466982788943685, 1.469867516227752),
    (1.0007206475483084, 0.17176126767880273, -0.05100483852873177, 1.544153747894444),
    (0.9785215776889206, 1.6479209368769978, 0.0920688093401611, 1.3235418834006814),
    (0.9645073025779322, 1.609209225759876, -0.12445400785502514, 1.2124299172940218),
    (1.002275919910764, 1.191078267055532, -0.24554817262852685, 1.2901661929934254),
    (0.9811539752422846, 2.504688673226279, 0.024845990178098742, 1.0563068327702787),
    # Solved only by the coarse-map fallback, near the top angle; with a coarse stance bound
    # of 5 time scales the fallback's Newton path was cut and both were declared unreachable.
    (0.991073634562466, 0.9915259709581105, -0.06455321355287208, 1.4360826241332452),
    (0.9755945963529449, 0.7576114149350794, -0.15706011785962368, 1.348412833983725),
]


@pytest.mark.parametrize(("y0", "v0", "zeta", "a"), REGRESSIONS)
def test_deadbeat_low_speed_regressions(y0, v0, zeta, a) -> None:
    p = HUMAN
    start = ApexState(y0, v0)
    target = return_map(p, start, zeta * math.sqrt(p.stiffness * p.mass), a)
    check_reaches(p, start, target)


def test_deadbeat_hop_in_place() -> None:
    """Zero speed to zero speed needs a vertical leg; only the height changes."""
    for p, y0, y1 in [(HUMAN, 1.05, 1.15), (ROBOT, 0.9, 0.8), (ROBOT, 0.72, 0.75)]:
        cmd = check_reaches(p, ApexState(y0, 0.0), ApexState(y1, 0.0))
        assert cmd.touchdown_angle == pytest.approx(math.pi / 2, abs=1e-6)
        # Energy goes up with negative damping and down with positive damping.
        assert math.copysign(1.0, cmd.damping) == -math.copysign(1.0, y1 - y0)


def test_deadbeat_steady_state_is_a_periodic_gait_command() -> None:
    """Holding an apex state with d = 0 is a periodic gait of the conservative SLIP."""
    p = HUMAN
    apex = ApexState(1.0, 5.0)
    cmd = check_reaches(p, apex, apex)
    nxt = return_map(p, apex, cmd.damping, cmd.touchdown_angle)
    assert nxt.height == pytest.approx(1.0, rel=1e-9)
    # The lost spring energy at liftoff is zero only with d = 0, and energy is conserved.
    assert abs(cmd.damping) < 1e-6 * math.sqrt(p.stiffness * p.mass)


def test_deadbeat_with_guess_of_a_solution_returns_it() -> None:
    p = HUMAN
    start = ApexState(1.0, 5.0)
    d, a = 120.0, 1.15
    target = return_map(p, start, d, a)
    cmd = deadbeat_step(p, start, target, guess=(d, a))
    assert cmd.exact
    assert cmd.damping == pytest.approx(d, rel=1e-6)
    assert cmd.touchdown_angle == pytest.approx(a, abs=1e-8)


def test_deadbeat_backward_running_mirrors_forward() -> None:
    p = HUMAN
    start, target = ApexState(1.0, 4.0), ApexState(1.05, 4.3)
    fwd = check_reaches(p, start, target)
    bwd = check_reaches(p, ApexState(1.0, -4.0), ApexState(1.05, -4.3))
    # Mirrored motion needs the mirrored leg: a -> pi - a, same damping.
    ref = return_map(p, ApexState(1.0, -4.0), fwd.damping, math.pi - fwd.touchdown_angle)
    assert ref.height == pytest.approx(1.05, rel=1e-8)
    assert ref.speed == pytest.approx(-4.3, rel=1e-8)
    assert bwd.touchdown_angle > math.pi / 2


# --- unreachable targets --------------------------------------------------------------------


# From 1 m / 5 m/s, an apex 0.3 m above the ground is out of reach of every command in the
# solver's box (|d| <= 4 sqrt(k m), forward angles): a brute-force grid over the box never
# gets below about 0.53 m. (The brief's example, 3.0 m / 0.5 m/s, IS reachable: a flat leg
# with slight negative damping vaults the mass up; the solver finds it, checked in
# test_high_vault_target_is_reachable.)
UNREACHABLE = (ApexState(1.0, 5.0), ApexState(0.3, 5.0))


def test_unreachable_target_is_out_of_reach_on_a_grid() -> None:
    p = HUMAN
    start, target = UNREACHABLE
    ds = math.sqrt(p.stiffness * p.mass)
    lowest = math.inf
    for zeta in np.linspace(*ZETA_BOUNDS, 41):
        for a in np.linspace(MIN_ANGLE, math.pi / 2 + 0.5, 41):
            try:
                lowest = min(lowest, return_map(p, start, zeta * ds, a).height)
            except StepFailure:
                continue
    assert lowest > target.height + 0.2


def test_unreachable_target_strict_raises_with_closest() -> None:
    p = HUMAN
    start, target = UNREACHABLE
    with pytest.raises(UnreachableTarget) as info:
        deadbeat_step(p, start, target)
    err = info.value
    assert isinstance(err, StepFailure) and isinstance(err, RunlabError)
    assert err.reason == "unreachable_target"
    closest = err.closest
    assert isinstance(closest, DeadbeatCommand)
    assert closest.exact is False
    # The closest command is a real, valid step whose prediction is the return map.
    assert closest.predicted is not None
    reached = return_map(p, start, closest.damping, closest.touchdown_angle)
    assert closest.predicted == reached
    assert closest.residual == pytest.approx(
        (reached.height - target.height, reached.speed - target.speed), abs=1e-12
    )
    assert closest.residual[0] > 0.2

    cmd = deadbeat_step(p, start, target, strict=False)
    assert cmd.exact is False
    assert cmd.predicted is not None
    assert cmd.damping == pytest.approx(closest.damping)
    assert cmd.touchdown_angle == pytest.approx(closest.touchdown_angle)


# Unreachable targets (start height, start speed, target height, target speed), human model.
FAR = [
    (0.9850748282100514, 5.304543949679441, 0.5003174925906364, 7.874371296741571),
    (0.9646913144443561, 2.947919682354556, 1.2124456419243168, 3.375898498950496),
    (0.8553073114941276, 1.5582117919192084, 1.3155038549156015, 0.0),
]


@pytest.mark.parametrize(("y0", "v0", "y1", "v1"), FAR)
def test_closest_command_beats_a_brute_force_grid(y0, v0, y1, v1) -> None:
    """The closest command's residual is no larger than the best of a 41 x 41 grid of
    commands over the whole box, each evaluated on the plant's return map."""
    p, start, target = HUMAN, ApexState(y0, v0), ApexState(y1, v1)
    cmd = deadbeat_step(p, start, target, strict=False)
    assert cmd.exact is False and cmd.predicted is not None
    scale = (p.rest_length, math.sqrt(p.gravity * p.rest_length))

    def norm(apex: ApexState) -> float:
        return math.hypot((apex.height - y1) / scale[0], (apex.speed - v1) / scale[1])

    dy, dv = cmd.residual
    assert norm(cmd.predicted) == pytest.approx(math.hypot(dy / scale[0], dv / scale[1]))
    ds, a_top = math.sqrt(p.stiffness * p.mass), math.asin(min(y0 / p.rest_length, 1.0))
    grid = math.inf
    for zeta in np.linspace(*ZETA_BOUNDS, 41):
        for a in np.linspace(MIN_ANGLE, a_top - 1e-12, 41):
            try:
                grid = min(grid, norm(return_map(p, start, zeta * ds, a)))
            except StepFailure:
                continue
    assert grid < math.inf
    assert norm(cmd.predicted) <= grid


def test_high_vault_target_is_reachable() -> None:
    """1 m / 5 m/s to 3 m / 0.5 m/s: reachable, confirmed with an independent integration."""
    p = HUMAN
    start, target = ApexState(1.0, 5.0), ApexState(3.0, 0.5)
    cmd = check_reaches(p, start, target)

    m, k, l0, g, d, a = (
        p.mass,
        p.stiffness,
        p.rest_length,
        p.gravity,
        cmd.damping,
        cmd.touchdown_angle,
    )
    s0 = [
        -l0 * math.cos(a),
        l0 * math.sin(a),
        start.speed,
        -math.sqrt(2 * g * (1.0 - l0 * math.sin(a))),
    ]
    rdot_td = (s0[0] * s0[2] + s0[1] * s0[3]) / l0

    def force(z):
        r = math.hypot(z[0], z[1])
        return -k * (r - l0) - d * ((z[0] * z[2] + z[1] * z[3]) / r - rdot_td), r

    def fun(t, z):
        f, r = force(z)
        return [z[2], z[3], f * z[0] / (m * r), f * z[1] / (m * r) - g]

    def liftoff(t, z):
        return force(z)[0] if t > 1e-4 else 1.0

    liftoff.terminal, liftoff.direction = True, -1
    sol = solve_ivp(fun, (0, 2.0), s0, method="DOP853", rtol=1e-12, atol=1e-12, events=liftoff)
    z = sol.y_events[0][0]
    assert z[1] + z[3] ** 2 / (2 * g) == pytest.approx(3.0, rel=1e-8)
    assert z[2] == pytest.approx(0.5, rel=1e-8)


def test_deadbeat_rejects_speed_reversal_target_and_bad_tol() -> None:
    with pytest.raises(InvalidParameter) as info:
        deadbeat_step(HUMAN, ApexState(1.0, 2.0), ApexState(1.0, -1.0))
    assert info.value.name == "target.speed"
    for tol in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(InvalidParameter) as info:
            deadbeat_step(HUMAN, ApexState(1.0, 2.0), ApexState(1.0, 2.0), tol=tol)
        assert info.value.name == "tol"


@pytest.mark.xfail(strict=True, reason="known solver limitation: within ~1e-6 rad of touching "
                   "down at the apex the fall's speed sqrt(2 g (y0 - l0 sin a)) has an infinite "
                   "slope in the angle, and the Newton search does not converge")
def test_deadbeat_at_the_touchdown_at_apex_limit():
    p = SlipParams.human()
    start = ApexState(0.9765625, 1.0)
    a = math.asin(start.height / p.rest_length) - 1e-6
    target = return_map(p, start, 0.0, a)
    check_reaches(p, start, target)


# Found by hypothesis: starts below the rest length whose drawn angle lies within 1 mrad of
# the one that touches down at the apex (y0 = l0 sin a). (y0, v0, angle [rad]).
NEAR_APEX_TOUCHDOWN = [(0.9765625, 0.78125, 1.3538548662553878),
                       (0.9765625, 0.75, 1.352900233007209)]


@pytest.mark.xfail(strict=True, raises=UnreachableTarget,
                   reason="known limitation: targets reached with a touchdown within 1 mrad "
                   "of touching down at the apex are declared unreachable")  # fmt: skip
@pytest.mark.parametrize(("y0", "v0", "angle"), NEAR_APEX_TOUCHDOWN)
def test_near_apex_touchdown_targets(y0, v0, angle) -> None:
    start = ApexState(y0, v0)
    assert math.asin(y0 / HUMAN.rest_length) - angle < 1e-3
    target = return_map(HUMAN, start, 0.0, angle)
    check_reaches(HUMAN, start, target)

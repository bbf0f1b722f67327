"""Apex-to-apex return map ``Z_{i+1} = R(Z_i)`` and dense single-step simulation (Sec. II).

A step starts at an apex, falls ballistically to touchdown (COM ``l0 sin(a)`` above the
foot, Eqs. 2-3), runs the stance phase with shifted damping (Eq. 1) until the leg force
returns to zero (Eq. 4), and rises ballistically to the next apex (``ydot = 0``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from runlab.errors import InvalidParameter, StepFailure
from runlab.slip import _dense, _stance
from runlab.slip.model import (
    SPEED_ZERO_TOL,
    check_touchdown_angle,
    fall_to_touchdown,
    travel_direction,
)
from runlab.slip.options import DEFAULT_OPTIONS, StanceOptions
from runlab.slip.params import ApexState, SlipParams

REASONS = {
    _stance.COM_HITS_GROUND: ("com_hits_ground", "the COM reached the ground in stance"),
    _stance.PULL: (
        "leg_would_pull",
        "the leg force would have to pull right after touchdown (dF/dt <= 0 at F = 0)",
    ),
    _stance.TIMEOUT: ("no_liftoff", "no liftoff within the stance time bound"),
    _stance.NONFINITE: ("non_finite_state", "the stance state became non-finite"),
    _stance.STEP_UNDERFLOW: ("non_finite_state", "the integrator step size underflowed"),
    _stance.BUFFER_FULL: ("too_many_steps", "the stance trajectory buffer overflowed"),
    _stance.NO_APEX: ("no_apex", "the COM is not rising at liftoff, so no apex follows"),
}


def _check_damping(damping: float) -> float:
    d = float(damping)
    if not math.isfinite(d):
        raise InvalidParameter("damping", damping, "a finite number [N s/m]")
    return d


def _integration_bounds(p: SlipParams, options: StanceOptions) -> tuple[float, float]:
    ts = p.time_scale
    return options.max_stance_scale * ts, options.max_step_scale * ts


def _check_reversal(apex: ApexState, v1: float, options: StanceOptions, t: float) -> None:
    if options.allow_reversal:
        return
    if travel_direction(apex.speed) * v1 < -SPEED_ZERO_TOL * (1.0 + abs(apex.speed)):
        raise StepFailure(
            "speed_reversal",
            f"the forward speed reversed from {apex.speed:.6g} to {v1:.6g} m/s",
            time=t,
        )


def return_map(
    p: SlipParams,
    apex: ApexState,
    damping: float,
    touchdown_angle: float,
    *,
    options: StanceOptions = DEFAULT_OPTIONS,
) -> ApexState:
    """Next apex state of the extended SLIP (the return map ``R`` of Sec. II-B).

    Parameters
    ----------
    p
        SLIP parameters.
    apex
        Current apex state.
    damping
        Shifted leg damping ``d`` of Eq. (1) [N s/m]; negative values inject energy.
    touchdown_angle
        Leg angle from the ground at touchdown, foot ahead of the COM [rad]
        (the paper's ``alpha_td`` is ``pi - touchdown_angle``).
    options
        Integrator tolerances and failure bounds.

    Returns
    -------
    ApexState
        The apex after one stance.

    Raises
    ------
    InvalidParameter
        A non-finite command, an angle outside ``(0, pi)``, or an apex below the
        touchdown height ``l0 sin(a)``.
    StepFailure
        The step fails (``reason`` is one of ``com_hits_ground``, ``leg_would_pull``,
        ``no_liftoff``, ``non_finite_state``, ``no_apex``, ``speed_reversal``); ``time`` is
        measured from the starting apex.
    """
    d = _check_damping(damping)
    a = check_touchdown_angle(p, apex, touchdown_angle)
    tmax, hmax = _integration_bounds(p, options)
    status, y1, v1, t_td, t_st, t_up = _stance.apex_map(
        p.mass, p.stiffness, p.rest_length, p.gravity, apex.height, apex.speed, d, a,
        tmax, options.rtol, options.atol, hmax,
    )  # fmt: skip
    if status != _stance.OK:
        reason, msg = REASONS[status]
        raise StepFailure(reason, msg, time=t_td + t_st)
    _check_reversal(apex, v1, options, t_td + t_st + t_up)
    return ApexState(height=y1, speed=v1)


# Quintic Hermite basis on [0, 1] (position, velocity, acceleration at both ends).
def _hermite5(tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t2, t3 = tau * tau, tau**3
    t4, t5 = t3 * tau, t3 * t2
    H = np.stack(
        [
            1 - 10 * t3 + 15 * t4 - 6 * t5,
            tau - 6 * t3 + 8 * t4 - 3 * t5,
            0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5,
            10 * t3 - 15 * t4 + 6 * t5,
            -4 * t3 + 7 * t4 - 3 * t5,
            0.5 * t3 - t4 + 0.5 * t5,
        ]
    )
    dH = np.stack(
        [
            -30 * t2 + 60 * t3 - 30 * t4,
            1 - 18 * t2 + 32 * t3 - 15 * t4,
            tau - 4.5 * t2 + 6 * t3 - 2.5 * t4,
            30 * t2 - 60 * t3 + 30 * t4,
            -12 * t2 + 28 * t3 - 15 * t4,
            1.5 * t2 - 4 * t3 + 2.5 * t4,
        ]
    )
    return H, dH


@dataclass(frozen=True)
class SlipStep:
    """One simulated apex-to-apex step of the extended SLIP, in world coordinates.

    Times are measured from the starting apex [s]; positions are of the COM [m], with
    the starting apex at ``x = x0`` and the ground at ``y = 0``.

    Attributes
    ----------
    params, apex, damping, touchdown_angle, x0
        The inputs.
    t_touchdown, t_liftoff, t_apex : float
        Event times [s]; ``t_apex`` is the next apex.
    foot_x : float
        Foot position on the ground [m].
    touchdown_state, liftoff_state : ndarray, shape (4,)
        ``[x, y, vx, vy]`` of the COM at the events (world frame).
    next_apex : ApexState
        The apex at ``t_apex`` (equal to :func:`return_map` of the same inputs).
    rdot_td : float
        Leg length rate at touchdown [m/s], the shift of the damping force in Eq. (1).
    stance_t : ndarray, shape (n,)
        Times of the integrator's accepted steps in stance [s].
    stance_states : ndarray, shape (n, 4)
        COM states at ``stance_t`` (world frame).
    """

    params: SlipParams
    apex: ApexState
    damping: float
    touchdown_angle: float
    x0: float
    t_touchdown: float
    t_liftoff: float
    t_apex: float
    foot_x: float
    touchdown_state: np.ndarray
    liftoff_state: np.ndarray
    next_apex: ApexState
    rdot_td: float
    stance_t: np.ndarray = field(repr=False)
    stance_states: np.ndarray = field(repr=False)

    @property
    def stance_duration(self) -> float:
        """Stance time [s]."""
        return self.t_liftoff - self.t_touchdown

    def _stance_accel(self, s: np.ndarray) -> np.ndarray:
        p = self.params
        rel = s[..., :2] - np.array([self.foot_x, 0.0])
        r = np.linalg.norm(rel, axis=-1)
        rdot = np.einsum("...i,...i->...", rel, s[..., 2:]) / r
        f = -p.stiffness * (r - p.rest_length) - self.damping * (rdot - self.rdot_td)
        acc = rel * (f / (p.mass * r))[..., None]
        acc[..., 1] -= p.gravity
        return acc

    def leg_force(self, t: np.ndarray | float) -> np.ndarray:
        """Leg force F(t) of Eq. (1) [N]; zero in flight."""
        t = np.asarray(t, dtype=float)
        pos, vel, _ = self.com_state(t)
        rel = pos - np.array([self.foot_x, 0.0])
        r = np.linalg.norm(rel, axis=-1)
        rdot = np.einsum("...i,...i->...", rel, vel) / r
        p = self.params
        f = -p.stiffness * (r - p.rest_length) - self.damping * (rdot - self.rdot_td)
        in_stance = (t >= self.t_touchdown) & (t <= self.t_liftoff)
        return np.where(in_stance, np.maximum(f, 0.0), 0.0)

    def com_state(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """COM position, velocity and acceleration at times ``t`` in ``[0, t_apex]``.

        Flight is exact (ballistic). Stance interpolates the integrator's steps with
        quintic Hermite polynomials (position, velocity and acceleration at both ends),
        and the acceleration is re-evaluated from Eq. (1) at the interpolated state.

        Returns
        -------
        pos, vel, acc : ndarray, shape ``t.shape + (2,)``
            [m], [m/s], [m/s^2].
        """
        t = np.asarray(t, dtype=float)
        if np.any(~np.isfinite(t)) or np.any(t < -1e-12) or np.any(t > self.t_apex + 1e-12):
            raise InvalidParameter("t", "outside [0, t_apex]", f"in [0, {self.t_apex:.6g}] [s]")
        g = self.params.gravity
        shape = (*t.shape, 2)
        pos, vel, acc = np.empty(shape), np.empty(shape), np.empty(shape)
        ts = np.atleast_1d(t)
        P, V, A = pos.reshape(-1, 2), vel.reshape(-1, 2), acc.reshape(-1, 2)

        descent = ts < self.t_touchdown
        td = ts[descent]
        P[descent, 0] = self.x0 + self.apex.speed * td
        P[descent, 1] = self.apex.height - 0.5 * g * td**2
        V[descent, 0] = self.apex.speed
        V[descent, 1] = -g * td
        ascent = ts > self.t_liftoff
        tu = ts[ascent] - self.t_liftoff
        lo = self.liftoff_state
        P[ascent, 0] = lo[0] + lo[2] * tu
        P[ascent, 1] = lo[1] + lo[3] * tu - 0.5 * g * tu**2
        V[ascent, 0] = lo[2]
        V[ascent, 1] = lo[3] - g * tu
        flight = descent | ascent
        A[flight] = (0.0, -g)

        stance = ~flight
        if np.any(stance):
            tt = np.clip(ts[stance] - self.t_touchdown, 0.0, self.stance_t[-1])
            S = self.stance_states
            Acc = self._stance_accel(S)
            i = np.clip(np.searchsorted(self.stance_t, tt, side="right") - 1, 0, len(S) - 2)
            h = (self.stance_t[i + 1] - self.stance_t[i])[:, None]
            tau = (tt - self.stance_t[i]) / h[:, 0]
            H, dH = _hermite5(tau)
            p0, v0, a0 = S[i, :2], S[i, 2:], Acc[i]
            p1, v1, a1 = S[i + 1, :2], S[i + 1, 2:], Acc[i + 1]
            pi_ = (
                H[0][:, None] * p0 + h * H[1][:, None] * v0 + h**2 * H[2][:, None] * a0
                + H[3][:, None] * p1 + h * H[4][:, None] * v1 + h**2 * H[5][:, None] * a1
            )  # fmt: skip
            vi = (
                dH[0][:, None] * p0 / h + dH[1][:, None] * v0 + h * dH[2][:, None] * a0
                + dH[3][:, None] * p1 / h + dH[4][:, None] * v1 + h * dH[5][:, None] * a1
            )  # fmt: skip
            P[stance] = pi_
            V[stance] = vi
            A[stance] = self._stance_accel(np.concatenate([pi_, vi], axis=1))
        return pos, vel, acc

    @cached_property
    def _dense_args(self) -> tuple:
        p = self.params
        return (
            np.array([self.t_touchdown, self.t_liftoff, self.x0]),
            np.array([self.apex.height, self.apex.speed]),
            np.asarray(self.liftoff_state, dtype=float),
            np.ascontiguousarray(self.stance_t, dtype=float),
            np.ascontiguousarray(self.stance_states, dtype=float),
            np.ascontiguousarray(self._stance_accel(self.stance_states)),
            np.array([self.foot_x, p.stiffness, p.rest_length, self.damping, self.rdot_td,
                      p.mass, p.gravity]),
        )  # fmt: skip

    def com_state_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`com_state` at one time, compiled and without input checks (hot path).

        ``t`` is clamped to ``[0, t_apex]``. Returns ``pos, vel, acc``, each of shape (2,).
        """
        t = min(max(float(t), 0.0), self.t_apex)
        return _dense.com_state_at(t, *self._dense_args)

    def sample(self, dt: float = 1e-3) -> dict[str, np.ndarray]:
        """Uniform samples of the step with all events included.

        Returns a dict with ``t`` [s], ``pos`` (n, 2) [m], ``vel`` (n, 2) [m/s],
        ``leg_force`` (n,) [N] and ``stance`` (n,) bool.
        """
        if not (dt > 0 and math.isfinite(dt)):
            raise InvalidParameter("dt", dt, "a finite number > 0 [s]")
        t = np.union1d(
            np.arange(0.0, self.t_apex, dt),
            [self.t_touchdown, self.t_liftoff, self.t_apex],
        )
        pos, vel, _ = self.com_state(t)
        return {
            "t": t,
            "pos": pos,
            "vel": vel,
            "leg_force": self.leg_force(t),
            "stance": (t >= self.t_touchdown) & (t <= self.t_liftoff),
        }


def simulate_step(
    p: SlipParams,
    apex: ApexState,
    damping: float,
    touchdown_angle: float,
    *,
    x0: float = 0.0,
    options: StanceOptions = DEFAULT_OPTIONS,
) -> SlipStep:
    """Simulate one apex-to-apex step and keep its dense trajectory.

    Same inputs, checks and failures as :func:`return_map`, plus the apex position
    ``x0`` [m]. ``simulate_step(...).next_apex`` equals ``return_map(...)`` exactly: both
    run the same integrator with the same step sequence.

    Returns
    -------
    SlipStep
        Event times, event states, the stance trajectory and interpolation methods.
    """
    d = _check_damping(damping)
    a = check_touchdown_angle(p, apex, touchdown_angle)
    x0 = float(x0)
    if not math.isfinite(x0):
        raise InvalidParameter("x0", x0, "a finite number [m]")
    tmax, hmax = _integration_bounds(p, options)
    t_td, s_td = fall_to_touchdown(p, apex, a)
    nbuf = int(min(2_000_000, 64 + 4 * tmax / hmax))
    while True:
        buf = np.empty((nbuf, 5))
        status, t_st, s_lo, n, _ = _stance.integrate_stance(
            s_td, p.mass, p.stiffness, p.rest_length, p.gravity, d,
            tmax, options.rtol, options.atol, hmax, buf, True,
        )  # fmt: skip
        if status != _stance.BUFFER_FULL or nbuf >= 2_000_000:
            break
        nbuf *= 4
    if status != _stance.OK:
        reason, msg = REASONS[status]
        raise StepFailure(reason, msg, time=t_td + t_st, state=s_lo)
    if not (s_lo[3] > 0.0):
        reason, msg = REASONS[_stance.NO_APEX]
        raise StepFailure(reason, msg, time=t_td + t_st, state=s_lo)
    t_up = s_lo[3] / p.gravity
    next_apex = ApexState(height=s_lo[1] + s_lo[3] ** 2 / (2 * p.gravity), speed=s_lo[2])
    _check_reversal(apex, next_apex.speed, options, t_td + t_st + t_up)

    foot_x = x0 + apex.speed * t_td - s_td[0]
    shift = np.array([foot_x, 0.0, 0.0, 0.0])
    states = buf[:n, 1:] + shift
    return SlipStep(
        params=p,
        apex=apex,
        damping=d,
        touchdown_angle=a,
        x0=x0,
        t_touchdown=t_td,
        t_liftoff=t_td + t_st,
        t_apex=t_td + t_st + t_up,
        foot_x=foot_x,
        touchdown_state=s_td + shift,
        liftoff_state=s_lo + shift,
        next_apex=next_apex,
        rdot_td=float((s_td[0] * s_td[2] + s_td[1] * s_td[3]) / np.hypot(s_td[0], s_td[1])),
        stance_t=buf[:n, 0].copy(),
        stance_states=states,
    )

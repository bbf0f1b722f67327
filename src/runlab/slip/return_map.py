"""Apex-to-apex return map ``Z_{i+1} = R(Z_i)`` and dense single-step simulation (Sec. II).

A step starts at an apex, falls ballistically to touchdown (COM ``l0 sin(a)`` above the
foot, Eqs. 2-3), runs the stance phase with shifted damping (Eq. 1) until the leg force
returns to zero (Eq. 4), and rises ballistically to the next apex (``ydot = 0``).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from runlab.errors import InvalidParameter, StepFailure
from runlab.parameters import real, sampling_interval
from runlab.slip import _dense, _stance, model
from runlab.slip.model import (
    SPEED_ZERO_TOL,
    check_touchdown_angle,
    fall_to_touchdown,
    liftoff_to_apex,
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
    _stance.STEP_LIMIT: ("too_many_steps",
                         f"the stance took more than {_stance.MAX_STEPS} integrator steps"),
}


def _check_damping(damping: float) -> float:
    return real("damping", damping)


def _integration_bounds(p: SlipParams, options: StanceOptions) -> tuple[float, float]:
    if not isinstance(options, StanceOptions):
        raise TypeError(f"options must be a StanceOptions, got {type(options).__name__}")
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

    def leg_force(self, t: np.ndarray | float) -> np.ndarray:
        """Leg force F(t) of Eq. (1) [N] at times ``t`` in ``[0, t_apex]``; zero in flight.

        Evaluated at the dense COM state of :meth:`com_state` and, like the liftoff event,
        clipped at zero (the leg cannot pull).
        """
        t = np.asarray(t, dtype=float)
        pos, vel, _ = self.com_state(t)
        rel = np.concatenate([pos - np.array([self.foot_x, 0.0]), vel], axis=-1)
        f = model.leg_force(self.params, rel, self.damping, self.rdot_td)
        in_stance = (t >= self.t_touchdown) & (t <= self.t_liftoff)
        return np.where(in_stance, np.maximum(f, 0.0), 0.0)

    def com_state(self, t: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """COM position, velocity and acceleration at times ``t`` in ``[0, t_apex]``.

        Flight is exact (ballistic). Stance interpolates the integrator's steps with
        quintic Hermite polynomials (position, velocity and acceleration at both ends),
        and the acceleration is re-evaluated from Eq. (1) at the interpolated state.
        The numbers are those of :meth:`com_state_at` (one compiled implementation).

        Returns
        -------
        pos, vel, acc : ndarray, shape ``t.shape + (2,)``
            [m], [m/s], [m/s^2].
        """
        t = np.asarray(t, dtype=float)
        if np.any(~np.isfinite(t)) or np.any(t < -1e-12) or np.any(t > self.t_apex + 1e-12):
            raise InvalidParameter("t", "outside [0, t_apex]", f"in [0, {self.t_apex:.6g}] [s]")
        pos, vel, acc = _dense.com_states(np.ascontiguousarray(t.reshape(-1)),
                                          *self._dense_args)  # fmt: skip
        shape = (*t.shape, 2)
        return pos.reshape(shape), vel.reshape(shape), acc.reshape(shape)

    @cached_property
    def _dense_args(self) -> tuple:
        """The step as the arrays of :mod:`runlab.slip._dense`."""
        p = self.params
        states = np.ascontiguousarray(self.stance_states, dtype=float)
        phys = np.array([self.foot_x, p.stiffness, p.rest_length, self.damping, self.rdot_td,
                         p.mass, p.gravity])  # fmt: skip
        return (
            np.array([self.t_touchdown, self.t_liftoff, self.x0]),
            np.array([self.apex.height, self.apex.speed]),
            np.asarray(self.liftoff_state, dtype=float),
            np.ascontiguousarray(self.stance_t, dtype=float),
            states,
            _dense.node_accels(states, phys),
            phys,
        )

    def com_state_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`com_state` at one time, compiled and without input checks (hot path).

        ``t`` is clamped to ``[0, t_apex]``. Returns ``pos, vel, acc``, each of shape (2,).
        """
        t = min(max(float(t), 0.0), self.t_apex)
        return _dense.com_state_at(t, *self._dense_args)

    def sample(self, dt: float = 1e-3) -> dict[str, np.ndarray]:
        """Uniform samples of the step with all events included.

        Returns a dict with ``t`` [s], ``pos`` (n, 2) [m], ``vel`` (n, 2) [m/s],
        ``leg_force`` (n,) [N] and ``stance`` (n,) bool. ``dt`` [s] is a number > 0 that
        gives at most :data:`runlab.parameters.MAX_SAMPLES` samples.
        """
        dt = sampling_interval("dt", dt, self.t_apex)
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


def _stance_to_apex(s0: np.ndarray, p: SlipParams, l0: float, d: float, rdot_td: float,
                    options: StanceOptions, t0: float) -> tuple:  # fmt: skip
    """The recorded stance from ``s0`` (foot-relative; ``rdot_td`` as
    :func:`~runlab.slip._stance.integrate_stance` takes it) to a rising liftoff, and the
    flight to the next apex: ``(buf, n, t_stance, liftoff_state, (t_up, y1, v1))``. Raises
    :class:`StepFailure` (times from ``t0`` before ``s0``) if the stance fails."""
    tmax, hmax = _integration_bounds(p, options)
    nbuf = int(min(2_000_000, 64 + 4 * tmax / hmax))
    while True:
        buf = np.empty((nbuf, 5))
        status, t_st, s_lo, n, _ = _stance.integrate_stance(
            s0, p.mass, p.stiffness, l0, p.gravity, d,
            tmax, options.rtol, options.atol, hmax, buf, True, rdot_td,
        )  # fmt: skip
        if status != _stance.BUFFER_FULL or nbuf >= 2_000_000:
            break
        nbuf *= 4
    if status != _stance.OK:
        reason, msg = REASONS[status]
        raise StepFailure(reason, msg, time=t0 + t_st, state=s_lo)
    if not (s_lo[3] > 0.0):
        reason, msg = REASONS[_stance.NO_APEX]
        raise StepFailure(reason, msg, time=t0 + t_st, state=s_lo)
    return buf, n, t_st, s_lo, liftoff_to_apex(s_lo[1], s_lo[2], s_lo[3], p.gravity)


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
    x0 = real("x0", x0)
    t_td, s_td = fall_to_touchdown(p, apex, a)
    buf, n, t_st, s_lo, (t_up, y1, v1) = _stance_to_apex(s_td, p, p.rest_length, d, math.nan,
                                                          options, t_td)  # fmt: skip
    next_apex = ApexState(height=y1, speed=v1)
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


def resume_stance(step: SlipStep, t: float, state: np.ndarray, foot_x: float | None = None,
                  *, options: StanceOptions = DEFAULT_OPTIONS) -> SlipStep:  # fmt: skip
    """The step with its stance resumed at step time ``t`` from ``state``.

    A push in stance moves the COM off the planned stance. The resumed stance is the
    template's own motion from the measured ``state`` (``[x, y, vx, vy]`` of the COM, world
    frame, ground at 0) over the foothold ``foot_x`` (default: the step's), to its liftoff
    and next apex. The leg force of Eq. (1) keeps its magnitude at ``t``: the rest length
    moves by the measured leg length's difference from the plan's, and the damping's shift
    by the leg length rate's, so the force at ``state`` is as large as the plan's at ``t``.

    Parameters
    ----------
    step
        The planned step.
    t
        Step time [s], within its stance.
    state
        The COM state there.
    foot_x
        The resumed stance's foothold [m]; a foothold moved from the step's turns the leg
        force's line and so its moment about the COM (the foot placement of Sec. IV-B
        within a stance).
    options
        Integrator tolerances and failure bounds.

    Returns
    -------
    SlipStep
        The same apex and touchdown; the stance nodes from ``t`` (its rows before
        ``t`` are not kept: the step is not to be read before ``t``), the new liftoff and
        next apex; ``params.rest_length`` and ``rdot_td`` the shifted ones.

    Raises
    ------
    InvalidParameter
        ``t`` outside the stance, or a non-finite ``state``.
    StepFailure
        The resumed stance fails (as :func:`simulate_step`'s), or its leg would pull at
        ``t``.
    """
    t = real("t", t)
    if not step.t_touchdown <= t < step.t_liftoff:
        raise InvalidParameter("t", f"{t:.6g}", f"in the stance [{step.t_touchdown:.6g}, "
                               f"{step.t_liftoff:.6g}) [s]")  # fmt: skip
    s = np.asarray(state, dtype=float).reshape(-1)
    if s.size != 4 or not np.all(np.isfinite(s)):
        raise InvalidParameter("state", str(state), "4 finite numbers [x, y, vx, vy]")
    p = step.params
    foot = step.foot_x if foot_x is None else real("foot_x", foot_x)
    pos, vel, _ = step.com_state_at(t)
    s0 = np.array([s[0] - foot, s[1], s[2], s[3]])
    r_p, rd_p = model.leg_kinematics(pos[0] - step.foot_x, pos[1], vel[0], vel[1])
    r_m, rd_m = model.leg_kinematics(s0[0], s0[1], s0[2], s0[3])
    l0 = p.rest_length + (r_m - r_p)
    rdot_td = step.rdot_td + (rd_m - rd_p)
    buf, n, t_st, s_lo, (t_up, y1, v1) = _stance_to_apex(s0, p, l0, step.damping, rdot_td,
                                                          options, t)  # fmt: skip
    shift = np.array([foot, 0.0, 0.0, 0.0])
    t_lo = t + t_st
    return SlipStep(
        params=dataclasses.replace(p, rest_length=float(l0)), apex=step.apex,
        damping=step.damping, touchdown_angle=step.touchdown_angle, x0=step.x0,
        t_touchdown=step.t_touchdown, t_liftoff=t_lo, t_apex=t_lo + t_up,
        foot_x=foot, touchdown_state=step.touchdown_state,
        liftoff_state=s_lo + shift, next_apex=ApexState(height=y1, speed=v1),
        rdot_td=float(rdot_td), stance_t=buf[:n, 0] + (t - step.t_touchdown),
        stance_states=buf[:n, 1:] + shift,
    )  # fmt: skip

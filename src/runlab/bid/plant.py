"""Point-mass biped with two massless point feet, in 3D (Englsberger et al., Sec. IV).

The plant knows nothing of the controller: it takes a commanded leg force [N] and a stance
foot, and integrates the CoM under gravity, the external force and the leg force.

- Stance (:func:`stance_rk4`): the commanded force (the controller's ``F_leg,des``, Eq. 28)
  passes the point-foot leg, :func:`applied_leg_force`: with ``projection`` on, it is
  projected on the CoM-foot line, Eq. (29), ``F = u u^T F_leg,des`` with ``u`` the unit vector
  from the CoM to the foot, and the leg can only push (a projected force that would pull is
  set to zero); with ``projection`` off it is applied as it is (a foot that can take any CMP
  offset, Fig. 12). Leg length is not limited.
- Flight (:func:`flight_advance`): ballistic, Eqs. (3)-(4), under gravity and the external
  force; :func:`touchdown_within` locates the crossing of a touchdown height (the guard of
  the controller's state machine, Sec. III-A) inside a step.
- :func:`state_status`: the failures of the plant (CoM at the floor, a non-finite state).
- External forces (:class:`ConstantForce`, :class:`WindowForce`, :func:`sample_force`): the
  disturbances, held constant over each control tick.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from runlab._jit import jit_inline
from runlab.errors import InvalidParameter
from runlab.parameters import array, first_non_vector, real, vector

ForceProfile = Callable[[float], Sequence[float]]

#: ``(max_length, max_force)`` of a leg without limits (the paper's).
NO_LIMITS = (math.inf, math.inf)

#: Status codes of :func:`state_status` (they follow the planner's codes 1-3).
COM_BELOW_FLOOR = 4
NON_FINITE_STATE = 5
STATUS_REASONS = {COM_BELOW_FLOOR: "com_below_floor", NON_FINITE_STATE: "non_finite_state"}
STATUS_MESSAGES = {
    COM_BELOW_FLOOR: "the CoM reached the floor",
    NON_FINITE_STATE: "the CoM state is no longer finite",
}


@jit_inline
def applied_leg_force(
    fx: float, fy: float, fz: float, x: float, y: float, z: float, foot: np.ndarray,
    projection: bool,
) -> tuple[float, float, float]:  # fmt: skip
    """Leg force that the plant applies [N] for the commanded leg force ``(fx, fy, fz)`` [N].

    With ``projection``, the point-foot constraint of Eq. (29): ``F = u u^T F_leg,des`` with
    ``u`` the unit vector from the CoM ``(x, y, z)`` [m] to the ``foot`` (3,) [m], and a leg
    that can only push (a projected force that would pull the CoM toward the foot is zero).
    Without it, the command itself (a foot that takes any CMP offset, Fig. 12).
    """
    if not projection:
        return fx, fy, fz
    ux = foot[0] - x
    uy = foot[1] - y
    uz = foot[2] - z
    norm = math.sqrt(ux * ux + uy * uy + uz * uz)
    if norm == 0.0:
        return 0.0, 0.0, 0.0
    ux /= norm
    uy /= norm
    uz /= norm
    f = ux * fx + uy * fy + uz * fz
    if f > 0.0:  # would pull the CoM toward the foot: a leg can only push
        f = 0.0
    return f * ux, f * uy, f * uz


@jit_inline
def limited_leg_force(
    fx: float, fy: float, fz: float, x: float, y: float, z: float, foot: np.ndarray,
    projection: bool, max_length: float, max_force: float,
) -> tuple[float, float, float, bool, bool]:  # fmt: skip
    """:func:`applied_leg_force`, then the limits of a real leg (beyond the paper): no force
    with the foot beyond ``max_length`` [m] of the CoM, and a force beyond ``max_force`` [N]
    scaled down to it (``inf``: no limit, the paper). Returns the force and whether the leg
    was overstretched and the force capped."""
    ax, ay, az = applied_leg_force(fx, fy, fz, x, y, z, foot, projection)
    if max_length == math.inf and max_force == math.inf:
        return ax, ay, az, False, False
    dx = foot[0] - x
    dy = foot[1] - y
    dz = foot[2] - z
    if math.sqrt(dx * dx + dy * dy + dz * dz) > max_length:
        return 0.0, 0.0, 0.0, True, False
    mag = math.sqrt(ax * ax + ay * ay + az * az)
    if mag > max_force:
        r = max_force / mag
        return ax * r, ay * r, az * r, False, True
    return ax, ay, az, False, False


@jit_inline
def _deriv(x, y, z, fx, fy, fz, foot, fext, m, g, projection, lim):
    """Acceleration (3 floats) [m/s^2] of the CoM at ``(x, y, z)`` under the commanded force,
    and the limit flags (``lim``: longest leg, largest force)."""
    ax, ay, az, over, capped = limited_leg_force(fx, fy, fz, x, y, z, foot, projection, lim[0],
                                                 lim[1])  # fmt: skip
    return (ax + fext[0]) / m, (ay + fext[1]) / m, (az + fext[2]) / m - g, over, capped


@jit_inline
def stance_rk4(
    s: np.ndarray, h: float, f_leg: np.ndarray, foot: np.ndarray, fext: np.ndarray, m: float,
    g: float, projection: bool, work: np.ndarray, limits: tuple[float, float] = NO_LIMITS,
) -> tuple[bool, bool]:  # fmt: skip
    """Advance the stance state ``s`` (6,) in place by ``h`` [s] with one classical RK4 step.

    Parameters
    ----------
    s
        CoM position [m] and velocity [m/s], (6,); overwritten.
    h
        Step [s].
    f_leg
        (3, 3): the commanded leg force [N] at the RK4 nodes, rows at the start, the middle
        and the end of the step (a time-varying command such as Eq. 28's is sampled there).
    foot
        Stance foot position (3,) [m].
    fext
        External force (3,) [N], constant over the step.
    m, g
        Mass [kg] and gravitational acceleration [m/s^2].
    projection
        Apply Eq. (29) (see :func:`applied_leg_force`).
    work
        (5, 6) scratch array.
    limits
        ``(max_length, max_force)`` [m, N] of :func:`limited_leg_force`; ``(inf, inf)``: the
        paper's leg.

    Returns
    -------
    (bool, bool)
        Whether, at any RK4 node, the leg was beyond its longest and the force at its cap.
    """
    # Scalars only: a row view of ``work`` or ``f_leg`` costs a reference-count pair per
    # use in compiled code (``work`` stays in the signature for callers).
    x0, y0, z0, u0, v0, w0 = s[0], s[1], s[2], s[3], s[4], s[5]
    a1x, a1y, a1z, o1, c1 = _deriv(x0, y0, z0, f_leg[0, 0], f_leg[0, 1], f_leg[0, 2], foot, fext,
                                   m, g, projection, limits)  # fmt: skip
    hh = 0.5 * h
    u2, v2, w2 = u0 + hh * a1x, v0 + hh * a1y, w0 + hh * a1z
    a2x, a2y, a2z, o2, c2 = _deriv(x0 + hh * u0, y0 + hh * v0, z0 + hh * w0, f_leg[1, 0],
                                   f_leg[1, 1], f_leg[1, 2], foot, fext, m, g, projection,
                                   limits)  # fmt: skip
    u3, v3, w3 = u0 + hh * a2x, v0 + hh * a2y, w0 + hh * a2z
    a3x, a3y, a3z, o3, c3 = _deriv(x0 + hh * u2, y0 + hh * v2, z0 + hh * w2, f_leg[1, 0],
                                   f_leg[1, 1], f_leg[1, 2], foot, fext, m, g, projection,
                                   limits)  # fmt: skip
    u4, v4, w4 = u0 + h * a3x, v0 + h * a3y, w0 + h * a3z
    a4x, a4y, a4z, o4, c4 = _deriv(x0 + h * u3, y0 + h * v3, z0 + h * w3, f_leg[2, 0],
                                   f_leg[2, 1], f_leg[2, 2], foot, fext, m, g, projection,
                                   limits)  # fmt: skip
    s[0] = x0 + h * (u0 + 2.0 * u2 + 2.0 * u3 + u4) / 6.0
    s[1] = y0 + h * (v0 + 2.0 * v2 + 2.0 * v3 + v4) / 6.0
    s[2] = z0 + h * (w0 + 2.0 * w2 + 2.0 * w3 + w4) / 6.0
    s[3] = u0 + h * (a1x + 2.0 * a2x + 2.0 * a3x + a4x) / 6.0
    s[4] = v0 + h * (a1y + 2.0 * a2y + 2.0 * a3y + a4y) / 6.0
    s[5] = w0 + h * (a1z + 2.0 * a2z + 2.0 * a3z + a4z) / 6.0
    return o1 or o2 or o3 or o4, c1 or c2 or c3 or c4


@jit_inline
def flight_advance(s, h, fext, m, g):
    """Exact ballistic step of ``s`` (6,) in place over ``h`` under constant external force."""
    ax = fext[0] / m
    ay = fext[1] / m
    az = fext[2] / m - g
    s[0] += h * (s[3] + 0.5 * ax * h)
    s[1] += h * (s[4] + 0.5 * ay * h)
    s[2] += h * (s[5] + 0.5 * az * h)
    s[3] += ax * h
    s[4] += ay * h
    s[5] += az * h


@jit_inline
def touchdown_within(z, vz, az, z_td, h):
    """Earliest ``tau`` in ``[0, h]`` [s] with ``z(tau) = z_td`` and ``zdot(tau) < 0``, else -1.

    The flight guard of Sec. III-A (CoM below ``z_TD`` with a negative vertical velocity) over
    a step of ``h`` [s] from height ``z`` [m] and vertical velocity ``vz`` [m/s] under the
    constant vertical acceleration ``az`` [m/s^2]. A CoM already at or below ``z_td`` and
    descending gives 0. One below ``z_td`` but still rising is not reported at its apex
    (there is no crossing from above): the next step, which starts below and descending,
    reports it at 0.
    """
    if z <= z_td and vz < 0.0:
        return 0.0
    # 0.5 az tau^2 + vz tau + (z - z_td) = 0
    c = z - z_td
    if az == 0.0:
        if vz < 0.0:
            tau = -c / vz
            return tau if 0.0 <= tau <= h else -1.0
        return -1.0
    disc = vz * vz - 2.0 * az * c
    if disc < 0.0:
        return -1.0
    sq = math.sqrt(disc)
    best = -1.0
    for tau in ((-vz - sq) / az, (-vz + sq) / az):
        if 0.0 <= tau <= h and vz + az * tau < 0.0 and (best < 0.0 or tau < best):
            best = tau
    return best


@jit_inline
def state_status(s: np.ndarray, z_floor: float) -> int:
    """0 for a valid CoM state ``s`` (6,); :data:`NON_FINITE_STATE` or :data:`COM_BELOW_FLOOR`."""
    for i in range(6):
        if not math.isfinite(s[i]):
            return NON_FINITE_STATE
    if s[2] <= z_floor:
        return COM_BELOW_FLOOR
    return 0


# ------------------------------------------------------------------ external forces
#: Largest external force component [N]: thousands of times the robot's weight, far beyond
#: any push it survives, and small enough that no state of a run overflows.
MAX_FORCE = 1e6


@dataclass(frozen=True)
class ConstantForce:
    """A constant external force ``force`` [N] (3,) on the CoM."""

    force: tuple[float, float, float]

    def __post_init__(self) -> None:
        f = vector("ConstantForce.force", self.force, 3, -MAX_FORCE, MAX_FORCE, "N")
        object.__setattr__(self, "force", tuple(f.tolist()))

    def __call__(self, t: float) -> tuple[float, float, float]:
        return self.force


@dataclass(frozen=True)
class WindowForce:
    """External force ``force`` [N] (3,) acting for ``t_on <= t < t_off`` [s], zero otherwise."""

    force: tuple[float, float, float]
    t_on: float
    t_off: float = math.inf

    def __post_init__(self) -> None:
        f = vector("WindowForce.force", self.force, 3, -MAX_FORCE, MAX_FORCE, "N")
        object.__setattr__(self, "force", tuple(f.tolist()))
        object.__setattr__(self, "t_on", real("WindowForce.t_on", self.t_on))
        if self.t_off != math.inf:
            t_off = real("WindowForce.t_off", self.t_off)
            if not t_off >= self.t_on:
                raise InvalidParameter("WindowForce.t_off", self.t_off,
                                       f">= t_on = {self.t_on:g} [s], or inf")  # fmt: skip
            object.__setattr__(self, "t_off", t_off)

    def __call__(self, t: float) -> tuple[float, float, float]:
        return self.force if self.t_on <= t < self.t_off else (0.0, 0.0, 0.0)


def sample_force(profile: ForceProfile | Sequence[float] | None, t: np.ndarray) -> np.ndarray:
    """External force ``(N, 3)`` [N] at the control ticks (held over each tick).

    ``profile`` is ``None`` (no force), a constant 3-vector, or a callable ``t -> (fx, fy, fz)``
    (e.g. :class:`ConstantForce`, :class:`WindowForce`, or the caller's own function).
    Every force is finite with each component within +-:data:`MAX_FORCE`.

    Raises
    ------
    TypeError
        ``profile`` is neither None, three numbers nor a callable, or the callable returns
        something other than three numbers.
    InvalidParameter
        A force is not finite or out of range.
    """
    if profile is None:
        return np.zeros((t.size, 3))
    if not callable(profile):
        f = vector("external_force", profile, 3, -MAX_FORCE, MAX_FORCE, "N")
        return np.tile(f, (t.size, 1))
    if isinstance(profile, ConstantForce | WindowForce):
        f = vector("external_force.force", profile.force, 3, -MAX_FORCE, MAX_FORCE, "N")
        on = np.ones(t.size, bool) if isinstance(profile, ConstantForce) else (
            (t >= profile.t_on) & (t < profile.t_off))  # fmt: skip
        out = np.zeros((t.size, 3))
        out[on] = f
        return out
    out = [profile(float(ti)) for ti in t]
    try:
        return array("external_force", out, (t.size, 3), -MAX_FORCE, MAX_FORCE)
    except TypeError:
        raise TypeError(f"external_force must return 3 numbers (fx, fy, fz), got "
                        f"{first_non_vector(out, 3)!r:.60}") from None  # fmt: skip
    except InvalidParameter:
        raise InvalidParameter("external_force", profile, f"a callable t -> finite (fx, fy, "
                               f"fz), each within +-{MAX_FORCE:g} [N]") from None  # fmt: skip

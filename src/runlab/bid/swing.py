"""Swing-foot reference of the BID controller (Englsberger et al., Sec. III-E).

The paper's feet are massless points: a swing foot only has to be at its target, the mean
CMP of its coming stance, at touchdown. In between it follows a smooth reference from its
lift-off point: a quintic smoothstep in x and y (zero velocity and acceleration at both
ends) and a quartic bump in z, ``SWING_CLEARANCE`` above the floor at mid-swing.

Beyond the paper (:mod:`runlab.bid.world_swing`) a foot's target moves while it swings; the
foot then re-plans its way there from where it is: :func:`min_jerk`, the quintic from the
foot's position, velocity and acceleration to rest at the target, which is the smoothstep
above when the target stays put (and so continues it), and :func:`swing_bump` on top of it.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit, jit_inline
from runlab.bid.poly import poly

SWING_CLEARANCE = 0.1  # [m] apex height of the swing-foot reference above the floor
_SMOOTHSTEP = (10.0, -15.0, 6.0)  # s(tau) = tau^3 (10 - 15 tau + 6 tau^2)


@jit_inline
def swing_reference(
    x0: float, y0: float, t0: float, x1: float, y1: float, t1: float, t: float, z_floor: float
) -> tuple[float, float, float]:
    """Swing-foot reference ``(x, y, z)`` [m] at time ``t`` [s].

    Parameters
    ----------
    x0, y0, t0
        Lift-off point [m] and time [s] of the foot.
    x1, y1, t1
        Foot target [m], the mean CMP of the coming stance (Eq. 22), and its previewed
        touchdown time [s]; the reference rests at the target after ``t1``.
    t
        Time [s].
    z_floor
        Floor height [m].
    """
    tau = swing_phase(t0, t1, t)
    s = tau * tau * tau * poly(_SMOOTHSTEP, tau, 0)
    z = z_floor + swing_bump(tau, SWING_CLEARANCE)
    return x0 + (x1 - x0) * s, y0 + (y1 - y0) * s, z


@jit_inline
def swing_phase(t0: float, t1: float, t: float) -> float:
    """Swing phase ``tau`` in ``[0, 1]`` at ``t`` [s] of a swing from ``t0`` to ``t1`` [s]."""
    tau = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
    return min(max(tau, 0.0), 1.0)


@jit_inline
def swing_bump(tau: float, clearance: float) -> float:
    """Height [m] of the swing foot above its floor line at phase ``tau``: the quartic
    ``16 c tau^2 (1 - tau)^2``, ``clearance`` [m] at mid-swing and flat at both ends."""
    return 16.0 * clearance * tau * tau * (1.0 - tau) * (1.0 - tau)


@jit_inline
def min_jerk(p0: float, v0: float, a0: float, p1: float, T: float,
             s: float) -> tuple[float, float, float]:  # fmt: skip
    """Position [m], velocity [m/s] and acceleration [m/s^2] at ``s`` [s] on the quintic
    from ``(p0, v0, a0)`` at 0 to rest at ``p1`` at ``T`` [s] (at rest there after ``T``).

    From rest (``v0 = a0 = 0``) it is the smoothstep of :func:`swing_reference`; re-planned
    from a point on itself toward the same ``p1`` and ``T`` it is itself, so a foot that
    re-plans at every tick moves smoothly however its target moves.
    """
    if not T > 0.0:
        return p1, 0.0, 0.0
    s = min(max(s, 0.0), T)
    d = p1 - p0
    c3 = (20.0 * d - 12.0 * v0 * T - 3.0 * a0 * T * T) / (2.0 * T**3)
    c4 = (-30.0 * d + 16.0 * v0 * T + 3.0 * a0 * T * T) / (2.0 * T**4)
    c5 = (12.0 * d - 6.0 * v0 * T - a0 * T * T) / (2.0 * T**5)
    p = p0 + s * (v0 + s * (0.5 * a0 + s * (c3 + s * (c4 + s * c5))))
    v = v0 + s * (a0 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)))
    a = a0 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5))
    return p, v, a


@jit
def min_jerk_path(q: np.ndarray, p1: np.ndarray, T: float, s: np.ndarray) -> np.ndarray:
    """:func:`min_jerk` per axis at many times: from the state ``q`` (3, n_axes) (position,
    velocity, acceleration rows) to rest at ``p1`` (n_axes,) at ``T`` [s]; ``s`` (n,) [s].
    Returns (3, n, n_axes): position, velocity and acceleration."""
    out = np.empty((3, s.size, p1.size))
    for k in range(s.size):
        for j in range(p1.size):
            p, v, a = min_jerk(q[0, j], q[1, j], q[2, j], p1[j], T, s[k])
            out[0, k, j] = p
            out[1, k, j] = v
            out[2, k, j] = a
    return out

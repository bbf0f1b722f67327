"""Swing-foot reference of the BID controller (Englsberger et al., Sec. III-E).

The paper's feet are massless points: a swing foot only has to be at its target, the mean
CMP of its coming stance, at touchdown. In between it follows a smooth reference from its
lift-off point: a quintic smoothstep in x and y (zero velocity and acceleration at both
ends) and a quartic bump in z, ``SWING_CLEARANCE`` above the floor at mid-swing.
"""

from __future__ import annotations

from runlab._jit import jit_inline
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
    tau = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
    tau = min(max(tau, 0.0), 1.0)
    s = tau * tau * tau * poly(_SMOOTHSTEP, tau, 0)
    z = z_floor + 16.0 * SWING_CLEARANCE * tau * tau * (1.0 - tau) * (1.0 - tau)
    return x0 + (x1 - x0) * s, y0 + (y1 - y0) * s, z

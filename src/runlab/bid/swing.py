"""Swing-foot reference of the BID controller (Englsberger et al., Sec. III-E).

The paper's feet are massless points: a swing foot only has to be at its target, the mean
CMP of its coming stance, at touchdown. In between it follows a smooth reference from its
lift-off point: a quintic smoothstep in x and y (zero velocity and acceleration at both
ends) and a quartic bump in z, ``SWING_CLEARANCE`` above the floor at mid-swing.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.bid.poly import poly

SWING_CLEARANCE = 0.1  # [m] apex height of the swing-foot reference above the floor
_SMOOTHSTEP = np.array([10.0, -15.0, 6.0])  # s(tau) = tau^3 (10 - 15 tau + 6 tau^2)


@jit
def swing_reference(
    lift_off: np.ndarray, t_lift_off: float, target: np.ndarray, t_arrive: float, t: float,
    z_floor: float, out: np.ndarray,
) -> None:  # fmt: skip
    """Write the swing-foot reference at time ``t`` into ``out`` (3,) [m].

    Parameters
    ----------
    lift_off
        Lift-off point (x, y) [m] of the foot.
    t_lift_off
        Lift-off time [s].
    target
        Foot target (x, y) [m], the mean CMP of the coming stance (Eq. 22).
    t_arrive
        Previewed touchdown time of that stance [s]; the reference rests at the target after.
    t
        Time [s].
    z_floor
        Floor height [m].
    out
        Foot position (3,) [m], written.
    """
    t0 = t_lift_off
    t1 = t_arrive
    tau = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
    tau = min(max(tau, 0.0), 1.0)
    s = tau * tau * tau * poly(_SMOOTHSTEP, tau, 0)
    out[0] = lift_off[0] + (target[0] - lift_off[0]) * s
    out[1] = lift_off[1] + (target[1] - lift_off[1]) * s
    out[2] = z_floor + 16.0 * SWING_CLEARANCE * tau * tau * (1.0 - tau) * (1.0 - tau)

"""Ballistic flight prediction: touchdown height, time to touchdown and touchdown velocity.

Englsberger et al., Sec. III-B, Eqs. (3)-(7). During flight the CoM follows
``x(t) = x0 + xdot0 t + g t^2 / 2`` with ``g = [0, 0, -g]`` (Eqs. 3, 4).
"""

from __future__ import annotations

import math

from runlab._jit import jit


@jit
def touchdown_height(
    z: float, zdot: float, z_floor: float, dz_TD_des: float, d_apex_TD_min: float, g: float
) -> float:
    """Touchdown height above the floor ``Delta z_TD`` [m], Eq. (7).

    ``min(dz_TD,des, z - z_floor + zdot^2 / (2 g) - d_apex,TD,min)``: the desired height,
    lowered so that touchdown lies at least ``d_apex,TD,min`` below the apex of the current
    parabola (which keeps the root of Eq. 6 real).
    """
    return min(dz_TD_des, z - z_floor + zdot * zdot / (2.0 * g) - d_apex_TD_min)


@jit
def time_to_touchdown(z: float, zdot: float, z_td: float, g: float) -> float:
    """Remaining time until the CoM descends to ``z_td`` [s], Eq. (6).

    With the time to the apex ``dt_apex = zdot / g`` of Eq. (5) (negative once past it),
    ``dt_TD = dt_apex + sqrt(dt_apex^2 + 2 (z - z_TD) / g)``. The radicand is clipped at
    zero (it is non-negative whenever ``z_td`` comes from Eq. 7) and the result at zero
    (a touchdown height that was passed already means touchdown now).
    """
    ta = zdot / g
    rad = ta * ta + 2.0 * (z - z_td) / g
    if rad < 0.0:
        rad = 0.0
    return max(ta + math.sqrt(rad), 0.0)


@jit
def predict_touchdown(
    z: float, zdot: float, z_floor: float, dz_TD_des: float, d_apex_TD_min: float, g: float
) -> tuple[float, float, float]:
    """Touchdown height, time and vertical velocity predicted from a flight state.

    Returns ``(z_TD, dt_TD, zdot_TD)`` with ``z_TD = z_floor + Delta z_TD`` (Eq. 7),
    ``dt_TD`` from Eq. (6) and ``zdot_TD = zdot - g dt_TD`` (Eq. 4).
    """
    z_td = z_floor + touchdown_height(z, zdot, z_floor, dz_TD_des, d_apex_TD_min, g)
    dt = time_to_touchdown(z, zdot, z_td, g)
    return z_td, dt, zdot - g * dt

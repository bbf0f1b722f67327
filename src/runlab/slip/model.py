"""Flight phases, touchdown geometry and energy of the extended SLIP (Sec. II, Eqs. 1-4).

Flight is ballistic and solved in closed form. All positions here are of the COM, with the
apex at ``x = x0``; stance positions are relative to the foot (see ``_stance.py``).
"""

from __future__ import annotations

import math

import numpy as np

from runlab.errors import InvalidParameter
from runlab.slip.params import ApexState, SlipParams


def paper_alpha(touchdown_angle: float) -> float:
    """Paper's ``alpha_td`` (Eq. 3) from runlab's ``touchdown_angle`` [rad].

    ``rho_td = l0 [cos(alpha_td), sin(alpha_td)]`` is the foot-to-COM vector; with the
    foot ahead of the COM it points backward, so ``alpha_td = pi - touchdown_angle``.
    This function and :func:`touchdown_angle_from_paper` are the one place where the
    two conventions meet.
    """
    return math.pi - touchdown_angle


def touchdown_angle_from_paper(alpha_td: float) -> float:
    """Inverse of :func:`paper_alpha`."""
    return math.pi - alpha_td


def touchdown_height(p: SlipParams, touchdown_angle: float) -> float:
    """COM height at touchdown, ``l0 sin(a)`` [m] (Eqs. 2-3)."""
    return p.rest_length * math.sin(touchdown_angle)


def check_touchdown_angle(p: SlipParams, apex: ApexState, touchdown_angle: float) -> float:
    """Validate a touchdown angle against the apex: ``0 < a < pi`` and ``l0 sin(a) <= y0``."""
    a = float(touchdown_angle)
    if not math.isfinite(a) or not (0.0 < a < math.pi):
        raise InvalidParameter("touchdown_angle", touchdown_angle, "in (0, pi) [rad]")
    y_td = touchdown_height(p, a)
    if apex.height < y_td:
        raise InvalidParameter(
            "apex.height",
            apex.height,
            f">= the touchdown height l0 sin(touchdown_angle) = {y_td:.6g} [m]",
        )
    return a


def fall_to_touchdown(
    p: SlipParams, apex: ApexState, touchdown_angle: float
) -> tuple[float, np.ndarray]:
    """Ballistic descent from the apex to touchdown (READING-NOTES item 3).

    Returns
    -------
    t_td : float
        Time from the apex to touchdown, ``sqrt(2 (y0 - l0 sin a) / g)`` [s].
    s_td : ndarray, shape (4,)
        Touchdown state relative to the foot, ``[-l0 cos a, l0 sin a, xdot0,
        -sqrt(2 g (y0 - l0 sin a))]``.
    """
    y_td = touchdown_height(p, touchdown_angle)
    drop = max(apex.height - y_td, 0.0)
    t_td = math.sqrt(2.0 * drop / p.gravity)
    s_td = np.array(
        [
            -p.rest_length * math.cos(touchdown_angle),
            y_td,
            apex.speed,
            -math.sqrt(2.0 * p.gravity * drop),
        ]
    )
    return t_td, s_td


def rise_to_apex(p: SlipParams, s_lo: np.ndarray) -> tuple[float, float, float]:
    """Ballistic ascent from liftoff to the next apex.

    Returns ``(t_rise [s], apex height [m], apex speed [m/s])``; requires ``vy > 0``.
    """
    vy = s_lo[3]
    t_up = vy / p.gravity
    return t_up, s_lo[1] + vy * vy / (2.0 * p.gravity), s_lo[2]


def apex_energy(p: SlipParams, apex: ApexState) -> float:
    """Total mechanical energy at the apex, ``m g y + m xdot^2 / 2`` [J]."""
    return p.mass * (p.gravity * apex.height + 0.5 * apex.speed**2)


def stance_energy(p: SlipParams, s: np.ndarray) -> np.ndarray:
    """Mechanical energy of stance states ``s[..., 4]`` (foot at the origin) [J].

    Kinetic + gravitational + spring energy; the damper stores none.
    """
    s = np.asarray(s, dtype=float)
    r = np.hypot(s[..., 0], s[..., 1])
    return (
        0.5 * p.mass * (s[..., 2] ** 2 + s[..., 3] ** 2)
        + p.mass * p.gravity * s[..., 1]
        + 0.5 * p.stiffness * (r - p.rest_length) ** 2
    )


def leg_force(p: SlipParams, s: np.ndarray, damping: float, rdot_td: float) -> np.ndarray:
    """Leg force of Eq. (1) with shifted damping, for stance states ``s[..., 4]`` [N].

    ``F = -k (|r| - l0) - d (|r|' - |r|'_td)``; positive pushes the mass away from the foot
    (READING-NOTES item 1).
    """
    s = np.asarray(s, dtype=float)
    r = np.hypot(s[..., 0], s[..., 1])
    rdot = (s[..., 0] * s[..., 2] + s[..., 1] * s[..., 3]) / r
    return -p.stiffness * (r - p.rest_length) - damping * (rdot - rdot_td)


# Speeds within this band of zero count as hopping in place [m/s].
SPEED_ZERO_TOL = 1e-9


def travel_direction(speed: float) -> float:
    """Direction of travel, +1 or -1; speeds within ``SPEED_ZERO_TOL`` of 0 count as +1."""
    return 1.0 if speed >= -SPEED_ZERO_TOL else -1.0

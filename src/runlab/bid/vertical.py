"""Vertical stance plan: a quartic ``z(t_s)`` meeting four linear conditions and the apex height.

Englsberger et al., Sec. III-C, Eqs. (8)-(17). Coefficients are in ascending powers of the
time since touchdown ``t_s``: ``z(t_s) = sum_k p_z[k] t_s^k``.

The four linear conditions (8) are ``z(0) = z_TD``, ``zdot(0) = zdot_TD``,
``zddot(0) = -g`` and ``zddot(T_s) = -g`` (rows 3-4 of ``B_z`` are accelerations). They fix
``p_z[0:3] = [z_TD, zdot_TD, -g/2]`` and ``p_z[3] = -2 T_s p_z[4]``: the null-space vector
of Eq. (11) is ``r_z = [0, 0, 0, -2 T_s, 1]``. The apex condition (14)-(16) is quadratic
in the quartic coefficient; its root with a positive take-off velocity is Eq. (17).

Note on Eq. (17): it gives the *quartic coefficient* ``p_z[4]``. That equals the paper's
``p~_z`` when the particular solution ``p_z,0`` has a zero last entry, but not for the
pseudo-inverse ``p_z,0`` of Eq. (10), whose last entry is non-zero. The plan itself (the
polynomial) is the same either way; :func:`plan_vertical` returns it, and
``tests/bid/test_vertical.py`` checks it against a numerical root of (16) built with (10).
"""

from __future__ import annotations

import math

import numpy as np

from runlab._jit import jit
from runlab.bid.params import BIDParams
from runlab.bid.poly import poly
from runlab.errors import StepFailure
from runlab.parameters import real


class InfeasiblePlan(StepFailure):
    """The requested stance plan does not exist (e.g. the apex height cannot be reached)."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(reason, message)
        self._args = (reason, message)


def vertical_boundary_matrix(T_s: float) -> np.ndarray:
    """``B_z`` (4x5) of Eq. (8): position and velocity at 0, accelerations at 0 and ``T_s``."""
    T = T_s
    return np.array(
        [
            [1.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 2.0, 0.0, 0.0],
            [0.0, 0.0, 2.0, 6.0 * T, 12.0 * T * T],
        ]
    )


@jit
def apex_discriminant(T_s: float, g: float, z_td: float, zdot_td: float, z_apex: float) -> float:
    """Radicand of Eq. (17), ``g (g T_s^2 - 4 zdot_TD T_s + 8 (z_apex,des - z_TD))``."""
    return g * (g * T_s * T_s - 4.0 * zdot_td * T_s + 8.0 * (z_apex - z_td))


@jit
def vertical_coefficients(
    T_s: float, g: float, z_td: float, zdot_td: float, z_apex: float, out: np.ndarray
) -> int:
    """Write the quartic ``p_z`` into ``out[0:5]``; return 0, or 1 if infeasible.

    Infeasible means the radicand of Eq. (17) is negative (no real root) or the take-off
    velocity would not be positive (the apex would lie before take-off).
    """
    T = T_s
    rad = apex_discriminant(T, g, z_td, zdot_td, z_apex)
    if not rad > g * g * T * T:  # zdot_TO = (-g T + sqrt(rad)) / 2 must be > 0
        return 1
    c4 = (2.0 * zdot_td - g * T - math.sqrt(rad)) / (4.0 * T * T * T)  # Eq. (17)
    out[0] = z_td
    out[1] = zdot_td
    out[2] = -0.5 * g
    out[3] = -2.0 * T * c4
    out[4] = c4
    return 0


@jit
def takeoff_state(T_s: float, pz: np.ndarray) -> tuple[float, float]:
    """Take-off height and vertical velocity ``(z_TO, zdot_TO)``, Eqs. (12)-(13)."""
    return poly(pz, T_s, 0), poly(pz, T_s, 1)


#: Largest magnitude of a position [m], velocity [m/s] or time [s] the planners take; far
#: beyond any running robot, and well inside the range where the polynomials stay finite.
INPUT_LIMIT = 1e6


def _finite(name: str, value: float) -> float:
    return real(name, value, -INPUT_LIMIT, INPUT_LIMIT)


def _finite_plan(out: np.ndarray, what: str) -> np.ndarray:
    """``out``, or :class:`InfeasiblePlan` when a coefficient overflowed."""
    if not np.all(np.isfinite(out)):
        raise InfeasiblePlan(f"non_finite_{what}_plan", f"the {what} plan's coefficients are "
                             f"not finite ({out.tolist()})")  # fmt: skip
    return out


def plan_vertical(p: BIDParams, z_td: float, zdot_td: float, z_floor: float | None = None):
    """Quartic vertical stance plan ``p_z`` (5,), ascending powers of ``t_s``, Eqs. (8)-(17).

    Parameters
    ----------
    p
        Design parameters (``T_s``, ``g``, ``dz_apex``).
    z_td, zdot_td
        CoM height [m] and vertical velocity [m/s] at touchdown.
    z_floor
        Floor height [m] of the coming flight's apex target ``z_floor + dz_apex`` (Eq. 15);
        default ``p.z_floor``.

    Returns
    -------
    numpy.ndarray
        ``p_z`` such that ``z(0) = z_td``, ``zdot(0) = zdot_td``, ``zddot(0) = zddot(T_s) = -g``
        and the apex after take-off, Eq. (14), is ``z_floor + dz_apex``.

    Raises
    ------
    InvalidParameter
        A non-finite input.
    InfeasiblePlan
        No plan reaches the apex height with a positive take-off velocity.
    """
    if not isinstance(p, BIDParams):
        raise TypeError(f"p must be a BIDParams, got {type(p).__name__}")
    z_td = _finite("z_td", z_td)
    zdot_td = _finite("zdot_td", zdot_td)
    zf = p.z_floor if z_floor is None else _finite("z_floor", z_floor)
    out = np.empty(5)
    if vertical_coefficients(p.T_s, p.g, z_td, zdot_td, zf + p.dz_apex, out):
        raise InfeasiblePlan(
            "infeasible_vertical_plan",
            f"no stance of {p.T_s:g} s from z_TD = {z_td:g} m, zdot_TD = {zdot_td:g} m/s "
            f"reaches the apex height {zf + p.dz_apex:g} m with a positive take-off velocity",
        )
    return _finite_plan(out, "vertical")

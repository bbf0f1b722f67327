"""The TSLIP-VPPC formulas, written once (Secer & Cinar, Sec. IV-A; READING-NOTES item 7).

All functions are compiled scalar kernels on the stance state
``(x, y, th, vx, vy, w)``: COM position [m] relative to the stance foot, trunk pitch [rad]
(counter-clockwise), and their rates. Conventions in :mod:`runlab.tslip.params`.

Derivation of the hip torque
----------------------------
The leg is massless, so the forces on it balance: the ground reaction force ``G`` at the
foot is the force that the leg passes to the hip, and its moments about the hip balance the
hip torque ``tau`` that the trunk applies to the leg, ``tau = r_hip x G`` (``r_hip`` from
the foot to the hip). The spring-damper acts along the leg, so ``G . u = F`` with the unit
leg vector ``u = r_hip / r``. For ``G`` to pass through the VPP, ``G`` is parallel to
``p = r_vpp - r_foot``:

    G = F p / (p . u),        tau = F r (u x p) / (p . u).

Writing ``r_vpp - r_hip = d_hip e(th) + d_vpp e(th + vpp_angle)`` in the leg frame, with the
paper's clockwise ``theta = -th``, ``theta_vpp = -vpp_angle`` and ``psi = alpha + theta +
pi/2`` (``alpha`` the angle of ``u`` from the horizontal), the components of
``r_vpp - r_hip`` along and across ``u`` are ``-(d_hip cos psi + d_vpp cos(psi + theta_vpp))``
and ``d_hip sin psi + d_vpp sin(psi + theta_vpp)``, so

    tau = F r (d_hip sin psi + d_vpp sin(psi + theta_vpp))
              / (r - d_hip cos psi - d_vpp cos(psi + theta_vpp)),

the paper's formula (:func:`paper_hip_torque`; ``tests/tslip/test_model.py`` checks that the
two agree). The trunk and leg together feel only ``G`` at the foot and gravity, so

    m r_com'' = G - m g [0, 1],      I th'' = (r_foot - r_com) x G,

which equals the paper's ``J_psi tau + J_hip F`` form (the test's reference integrates that
form).
"""

from __future__ import annotations

import math

from runlab._jit import jit, jit_inline


@jit_inline
def hip_state(x, y, th, vx, vy, w, dh):
    """Hip position and velocity ``(hx, hy, hvx, hvy)`` [m, m/s]: ``COM - d_hip e(th)``."""
    s = math.sin(th)
    c = math.cos(th)
    return x + dh * s, y - dh * c, vx + dh * c * w, vy + dh * s * w


@jit_inline
def vpp_point(x, y, th, dv, av):
    """VPP position ``COM + d_vpp e(th + vpp_angle)`` [m]."""
    return x - dv * math.sin(th + av), y + dv * math.cos(th + av)


@jit_inline
def leg_length_rate(x, y, th, vx, vy, w, dh):
    """Hip-to-foot length ``r`` [m] and its rate ``rdot`` [m/s] (foot at the origin)."""
    hx, hy, hvx, hvy = hip_state(x, y, th, vx, vy, w, dh)
    r = math.sqrt(hx * hx + hy * hy)
    return r, (hx * hvx + hy * hvy) / r


@jit_inline
def leg_force(r, rdot, k, l0, d, rdot_td):
    """Shifted-damping leg force ``F = -k (r - l0) - d (rdot - rdot_td)`` [N] (0 at touchdown)."""
    return -k * (r - l0) - d * (rdot - rdot_td)


@jit
def stance_forces(x, y, th, vx, vy, w, k, l0, dh, d, rdot_td, dv, av):
    """Leg force, ground reaction force and hip torque in stance (foot at the origin).

    Returns
    -------
    F : float
        Leg force [N] along the leg (positive pushing).
    gx, gy : float
        Ground reaction force [N] through the VPP (NaN when the VPP direction is
        perpendicular to the leg or behind the foot, ``p . u <= 0``).
    tau : float
        Hip torque [N m] that the trunk applies to the leg (counter-clockwise positive).
    """
    hx, hy, hvx, hvy = hip_state(x, y, th, vx, vy, w, dh)
    r = math.sqrt(hx * hx + hy * hy)
    rdot = (hx * hvx + hy * hvy) / r
    f = leg_force(r, rdot, k, l0, d, rdot_td)
    px, py = vpp_point(x, y, th, dv, av)
    pu = (px * hx + py * hy) / r
    if not pu > 0.0:
        return f, math.nan, math.nan, math.nan
    gx = f * px / pu
    gy = f * py / pu
    return f, gx, gy, hx * gy - hy * gx


@jit
def stance_rhs(x, y, th, vx, vy, w, m, inertia, k, l0, dh, g, d, rdot_td, dv, av):
    """Stance accelerations ``(ax, ay, alpha)``: ``m a = G - m g``, ``I alpha = -r_com x G``."""
    _, gx, gy, _ = stance_forces(x, y, th, vx, vy, w, k, l0, dh, d, rdot_td, dv, av)
    return gx / m, gy / m - g, (y * gx - x * gy) / inertia


@jit
def touchdown_gap(y, th, a, l0, dh):
    """Hip height above the touchdown height ``l0 sin(a)`` [m]: the touchdown event is 0."""
    return y - dh * math.cos(th) - l0 * math.sin(a)


def paper_hip_torque(force: float, leg_length: float, alpha: float, theta: float, d_hip: float,
                     d_vpp: float, theta_vpp: float) -> float:  # fmt: skip
    """The hip torque as the paper prints it (Sec. IV-A), in the paper's conventions [N m].

    ``tau = F r (d_hip sin psi + d_vpp sin(psi + theta_vpp)) /
    (r - d_hip cos psi - d_vpp cos(psi + theta_vpp))`` with ``psi = alpha + theta + pi/2``;
    ``alpha`` is the angle of the foot-to-hip vector from the horizontal, ``theta`` and
    ``theta_vpp`` are clockwise (:func:`runlab.tslip.params.to_paper`). Not used by the
    simulation: it is the reference the derived form is tested against.
    """
    psi = alpha + theta + math.pi / 2
    num = d_hip * math.sin(psi) + d_vpp * math.sin(psi + theta_vpp)
    den = leg_length - d_hip * math.cos(psi) - d_vpp * math.cos(psi + theta_vpp)
    return force * leg_length * num / den


def mechanical_energy(state, m: float, inertia: float, k: float, l0: float, dh: float,
                      g: float) -> float:  # fmt: skip
    """Kinetic + gravitational + spring energy [J] of a stance state (foot at the origin)."""
    x, y, th, vx, vy, w = (float(v) for v in state)
    r, _ = leg_length_rate(x, y, th, vx, vy, w, dh)
    return 0.5 * m * (vx * vx + vy * vy) + 0.5 * inertia * w * w + m * g * y + 0.5 * k * (
        r - l0
    ) ** 2


def angular_momentum_about_foot(state, m: float, inertia: float) -> float:
    """Angular momentum about the stance foot (the origin) [kg m^2/s]: ``I w + m r x v``."""
    x, y, _, vx, vy, w = (float(v) for v in state)
    return inertia * w + m * (x * vy - y * vx)

"""An independent TSLIP-VPPC: the paper's generalized-coordinate form, integrated by SciPy.

Secer & Cinar Sec. IV-A: ``q = [x, y, theta]`` with the paper's **clockwise** pitch,
``qdd = diag(1/m, 1/m, 1/I) (J_psi^T tau + J_r^T F - [0, m g, 0])``, where ``F`` acts on
the leg length ``r = |r_hip|`` and the hip torque ``tau`` (the paper's printed formula) on
the leg-to-trunk angle ``psi = alpha + theta + pi/2``. Nothing here is shared with
``runlab.tslip`` except :func:`runlab.tslip.model.paper_hip_torque`, the printed formula.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from runlab.tslip.model import paper_hip_torque


def paper_accel(q, qd, m, inertia, k, l0, dh, g, d, rdot_td, d_vpp, th_vpp):
    """``qdd`` of the paper's stance dynamics (foot at the origin, clockwise theta)."""
    x, y, th = q
    hx, hy = x - dh * math.sin(th), y - dh * math.cos(th)
    dhip = np.array([[1.0, 0.0, -dh * math.cos(th)], [0.0, 1.0, dh * math.sin(th)]])
    r = math.hypot(hx, hy)
    jr = (hx * dhip[0] + hy * dhip[1]) / r  # dr/dq
    jalpha = (hx * dhip[1] - hy * dhip[0]) / (r * r)  # d alpha / dq
    jpsi = jalpha + np.array([0.0, 0.0, 1.0])
    rdot = jr @ qd
    f = -k * (r - l0) - d * (rdot - rdot_td)
    tau = paper_hip_torque(f, r, math.atan2(hy, hx), th, dh, d_vpp, th_vpp)
    gen = jr * f + jpsi * tau - np.array([0.0, m * g, 0.0])
    return gen / np.array([m, m, inertia]), f


def reference_apex(p, apex, cmd, rtol=1e-12):
    """Next apex ``(height, speed, pitch_ccw, pitch_rate_ccw)`` by DOP853 and root finds."""
    m, inertia, k, l0, dh, g = (p.mass, p.inertia, p.stiffness, p.rest_length, p.hip_offset,
                                p.gravity)  # fmt: skip
    th0, w0 = -apex.pitch, -apex.pitch_rate  # paper's clockwise pitch
    th_vpp = -cmd.vpp_angle
    a = cmd.touchdown_angle

    def gap(t):  # hip height above l0 sin(a) in the descent
        return apex.height - 0.5 * g * t * t - dh * math.cos(th0 + w0 * t) - l0 * math.sin(a)

    ts = np.linspace(0.0, 2.0, 4001)
    i = int(np.argmax([gap(t) <= 0 for t in ts]))
    t_td = brentq(gap, ts[i - 1], ts[i], xtol=1e-15)
    th = th0 + w0 * t_td
    y, vy = apex.height - 0.5 * g * t_td**2, -g * t_td
    hx = dh * math.sin(th)  # hip x relative to the COM (paper: x - dh sin th)
    foot_rel = -hx + l0 * math.cos(a)  # foot x relative to the COM
    q0 = np.array([-foot_rel, y, th])
    qd0 = np.array([apex.speed, vy, w0])
    # Leg length rate at touchdown.
    hxr, hyr = q0[0] - dh * math.sin(th), y - dh * math.cos(th)
    hvx, hvy = qd0[0] - dh * math.cos(th) * w0, qd0[1] + dh * math.sin(th) * w0
    rdot_td = (hxr * hvx + hyr * hvy) / math.hypot(hxr, hyr)
    args = (m, inertia, k, l0, dh, g, cmd.damping, rdot_td, cmd.vpp_distance, th_vpp)

    def rhs(_t, s):
        qdd, _ = paper_accel(s[:3], s[3:], *args)
        return np.concatenate([s[3:], qdd])

    def liftoff(_t, s):
        return paper_accel(s[:3], s[3:], *args)[1]

    liftoff.terminal = True
    liftoff.direction = -1
    s0 = np.concatenate([q0, qd0])
    # Start just after touchdown, where F > 0, so that the event is the liftoff.
    sol = solve_ivp(rhs, (0.0, 1e-4), s0, method="DOP853", rtol=rtol, atol=1e-13)
    sol = solve_ivp(rhs, (1e-4, 2.0), sol.y[:, -1], method="DOP853", rtol=rtol, atol=1e-13,
                    events=liftoff)  # fmt: skip
    s = sol.y_events[0][0]
    t_up = s[4] / g
    return (s[1] + 0.5 * s[4] * t_up, s[3], -(s[2] + s[5] * t_up), -s[5])

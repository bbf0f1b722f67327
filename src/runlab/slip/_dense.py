"""Compiled scalar evaluation of a step's dense output (the controller's hot path).

Same formulas as :meth:`runlab.slip.return_map.SlipStep.com_state`, for one time: exact
ballistic flights, and in stance the quintic Hermite interpolation of the integrator's
steps with the acceleration re-evaluated from Eq. (1).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _accel(x, y, vx, vy, fx, k, l0, d, rdot_td, m, g):
    rx, ry = x - fx, y
    r = math.sqrt(rx * rx + ry * ry)
    rdot = (rx * vx + ry * vy) / r
    f = -k * (r - l0) - d * (rdot - rdot_td)
    return rx * f / (m * r), ry * f / (m * r) - g


@njit(cache=True, nogil=True)
def com_state_at(t, ev, apex, lo, st, S, A, phys):
    """``(pos, vel, acc)`` at step time ``t``.

    ``ev = [t_td, t_lo, x0]``, ``apex = [height, speed]``, ``lo`` the liftoff state,
    ``st, S, A`` the stance nodes (times, states, accelerations),
    ``phys = [foot_x, k, l0, d, rdot_td, m, g]``.
    """
    g = phys[6]
    pos, vel, acc = np.empty(2), np.empty(2), np.empty(2)
    if t < ev[0]:
        pos[0], pos[1] = ev[2] + apex[1] * t, apex[0] - 0.5 * g * t * t
        vel[0], vel[1] = apex[1], -g * t
        acc[0], acc[1] = 0.0, -g
        return pos, vel, acc
    if t > ev[1]:
        u = t - ev[1]
        pos[0], pos[1] = lo[0] + lo[2] * u, lo[1] + lo[3] * u - 0.5 * g * u * u
        vel[0], vel[1] = lo[2], lo[3] - g * u
        acc[0], acc[1] = 0.0, -g
        return pos, vel, acc
    tt = min(max(t - ev[0], 0.0), st[-1])
    n = st.size
    i = np.searchsorted(st, tt, side="right") - 1
    i = min(max(i, 0), n - 2)
    h = st[i + 1] - st[i]
    s = (tt - st[i]) / h
    s2, s3 = s * s, s * s * s
    s4, s5 = s3 * s, s3 * s2
    H0 = 1 - 10 * s3 + 15 * s4 - 6 * s5
    H1 = s - 6 * s3 + 8 * s4 - 3 * s5
    H2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5
    H3 = 10 * s3 - 15 * s4 + 6 * s5
    H4 = -4 * s3 + 7 * s4 - 3 * s5
    H5 = 0.5 * s3 - s4 + 0.5 * s5
    D0 = -30 * s2 + 60 * s3 - 30 * s4
    D1 = 1 - 18 * s2 + 32 * s3 - 15 * s4
    D2 = s - 4.5 * s2 + 6 * s3 - 2.5 * s4
    D3 = 30 * s2 - 60 * s3 + 30 * s4
    D4 = -12 * s2 + 28 * s3 - 15 * s4
    D5 = 1.5 * s2 - 4 * s3 + 2.5 * s4
    for c in range(2):
        p0, v0, a0 = S[i, c], S[i, 2 + c], A[i, c]
        p1, v1, a1 = S[i + 1, c], S[i + 1, 2 + c], A[i + 1, c]
        pos[c] = H0 * p0 + h * H1 * v0 + h * h * H2 * a0 + H3 * p1 + h * H4 * v1 + h * h * H5 * a1
        vel[c] = D0 * p0 / h + D1 * v0 + h * D2 * a0 + D3 * p1 / h + D4 * v1 + h * D5 * a1
    acc[0], acc[1] = _accel(pos[0], pos[1], vel[0], vel[1], phys[0], phys[1], phys[2],
                            phys[3], phys[4], phys[5], g)  # fmt: skip
    return pos, vel, acc

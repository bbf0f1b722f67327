"""Compiled dense output of a simulated step (:class:`runlab.slip.SlipStep`).

Flights are exact (:func:`runlab.slip.model.flight`); stance interpolates the integrator's
accepted steps with quintic Hermite polynomials (:func:`hermite5`) and re-evaluates the
acceleration from Eq. (1) at the interpolated state. :func:`com_state_at` (one time, the
biped controller's hot path) and :func:`com_states` (many times, ``SlipStep.com_state``)
share :func:`_state`, so the two give the same numbers.

The step is passed as arrays: ``ev = [t_td, t_lo, x0]`` [s, s, m], ``apex = [height,
speed]``, ``lo`` the liftoff state ``[x, y, vx, vy]``, ``st, S, A`` the stance nodes (times
from touchdown [s], world-frame states ``(n, 4)``, accelerations ``(n, 2)`` from
:func:`node_accels`) and ``phys = [foot_x, k, l0, d, rdot_td, m, g]``.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.slip.model import flight, leg_length_force, stance_accel


@jit
def hermite5(s: float, h: float, p0: float, v0: float, a0: float, p1: float, v1: float,
             a1: float) -> tuple[float, float]:  # fmt: skip
    """Quintic Hermite interpolation on an interval of length ``h``.

    The quintic with value ``p``, first derivative ``v`` and second derivative ``a`` given
    at both ends (``p0, v0, a0`` at the start, ``p1, v1, a1`` at the end), evaluated at the
    fraction ``s`` in [0, 1] of the interval. Returns its value and first derivative there.
    """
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
    pos = H0 * p0 + h * H1 * v0 + h * h * H2 * a0 + H3 * p1 + h * H4 * v1 + h * h * H5 * a1
    vel = D0 * p0 / h + D1 * v0 + h * D2 * a0 + D3 * p1 / h + D4 * v1 + h * D5 * a1
    return pos, vel


@jit
def node_accels(S: np.ndarray, phys: np.ndarray) -> np.ndarray:
    """Stance accelerations ``(n, 2)`` [m/s^2] of the world-frame stance states ``S``."""
    out = np.empty((S.shape[0], 2))
    for i in range(S.shape[0]):
        out[i, 0], out[i, 1] = stance_accel(S[i, 0] - phys[0], S[i, 1], S[i, 2], S[i, 3],
                                            phys[5], phys[1], phys[2], phys[6], phys[3],
                                            phys[4])  # fmt: skip
    return out


@jit
def _state(t, ev, apex, lo, st, S, A, phys):
    """COM ``(x, y, vx, vy, ax, ay)`` at step time ``t`` [s] (m, m/s, m/s^2).

    Returns floats rather than filling arrays: the biped controller calls this every tick.
    """
    g = phys[6]
    if t < ev[0]:
        # From the apex; its vertical speed as -0.0 keeps vy = -g t signed at t = 0.
        x0, y0, vx0 = ev[2], apex[0], apex[1]
        x, y, vx, vy = flight(x0, y0, vx0, -0.0, g, t)
        return x, y, vx, vy, 0.0, -g
    if t > ev[1]:
        u, x0, y0, vx0, vy0 = t - ev[1], lo[0], lo[1], lo[2], lo[3]
        x, y, vx, vy = flight(x0, y0, vx0, vy0, g, u)
        return x, y, vx, vy, 0.0, -g
    tt = min(max(t - ev[0], 0.0), st[-1])
    i = np.searchsorted(st, tt, side="right") - 1
    i = min(max(i, 0), st.size - 2)
    h = st[i + 1] - st[i]
    s = (tt - st[i]) / h
    x0, y0, vx0, vy0, ax0, ay0 = S[i, 0], S[i, 1], S[i, 2], S[i, 3], A[i, 0], A[i, 1]
    x1, y1, vx1, vy1, ax1, ay1 = (S[i + 1, 0], S[i + 1, 1], S[i + 1, 2], S[i + 1, 3],
                                  A[i + 1, 0], A[i + 1, 1])  # fmt: skip
    foot_x, k, l0, d, rdot_td, m = phys[0], phys[1], phys[2], phys[3], phys[4], phys[5]
    x, vx = hermite5(s, h, x0, vx0, ax0, x1, vx1, ax1)
    y, vy = hermite5(s, h, y0, vy0, ay0, y1, vy1, ay1)
    rx, ry = x - foot_x, y
    r, f = leg_length_force(rx, ry, vx, vy, k, l0, d, rdot_td)
    # x F / (m r) rather than stance_accel's (F / (m r)) x: the biped controller's reference
    # accelerations have always had this rounding, and its runs move by up to 1e-7 if not.
    return x, y, vx, vy, rx * f / (m * r), ry * f / (m * r) - g


@jit
def com_state_at(t, ev, apex, lo, st, S, A, phys):
    """``(pos, vel, acc)`` of the COM at step time ``t`` [s], each of shape (2,)."""
    x, y, vx, vy, ax, ay = _state(t, ev, apex, lo, st, S, A, phys)
    pos, vel, acc = np.empty(2), np.empty(2), np.empty(2)
    pos[0], pos[1], vel[0], vel[1], acc[0], acc[1] = x, y, vx, vy, ax, ay
    return pos, vel, acc


@jit
def com_states(ts, ev, apex, lo, st, S, A, phys):
    """:func:`com_state_at` at each of the times ``ts`` (n,); arrays of shape (n, 2)."""
    n = ts.size
    pos, vel, acc = np.empty((n, 2)), np.empty((n, 2)), np.empty((n, 2))
    for j in range(n):
        x, y, vx, vy, ax, ay = _state(ts[j], ev, apex, lo, st, S, A, phys)
        pos[j, 0], pos[j, 1], vel[j, 0], vel[j, 1], acc[j, 0], acc[j, 1] = x, y, vx, vy, ax, ay
    return pos, vel, acc

"""Compiled dense output of a TSLIP step (:class:`runlab.tslip.TslipStep`).

Flights are exact (ballistic COM, constant pitch rate). Stance interpolates the integrator's
accepted steps with quintic Hermite polynomials (:func:`runlab.slip._dense.hermite5`) in
``x``, ``y`` and ``th`` and re-evaluates the accelerations from the stance dynamics at the
interpolated state.

Arrays: ``ev = [t_td, t_lo, x0, foot_x]``, ``apex = [height, speed, pitch, pitch_rate]``,
``lo`` the world-frame liftoff state (6,), ``st, S, A`` the stance nodes (times from
touchdown, world-frame states (n, 6), accelerations (n, 3)), ``pr`` the stance parameter
tuple of :func:`runlab.tslip._stance.stance`.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.slip._dense import hermite5
from runlab.tslip.model import stance_rhs


@jit
def node_accels(S, foot_x, pr):
    """Stance accelerations ``(n, 3)`` of the world-frame stance states ``S`` (n, 6)."""
    m, inertia, k, l0, dh, g, d, rdot_td, dv, av = pr
    out = np.empty((S.shape[0], 3))
    for i in range(S.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = stance_rhs(S[i, 0] - foot_x, S[i, 1], S[i, 2],
                                                     S[i, 3], S[i, 4], S[i, 5], m, inertia, k,
                                                     l0, dh, g, d, rdot_td, dv, av)  # fmt: skip
    return out


@jit
def state_at(t, ev, apex, lo, st, S, A, pr, out):
    """Fill ``out`` (9,) with ``x, y, th, vx, vy, w, ax, ay, alpha`` at step time ``t`` [s]."""
    m, inertia, k, l0, dh, g, d, rdot_td, dv, av = pr
    if t < ev[0] or t > ev[1]:
        if t < ev[0]:
            u, x0, y0, th0, vx0, vy0, w0 = t, ev[2], apex[0], apex[2], apex[1], 0.0, apex[3]
        else:
            u, x0, y0, th0, vx0, vy0, w0 = t - ev[1], lo[0], lo[1], lo[2], lo[3], lo[4], lo[5]
        out[0] = x0 + vx0 * u
        out[1] = y0 + vy0 * u - 0.5 * g * u * u
        out[2] = th0 + w0 * u
        out[3] = vx0
        out[4] = vy0 - g * u
        out[5] = w0
        out[6] = 0.0
        out[7] = -g
        out[8] = 0.0
        return
    tt = min(max(t - ev[0], 0.0), st[-1])
    i = np.searchsorted(st, tt, side="right") - 1
    i = min(max(i, 0), st.size - 2)
    h = st[i + 1] - st[i]
    s = (tt - st[i]) / h
    for j in range(3):
        out[j], out[3 + j] = hermite5(s, h, S[i, j], S[i, 3 + j], A[i, j], S[i + 1, j],
                                      S[i + 1, 3 + j], A[i + 1, j])  # fmt: skip
    out[6], out[7], out[8] = stance_rhs(out[0] - ev[3], out[1], out[2], out[3], out[4], out[5],
                                        m, inertia, k, l0, dh, g, d, rdot_td, dv, av)  # fmt: skip

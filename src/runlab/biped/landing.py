"""Touchdown under a strict zero-order hold: the torque held across the impact loads the foot.

Under a strict hold the torque computed at the last flight tick stays on past the impact
until the next tick. The legs have no springs: a stance leg carries load only through its
hip torques, so a small flight torque held into stance unloads the foot at once (a
liftoff 0.3 ms after the touchdown, measured at 4 m/s). At a tick whose look-ahead
``window`` contains the predicted touchdown of the landing foot (``y + y' window <= 0``,
falling), :func:`landing_guard` evaluates the ground force right after the impact (the
plastic impact map at the current configuration, then the pinned-foot dynamics) under the
commanded torque; if it is below ``f_min`` it adds the smallest change of the landing
leg's two torques that brings it to ``f_min``. The force is affine in the torque, so the
change is exact for that state: ``dtau = (f_min - lambda_y) g / |g|^2`` with
``g = d lambda_y / d tau`` over the leg's joints.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.biped.equations import impact, solve
from runlab.biped.kernel import all_terms


@jit
def predicted_touchdown(feet, Jfeet, v, leg, window):
    """Whether foot ``leg``, above the ground and falling, reaches it within ``window`` [s]
    at its current vertical speed."""
    y = feet[leg, 1]
    vy = 0.0
    for k in range(v.shape[0]):
        vy += Jfeet[leg, 1, k] * v[k]
    return window > 0.0 and y > 0.0 and vy < 0.0 and y + vy * window <= 0.0


@jit
def landing_force(tau, q, v, leg, tab):
    """Vertical ground force on foot ``leg`` right after its impact at ``(q, v)`` under the
    torque ``tau`` [N]."""
    vp = impact(q, v, leg, tab)[0]
    M, h, _, _, _, _, _, Jf, dJf = all_terms(q, vp, tab)
    return solve(M, h, tau, leg, Jf, dJf)[1][1]


@jit
def landing_guard(tau, q, v, leg, tab, feet, Jfeet, window, f_min):
    """Raise the landing leg's torques in place so that the foot lands loaded with at least
    ``f_min`` [N] (see the module); returns whether ``tau`` changed."""
    if not predicted_touchdown(feet, Jfeet, v, leg, window):
        return False
    lam = landing_force(tau, q, v, leg, tab)
    if lam >= f_min:
        return False
    g = np.zeros(2)
    trial = tau.copy()
    for i in range(2):
        j = 2 * leg + i
        trial[j] = tau[j] + 1.0
        g[i] = landing_force(trial, q, v, leg, tab) - lam
        trial[j] = tau[j]
    n2 = g[0] * g[0] + g[1] * g[1]
    if not n2 > 0.0:
        return False
    s = (f_min - lam) / n2
    tau[2 * leg] += s * g[0]
    tau[2 * leg + 1] += s * g[1]
    return True

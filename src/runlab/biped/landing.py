"""Touchdown under a strict zero-order hold: the torque held across the impact loads the foot.

Under a strict hold the torque computed at the last flight tick stays on past the impact
until the next tick. The legs have no springs: a stance leg carries load only through its
hip torques, so a small flight torque held into stance unloads the foot at once (a
liftoff 0.3 ms after the touchdown, measured at 4 m/s). At a tick whose look-ahead
``window`` contains the predicted touchdown of the landing foot (``y + y' window <= 0``,
falling; ``y`` above the ground level the controller has learnt), :func:`landing_guard`
evaluates the ground force right after the impact (the
plastic impact map at the current configuration, then the pinned-foot dynamics) under the
commanded torque; if it is below ``f_min`` it adds the smallest change of the landing
leg's two torques that brings it to ``f_min``. The force is affine in the torque, so the
change is exact for that state: ``dtau = (f_min - lambda_y) g / |g|^2`` with
``g = d lambda_y / d tau`` over the leg's joints.

The same look-ahead holds just below the believed level while the foot falls: a contact
inside the last tick or hidden by a tick of delay, or a foot the estimate puts under the
level. Only just: within ``lookback`` of the foot's fall plus ``depth`` (twice the
estimate's margin). Further down the ground is lower than believed, and a guard that
loaded a foot there extended the leg into the void. With a friction
coefficient ``mu`` (the controller's ``command_friction``) the guard also keeps the landing
force inside ``|lambda_x| <= mu lambda_y``: where the loaded force is outside, the leg's two
torques, which set both of its components, move it to the cone's edge (a 2x2 solve of the
same affine map). The last flight torque, held into the stance, pushing the pinned foot
sideways was the hardware scenario's first failure (friction exceeded at a touchdown;
measured, 10 seeds x 100 strides: momentum 3/10 -> 7/10, TSLIP-VPPC 3/10 -> 8/10). On
level ground with exact sensing no run changes (the force is inside the cone wherever the
guard looks).
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.biped.equations import impact, solve
from runlab.biped.kernel import all_terms


@jit
def predicted_touchdown(feet, Jfeet, v, leg, window, ground=0.0, depth=np.inf,
                        lookback=np.inf):  # fmt: skip
    """Whether foot ``leg``, falling, reaches the ground (at height ``ground`` [m], the
    level the controller believes) within ``window`` [s] at its current vertical speed, or
    passed it no more than ``depth`` [m] plus ``lookback`` [s] of its fall ago (a contact
    the controller has not seen yet). A foot further below has found no ground where it
    was believed: the ground is lower, and the guard stays off."""
    y = feet[leg, 1] - ground
    vy = 0.0
    for k in range(v.shape[0]):
        vy += Jfeet[leg, 1, k] * v[k]
    if not (window > 0.0 and vy < 0.0 and y + vy * window <= 0.0):
        return False
    return y >= -(depth + lookback * -vy)


@jit
def landing_force(tau, q, v, leg, tab):
    """Vertical ground force on foot ``leg`` right after its impact at ``(q, v)`` under the
    torque ``tau`` [N]."""
    return landing_forces(tau, q, v, leg, tab)[1]


@jit
def landing_forces(tau, q, v, leg, tab):
    vp = impact(q, v, leg, tab)[0]
    M, h, _, _, _, _, _, Jf, dJf = all_terms(q, vp, tab)
    return solve(M, h, tau, leg, Jf, dJf)[1]


@jit
def landing_guard(tau, q, v, leg, tab, feet, Jfeet, window, f_min, ground=0.0, mu=0.0,
                  depth=np.inf, lookback=np.inf):  # fmt: skip
    """Shape the landing leg's torques in place so that the foot lands loaded with at least
    ``f_min`` [N] and, with ``mu > 0``, inside the friction cone ``|lambda_x| <= mu
    lambda_y`` (see the module), on the ground the controller believes at ``ground`` [m];
    returns whether ``tau`` changed."""
    if not predicted_touchdown(feet, Jfeet, v, leg, window, ground, depth, lookback):
        return False
    changed = False
    L = landing_forces(tau, q, v, leg, tab)
    lam = L[1]
    if lam < f_min:  # the smallest change that loads the foot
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
        changed = True
    if not mu > 0.0:
        return changed
    if changed:
        L = landing_forces(tau, q, v, leg, tab)
    ly = max(L[1], f_min)
    if abs(L[0]) <= mu * ly:
        return changed
    # Both torques of the leg set both force components: the force clipped to the cone.
    lx = min(max(L[0], -mu * ly), mu * ly)
    G = np.zeros((2, 2))
    trial = tau.copy()
    for i in range(2):
        j = 2 * leg + i
        trial[j] = tau[j] + 1.0
        Li = landing_forces(trial, q, v, leg, tab)
        G[0, i], G[1, i] = Li[0] - L[0], Li[1] - L[1]
        trial[j] = tau[j]
    det = G[0, 0] * G[1, 1] - G[0, 1] * G[1, 0]
    if not abs(det) > 1e-12:
        return changed
    ex, ey = lx - L[0], ly - L[1]
    tau[2 * leg] += (G[1, 1] * ex - G[0, 1] * ey) / det
    tau[2 * leg + 1] += (-G[1, 0] * ex + G[0, 0] * ey) / det
    return True

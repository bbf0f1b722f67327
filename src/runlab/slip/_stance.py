"""Compiled stance-phase integrator of the extended SLIP (Eqs. 1 and 4).

An adaptive Dormand-Prince 5(4) stepper, compiled with numba, integrates the stance
dynamics in foot-centred Cartesian coordinates ``s = [x, y, vx, vy]``:

    r'' = r F / (m |r|) + [0, -g],   F = -k (|r| - l0) - d (|r|' - |r|'_td)

(shifted damping, READING-NOTES item 1). Liftoff, the event ``F = 0`` after compression
began (Eq. 4), is located by an Illinois root search on the step length of a single
Dormand-Prince step from the last accepted state, so the event time carries the full
accuracy of the integrator rather than that of an interpolant.

The formulas themselves (leg force, stance acceleration, flights) are those of
:mod:`runlab.slip.model`; this module holds the integrator and the apex-to-apex map.
"""

from __future__ import annotations

import math

import numpy as np

from runlab._jit import jit
from runlab.hybrid import bracket_update, trial_point
from runlab.slip.model import (
    apex_to_touchdown,
    leg_kinematics,
    leg_length_force,
    liftoff_to_apex,
    stance_accel,
)

# Status codes returned by the compiled core; mapped to reasons in return_map.py.
OK = 0
COM_HITS_GROUND = 1
PULL = 2
TIMEOUT = 3
NONFINITE = 4
STEP_UNDERFLOW = 5
BUFFER_FULL = 6
STEP_LIMIT = 8  # (7 is NO_APEX, below)
# Integrator steps (accepted or not) after which a stance gives up: a normal stance takes a
# few hundred; a command that blows the state up would shrink the step without end.
MAX_STEPS = 100_000

# Dormand-Prince 5(4) tableau.
A21 = 1.0 / 5.0
A31, A32 = 3.0 / 40.0, 9.0 / 40.0
A41, A42, A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
A51, A52, A53, A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
A61, A62, A63, A64, A65 = (
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
)
B1, B3, B4, B5, B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
E1, E3, E4, E5, E6, E7 = (
    71.0 / 57600.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
)


@jit
def _force(s, k, l0, d, rdot_td):
    """Leg force F of Eq. (1) at the state ``s = [x, y, vx, vy]`` [N] (the liftoff event)."""
    return leg_length_force(s[0], s[1], s[2], s[3], k, l0, d, rdot_td)[1]


@jit
def rhs(s, m, k, l0, g, d, rdot_td):
    """Stance vector field ``ds/dt`` at ``s`` (foot at the origin), as a 4-tuple.

    A tuple rather than an output row: the callers store it into their stage array, so no
    array stays alive across the call (numba would reference-count it on every evaluation).
    """
    x, y, vx, vy = s[0], s[1], s[2], s[3]
    ax, ay = stance_accel(x, y, vx, vy, m, k, l0, g, d, rdot_td)
    return vx, vy, ax, ay


@jit
def _dp_step(s, h, K, tmp, ynew, m, k, l0, g, d, rdot_td, rtol, atol):
    """One Dormand-Prince step from ``s`` (with ``K[0] = f(s)``); returns the error norm."""
    for i in range(4):
        tmp[i] = s[i] + h * A21 * K[0, i]
    K[1, 0], K[1, 1], K[1, 2], K[1, 3] = rhs(tmp, m, k, l0, g, d, rdot_td)
    for i in range(4):
        tmp[i] = s[i] + h * (A31 * K[0, i] + A32 * K[1, i])
    K[2, 0], K[2, 1], K[2, 2], K[2, 3] = rhs(tmp, m, k, l0, g, d, rdot_td)
    for i in range(4):
        tmp[i] = s[i] + h * (A41 * K[0, i] + A42 * K[1, i] + A43 * K[2, i])
    K[3, 0], K[3, 1], K[3, 2], K[3, 3] = rhs(tmp, m, k, l0, g, d, rdot_td)
    for i in range(4):
        tmp[i] = s[i] + h * (A51 * K[0, i] + A52 * K[1, i] + A53 * K[2, i] + A54 * K[3, i])
    K[4, 0], K[4, 1], K[4, 2], K[4, 3] = rhs(tmp, m, k, l0, g, d, rdot_td)
    for i in range(4):
        tmp[i] = s[i] + h * (
            A61 * K[0, i] + A62 * K[1, i] + A63 * K[2, i] + A64 * K[3, i] + A65 * K[4, i]
        )
    K[5, 0], K[5, 1], K[5, 2], K[5, 3] = rhs(tmp, m, k, l0, g, d, rdot_td)
    for i in range(4):
        ynew[i] = s[i] + h * (
            B1 * K[0, i] + B3 * K[2, i] + B4 * K[3, i] + B5 * K[4, i] + B6 * K[5, i]
        )
    K[6, 0], K[6, 1], K[6, 2], K[6, 3] = rhs(ynew, m, k, l0, g, d, rdot_td)
    err = 0.0
    for i in range(4):
        e = h * (
            E1 * K[0, i]
            + E3 * K[2, i]
            + E4 * K[3, i]
            + E5 * K[4, i]
            + E6 * K[5, i]
            + E7 * K[6, i]
        )
        sc = atol + rtol * max(abs(s[i]), abs(ynew[i]))
        err += (e / sc) ** 2
    return math.sqrt(err / 4.0)


@jit
def integrate_stance(s0, m, k, l0, g, d, tmax, rtol, atol, hmax, buf, record, rdot_td):
    """Integrate one stance phase from touchdown (or a state within it) to liftoff.

    Parameters
    ----------
    s0 : ndarray, shape (4,)
        Touchdown state ``[x, y, vx, vy]`` relative to the foot [m, m/s], or a stance
        state when ``rdot_td`` is given.
    m, k, l0, g, d : float
        Mass [kg], stiffness [N/m], rest length [m], gravity [m/s^2], damping [N s/m].
    rdot_td : float
        The damping's shift of Eq. (1) [m/s]: NaN at a touchdown, where it is the leg
        length rate at ``s0``; else that of a stance resumed at ``s0``
        (:func:`runlab.slip.return_map.resume_stance`), whose leg must be pushing.
    tmax : float
        Bound on the stance duration [s].
    rtol, atol : float
        Error tolerances of the adaptive stepper.
    hmax : float
        Largest step [s].
    buf : ndarray, shape (n, 5)
        Output rows ``[t, x, y, vx, vy]`` of the accepted steps when ``record``.
    record : bool
        Whether to fill ``buf``.

    Returns
    -------
    status : int
        ``OK`` on liftoff, else a failure code.
    t : float
        Stance time at liftoff or at the failure [s].
    s : ndarray, shape (4,)
        State at liftoff or at the failure.
    n : int
        Number of rows written to ``buf``.
    nsteps : int
        Number of accepted steps.
    """
    s = s0.copy()
    resumed = not math.isnan(rdot_td)
    r0, rdot_s0 = leg_kinematics(s[0], s[1], s[2], s[3])
    if not resumed:
        rdot_td = rdot_s0
    K = np.empty((7, 4))
    tmp = np.empty(4)
    ynew = np.empty(4)
    K[0, 0], K[0, 1], K[0, 2], K[0, 3] = rhs(s, m, k, l0, g, d, rdot_td)
    t = 0.0
    n = 0
    nsteps = 0
    if record:
        buf[0, 0] = 0.0
        buf[0, 1:] = s
        n = 1
    if resumed:
        # A resumed stance's leg must be pushing.
        if not (_force(s, k, l0, d, rdot_td) > 0.0):
            return PULL, 0.0, s, n, nsteps
    else:
        # A leg that touches down must start pushing: dF/dt > 0 at F = 0.
        v2 = s[2] * s[2] + s[3] * s[3]
        rddot0 = (v2 - rdot_td * rdot_td) / r0 - g * s[1] / r0
        dF0 = -k * rdot_td - d * rddot0
        if not (dF0 > 0.0):
            return PULL, 0.0, s, n, nsteps
    h = min(hmax, 1e-3 * math.sqrt(m / k))
    hmin = 1e-14 * math.sqrt(m / k)
    f_prev = 0.0
    tries = 0
    while True:
        tries += 1
        if tries > MAX_STEPS:
            return STEP_LIMIT, t, s, n, nsteps
        if t >= tmax:
            return TIMEOUT, t, s, n, nsteps
        if h < hmin:
            return STEP_UNDERFLOW, t, s, n, nsteps
        err = _dp_step(s, h, K, tmp, ynew, m, k, l0, g, d, rdot_td, rtol, atol)
        if not math.isfinite(err):
            h *= 0.25
            continue
        if err > 1.0:
            h *= max(0.2, 0.9 * err ** -0.2)
            continue
        f_new = _force(ynew, k, l0, d, rdot_td)
        if not math.isfinite(f_new):
            return NONFINITE, t + h, ynew.copy(), n, nsteps
        if f_new <= 0.0:
            if nsteps == 0:
                # F(0) = 0 is the touchdown itself: shrink the first step until F > 0.
                h *= 0.1
                continue
            # Liftoff inside (t, t + h]: Illinois search on the step length.
            lo, hi = 0.0, h
            flo, fhi = f_prev, f_new
            side = 0
            for _ in range(100):
                hm = trial_point(lo, hi, flo, fhi)
                _dp_step(s, hm, K, tmp, ynew, m, k, l0, g, d, rdot_td, rtol, atol)
                fm = _force(ynew, k, l0, d, rdot_td)
                lo, hi, flo, fhi, side = bracket_update(lo, hi, flo, fhi, side, hm, fm)
                if hi - lo <= 1e-15 * (1.0 + t) or fm == 0.0:
                    break
            _dp_step(s, hi, K, tmp, ynew, m, k, l0, g, d, rdot_td, rtol, atol)
            t += hi
            nsteps += 1
            if record and n < buf.shape[0]:
                buf[n, 0] = t
                buf[n, 1:] = ynew
                n += 1
            return OK, t, ynew.copy(), n, nsteps
        # Accept the step.
        t += h
        nsteps += 1
        for i in range(4):
            s[i] = ynew[i]
            K[0, i] = K[6, i]
        f_prev = f_new
        if s[1] <= 0.0:
            return COM_HITS_GROUND, t, s, n, nsteps
        if record:
            if n >= buf.shape[0]:
                return BUFFER_FULL, t, s, n, nsteps
            buf[n, 0] = t
            buf[n, 1:] = s
            n += 1
        fac = 5.0 if err == 0.0 else min(5.0, max(0.2, 0.9 * err ** -0.2))
        h = min(hmax, h * fac)


NO_APEX = 7


@jit
def apex_map(m, k, l0, g, y0, v0, d, a, tmax, rtol, atol, hmax):
    """Apex-to-apex return map on raw floats (ballistic flights + compiled stance).

    The caller has checked ``0 < a < pi`` and ``l0 sin(a) <= y0``.

    Returns
    -------
    status : int
    y1, v1 : float
        Next apex height [m] and speed [m/s] (meaningful when ``status == OK``).
    t_td, t_st, t_up : float
        Descent, stance and ascent durations [s].
    """
    t_td, x_td, y_td, vx_td, vy_td = apex_to_touchdown(l0, g, y0, v0, a)
    s0 = np.empty(4)
    s0[0], s0[1], s0[2], s0[3] = x_td, y_td, vx_td, vy_td
    buf = np.empty((1, 5))
    status, t_st, s, _, _ = integrate_stance(s0, m, k, l0, g, d, tmax, rtol, atol, hmax, buf, False,
                                        math.nan)
    if status != OK:
        return status, math.nan, math.nan, t_td, t_st, math.nan
    if not (s[3] > 0.0):
        return NO_APEX, math.nan, math.nan, t_td, t_st, math.nan
    t_up, y1, v1 = liftoff_to_apex(s[1], s[2], s[3], g)
    return OK, y1, v1, t_td, t_st, t_up

"""BID in a user's own loop: a plain numpy point mass driven through the public API only.

The loop knows nothing of runlab's plant. It integrates the CoM itself (exact ballistic
flight, RK4 in stance), finds the touchdown where the CoM crosses the controller's guard
height, and talks to :class:`runlab.bid.BIDController` through the
:class:`runlab.hybrid.protocols.Controller` calls: ``start``, ``control`` at every tick with
the contact ``mode`` (-1 flight, else the stance leg) and ``notify`` at touchdown. In stance
it samples the commanded leg force at its RK4 nodes and reports the integrated stance time
(``advance``, which takes off at ``T_s``). ``tests/bid/test_examples.py`` runs it against
:func:`runlab.bid.simulate`.

Run ``python examples/bid_user_loop.py``.
"""

from __future__ import annotations

import math

import numpy as np

from runlab.bid import BIDController, BIDParams, simulate
from runlab.bid.steering import constant


def ballistic(s, h, m, g):
    """Exact flight step of the CoM state ``s`` (6,) over ``h`` [s] (no external force)."""
    a = np.array([0.0, 0.0, -g])
    return np.concatenate([s[:3] + h * (s[3:] + 0.5 * a * h), s[3:] + a * h])


def crossing(z, vz, g, z_td, h):
    """First ``tau`` in ``[0, h]`` at which the CoM descends through ``z_td``, or None."""
    if z <= z_td and vz < 0.0:
        return 0.0
    disc = vz * vz + 2.0 * g * (z - z_td)
    if disc < 0.0:
        return None
    roots = sorted([(vz - math.sqrt(disc)) / g, (vz + math.sqrt(disc)) / g])
    return next((r for r in roots if 0.0 <= r <= h and vz - g * r < 0.0), None)


def leg(f, s, foot):
    """A point-foot leg pushes along itself only (Eq. 29)."""
    u = (foot - s[:3]) / np.linalg.norm(foot - s[:3])
    return min(float(u @ f), 0.0) * u


def rk4(s, h, forces, foot, m, g):
    """One RK4 stance step; ``forces`` the commanded leg force at the start, middle, end."""
    def deriv(x, f):
        return np.concatenate([x[3:], leg(f, x, foot) / m - np.array([0.0, 0.0, g])])

    k1 = deriv(s, forces[0])
    k2 = deriv(s + 0.5 * h * k1, forces[1])
    k3 = deriv(s + 0.5 * h * k2, forces[1])
    k4 = deriv(s + h * k3, forces[2])
    return s + h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0


def user_loop(p: BIDParams, duration: float, dt: float, joystick, pos0, vel0) -> dict:
    """Run BID for ``duration`` [s] at the control period ``dt`` [s]; per tick: ``t``,
    ``state`` (6,), ``mode``; per touchdown: ``t_td`` and ``foot``."""
    ctrl = BIDController(p, joystick, dt=dt)
    s = np.array([*pos0, *vel0], dtype=float)
    ctrl.start(0.0, s[:3], s[3:])
    log = {"t": [], "state": [], "mode": [], "t_td": [], "foot": []}
    n = round(duration / dt)
    for k in range(n + 1):
        t = k * dt
        ctrl.control(t, s[:3], s[3:], ctrl.mode)
        log["t"].append(t)
        log["state"].append(s.copy())
        log["mode"].append(ctrl.mode)
        if k == n:
            break
        rem, tt = dt, t
        while rem > 1e-14:
            if ctrl.mode == -1:  # flight: ballistic until the guard
                tau = crossing(s[2], s[5], p.g, ctrl.touchdown_height(s), rem)
                h = rem if tau is None else tau
                s = ballistic(s, h, p.m, p.g)
                tt += h
                rem -= h
                if tau is None:
                    break
                ctrl.notify("touchdown", tt, s[:3], s[3:], ctrl.leg)
                log["t_td"].append(tt)
                log["foot"].append(ctrl.foot)
            else:  # stance: RK4 on the commanded force, at most to take-off
                ts = ctrl.stance_time
                h = min(rem, ctrl.stance_time_left)
                forces = [ctrl.leg_force(ts + c * h) for c in (0.0, 0.5, 1.0)]
                s = rk4(s, h, forces, ctrl.foot, p.m, p.g)
                tt += h
                rem -= h
                ctrl.advance(tt, h)
    return {k: np.array(v) for k, v in log.items()}


def main() -> None:
    p, joy = BIDParams(), constant(2.0)
    own = user_loop(p, 3.0, 1e-3, joy, (0.0, 0.0, 1.25), (0.0, 0.0, 0.0))
    ref = simulate(p, 3.0, 1e-3, joy, pos0=(0.0, 0.0, 1.25))
    err = np.abs(own["state"] - np.hstack([ref.pos, ref.vel])).max()
    print(f"{own['t_td'].size} touchdowns; largest state difference to runlab.bid.simulate: "
          f"{err:.3g}")


if __name__ == "__main__":
    main()

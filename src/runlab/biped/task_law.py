"""The per-tick law of the task-space controller, written once and compiled (Eqs. 12-14).

:class:`~runlab.biped.controller.SlipEmbeddingController` is two things: its decisions at
events (planning, foot placement, re-plans, the blends onto new references), taken in
Python, and this law, which turns the decisions and the measured state into torques at
every tick. The decisions reach the law as a *program*
(:class:`~runlab.biped.program.Program`): the scalars ``P`` (layout ``PROG``), the quintics
``Qc``/``Qt`` (slots ``SLOT``) and the plan's dense arrays
(:meth:`~runlab.biped.planners.StepStride.dense`), exported by
:meth:`SlipEmbeddingController.program`.

Every caller runs these functions: the controller's own :meth:`control` (any loop, a
user's included), and runlab's compiled loop (:mod:`runlab.biped.compiled_loop`), which
evaluates them between two decisions without returning to Python. :func:`python_twins`
gives the same functions uncompiled, for the Python reference path; the tests hold the two
bitwise equal.

The law, in order:

1. the references of the two tasks ``w = [r_COM - r_f1; r_COM - r_f2]`` (Eq. 14): in flight
   the ballistic COM over the primary foot's swing path and the lifted secondary foot; in
   stance the plan's COM over the stance foot and the mirrored secondary; each with the
   blend from the measured state at its last switch;
2. the task acceleration ``wdd_des = wdd_d + K_d (wd_d - wd) + K_p (w_d - w)``, shaped in
   stance to keep the foot loaded (``min_load``) and inside the friction cone
   (``command_friction``), and to pull the foot off at the end of the unloading
   (``release_load``);
3. Khatib's operational-space solve ``E1 S^T tau = wdd_des - b`` (Eqs. 12-13,
   :func:`~runlab.biped.osc.osc_affine`), or within the torque limits
   (:func:`~runlab.biped.priority.limited_solve`, the COM task first);
4. in flight, the landing guard (:func:`~runlab.biped.landing.landing_guard`).
"""

from __future__ import annotations

import math
import types

import numpy as np

from runlab._jit import jit
from runlab.biped.coordinates import NQ
from runlab.biped.equations import FLIGHT
from runlab.biped.landing import landing_guard
from runlab.biped.osc import osc_affine
from runlab.biped.planners import ballistic_xy
from runlab.biped.priority import limited_solve
from runlab.biped.program import PROG, REF_FLIGHT, REF_STANCE, SLOT, Program
from runlab.slip import _dense as slip_dense
from runlab.tslip import _dense as tslip_dense


@jit
def _q(Qc, Qt, slot, j, t):
    """Column ``j`` of quintic ``slot`` at ``t``: ``(p, v, a)``, the operations of
    :func:`runlab.biped.trajectories._eval` (held at the end values after ``t1``)."""
    c = Qc[slot]
    c0, c1, c2, c3, c4, c5 = c[0, j], c[1, j], c[2, j], c[3, j], c[4, j], c[5, j]
    t0, t1 = Qt[slot, 0], Qt[slot, 1]
    held = t >= t1
    s = t1 - t0 if held else max(t - t0, 0.0)
    p = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))))
    if held:
        return p, 0.0, 0.0
    v = c1 + s * (2 * c2 + s * (3 * c3 + s * (4 * c4 + s * 5 * c5)))
    a = 2 * c2 + s * (6 * c3 + s * (12 * c4 + s * 20 * c5))
    return p, v, a


@jit
def _ballistic(P, t):
    """The ballistic COM of the program's flight from its liftoff
    (:func:`runlab.biped.planners.ballistic_xy`), as six floats."""
    return ballistic_xy(P[PROG.lo_t], P[PROG.lo_c], P[PROG.lo_c + 1], P[PROG.lo_v],
                        P[PROG.lo_v + 1], P[PROG.g], t)  # fmt: skip


@jit
def _swing_x(P, Qc, Qt, t):
    """The swing path's horizontal offset from the ballistic COM (its segments, in order,
    as :class:`~runlab.biped.trajectories.SwingPath`)."""
    nseg = int(P[PROG.nseg])
    for i in range(nseg - 1):
        if t < Qt[SLOT.swing + i, 1]:
            return _q(Qc, Qt, SLOT.swing + i, 0, t)
    return _q(Qc, Qt, SLOT.swing + nseg - 1, 0, t)


@jit
def primary_foot(prog, t):
    """The primary (landing) foot's desired ``(x, y, vx, vy, ax, ay)`` in flight [m, m/s,
    m/s^2]: the swing path from the ballistic COM to the foot target in x, a quintic in y.

    After the planned touchdown time the foot holds its target in x, and its leg keeps the
    touchdown vector while extending at ``land_speed``, so it falls with the body onto
    lower ground.
    """
    P, Qc, Qt = prog.P, prog.Qc, prog.Qt
    cx, cy, cvx, cvy, cax, cay = _ballistic(P, t)
    py, vy, ay = _q(Qc, Qt, SLOT.foot_y, 0, t)
    t1 = Qt[SLOT.foot_y, 1]
    if t > t1:
        c1y = _ballistic(P, t1)[1]
        land = P[PROG.land_speed]
        py = cy - (c1y - py) - land * (t - t1)
        vy, ay = cvy - land, cay
    if t >= P[PROG.foot_x_t1]:
        return P[PROG.foot_x_target], py, 0.0, vy, 0.0, ay
    u, du, ddu = _swing_x(P, Qc, Qt, t)
    return cx + u, py, cvx + du, vy, cax + ddu, ay


@jit
def plan_com(prog, t):
    """The plan's COM ``(pos, vel, acc)`` at world time ``t`` (re-anchored at touchdown)."""
    P, sa, ta = prog.P, prog.slip, prog.tslip
    pt = t - P[PROG.plan_t0] - P[PROG.td_shift]
    pt = min(max(pt, 0.0), prog.t_apex)
    if prog.kind == 0:  # the floats of slip._dense.com_state_at
        x, y, vx, vy, ax, ay = slip_dense._state(pt, sa[0], sa[1], sa[2], sa[3], sa[4], sa[5],
                                                 sa[6])  # fmt: skip
        return x, y + P[PROG.ground], vx, vy, ax, ay
    out = np.empty(9)
    tslip_dense.state_at(pt, ta[0], ta[1], ta[2], ta[3], ta[4], ta[5], ta[6], out)
    return out[0], out[1] + P[PROG.ground], out[3], out[4], out[6], out[7]


@jit
def base_refs(prog, t):
    """The two task references before their blends: ``(ref, ref_v, ref_a)`` (4,) and the
    COM position of their base path (ballistic in flight, the plan in stance)."""
    P, Qc, Qt = prog.P, prog.Qc, prog.Qt
    r = np.empty(4)
    rv = np.empty(4)
    ra = np.empty(4)
    base = np.empty(2)
    if P[PROG.kind] == REF_FLIGHT:  # ballistic COM over the primary foot; lifted secondary
        cx, cy, cvx, cvy, cax, cay = _ballistic(P, t)
        fx, fy, fvx, fvy, fax, fay = primary_foot(prog, t)
        wx, wvx, wax = cx - fx, cvx - fvx, cax - fax
        h, hv, ha = _q(Qc, Qt, SLOT.lift, 0, t)
        r[0], r[1], r[2], r[3] = wx, cy - fy, -wx, cy - h
        rv[0], rv[1], rv[2], rv[3] = wvx, cvy - fvy, -wvx, cvy - hv
        ra[0], ra[1], ra[2], ra[3] = wax, cay - fay, -wax, cay - ha
    else:  # stance: the plan's COM over the stance foot, the secondary mirrored
        cx, cy, cvx, cvy, cax, cay = plan_com(prog, t)
        footx, footy = P[PROG.foot], P[PROG.foot + 1]
        r[0], r[1], r[2], r[3] = cx - footx, cy - footy, -(cx - footx), cy - P[PROG.clear]
        rv[0], rv[1], rv[2], rv[3] = cvx, cvy, -cvx, cvy
        ra[0], ra[1], ra[2], ra[3] = cax, cay, -cax, cay
    base[0], base[1] = cx, cy
    return r, rv, ra, base


@jit
def refs(prog, t):
    """The two task references with their blends (:func:`base_refs` plus the blends)."""
    r, rv, ra, base = base_refs(prog, t)
    for i in range(4):
        bp, bv, ba = _q(prog.Qc, prog.Qt, SLOT.blend + i // 2, i % 2, t)
        r[i] = r[i] + bp
        rv[i] = rv[i] + bv
        ra[i] = ra[i] + ba
    return r, rv, ra, base


@jit
def reference(prog, t, mode):
    """The COM position tracked at ``t`` [m]: the plan in stance, ballistic in flight."""
    out = np.empty(2)
    if mode != FLIGHT:
        out[0], out[1] = plan_com(prog, t)[0:2]
    else:
        out[0], out[1] = _ballistic(prog.P, t)[0:2]
    return out


@jit
def replan_due(prog, t, v, mode, Jcom):
    """Whether the robot has left its plan: the measured COM velocity (``Jcom @ v``, the
    COM Jacobian of the controller model's terms at the measured state) is further than
    ``P[PROG.watch]`` [m/s] from the one planned, in flight the ballistic velocity of the
    flight planned at its liftoff (or last re-plan), in a SLIP plan's stance, once the
    touchdown's blend is over, the COM reference's (the plan and its blend).

    In flight nothing but an external force changes the COM velocity, and in stance the
    COM task tracks its reference closely (``kp``, ``kd``), so this is the controller's
    sign of a push it was not told of
    (:meth:`~runlab.biped.controller.SlipEmbeddingController.decide` then re-plans).
    """
    P = prog.P
    if P[PROG.watch] <= 0.0:
        return False
    if mode != FLIGHT and (prog.kind != 0 or P[PROG.kind] != REF_STANCE
                           or t < prog.Qt[SLOT.blend, 1]):  # fmt: skip
        return False
    cvx, cvy = 0.0, 0.0
    for k in range(NQ):  # the same operations compiled and in the twin
        cvx += Jcom[0, k] * v[k]
        cvy += Jcom[1, k] * v[k]
    if mode == FLIGHT:
        b = _ballistic(P, t)
        return math.hypot(cvx - b[2], cvy - b[3]) > P[PROG.watch]
    pvx, pvy = plan_com(prog, t)[2:4]
    bvx = _q(prog.Qc, prog.Qt, SLOT.blend, 0, t)[1]
    bvy = _q(prog.Qc, prog.Qt, SLOT.blend, 1, t)[1]
    return math.hypot(cvx - pvx - bvx, cvy - pvy - bvy) > P[PROG.watch]


@jit
def torque(prog, t, q, v, mode, terms, tab):
    """The joint torques ``[tau_a1, tau_b1, tau_a2, tau_b2]`` [N m] at ``t`` in ``mode``,
    from the program ``prog`` (:class:`~runlab.biped.program.Program`), the measured state
    ``(q, v)`` and the controller model's terms there (``terms``:
    :func:`~runlab.biped.kernel.all_terms`' tuple; ``tab``: the model's
    :func:`~runlab.biped.kernel.tables`, for the landing guard). Also the references' base
    COM position at ``t``.

    Raises ``numpy.linalg.LinAlgError`` when the task matrix ``E1 S^T`` is singular.
    """
    P = prog.P
    M, h, com, _, Jcom, dJcom_v, feet, Jfeet, dJfeet_v = terms
    prim = int(P[PROG.primary])
    Jw = np.empty((4, NQ))
    dJw_v = np.empty(4)
    w = np.empty(4)
    for i in range(2):
        leg = prim if i == 0 else 1 - prim
        for j in range(2):
            for k in range(NQ):
                Jw[2 * i + j, k] = Jcom[j, k] - Jfeet[leg, j, k]
            dJw_v[2 * i + j] = dJcom_v[j] - dJfeet_v[leg, j]
            w[2 * i + j] = com[j] - feet[leg, j]
    wd = Jw @ v
    A, b = osc_affine(M, h, Jw, dJw_v, Jfeet, dJfeet_v, mode)
    ref, ref_v, ref_a, base = refs(prog, t)
    kd, kp = P[PROG.kd], P[PROG.kp]
    wdd = np.empty(4)
    for i in range(4):
        wdd[i] = ref_a[i] + kd * (ref_v[i] - wd[i]) + kp * (ref[i] - w[i])
    if mode != FLIGHT:
        # lambda = m (r_COM'' + g) with the stance foot fixed (w1 = r_COM - r_f1).
        g = P[PROG.g]
        if t - P[PROG.plan_t0] - P[PROG.td_shift] < P[PROG.load_end]:
            wdd[1] = max(wdd[1], -g * (1.0 - P[PROG.min_load]))
        elif P[PROG.release] > 0.0 and wdd[1] + g < g * P[PROG.release]:
            # the last of the unloading: pull the foot off rather than track a force
            # smaller than the model's error
            wdd[1] = -g * (1.0 + P[PROG.release])
        limit = P[PROG.friction] * max(wdd[1] + g, 0.0)
        wdd[0] = min(max(wdd[0], -limit), limit)
    if P[PROG.act] == 0.0:
        tau = np.linalg.solve(A, wdd - b)
    else:
        tau = limited_solve(A, wdd - b, v, P[PROG.act:PROG.act + 4])[0]
    if mode == FLIGHT and P[PROG.landing_window] > 0.0:
        landing_guard(tau, q, v, prim, tab, feet, Jfeet, P[PROG.landing_window],
                      P[PROG.landing_force], P[PROG.ground] + P[PROG.landing_margin],
                      P[PROG.friction], 2.0 * P[PROG.landing_margin],
                      P[PROG.landing_lookback])  # fmt: skip
    return tau, base


#: Stand-ins for the dense arrays of the plan kind not in use (numba types both arguments).
NO_SLIP = (np.zeros(3), np.zeros(2), np.zeros(4), np.zeros(2), np.zeros((2, 4)),
           np.zeros((2, 2)), np.zeros(7))  # fmt: skip
NO_TSLIP = (np.zeros(4), np.zeros(4), np.zeros(6), np.zeros(2), np.zeros((2, 6)),
            np.zeros((2, 3)), (0.0,) * 10)  # fmt: skip

def program(P: np.ndarray, Qc: np.ndarray, Qt: np.ndarray, dense: tuple) -> Program:
    """The :class:`~runlab.biped.program.Program` of the arrays and the plan's dense arrays
    ``dense = (kind, args, t_apex)`` (:meth:`~runlab.biped.planners.StepStride.dense`)."""
    kind, args, t_apex = dense
    if kind == 0:
        return Program(P, Qc, Qt, kind, args, NO_TSLIP, t_apex)
    return Program(P, Qc, Qt, kind, NO_SLIP, args, t_apex)


_NAMES = ("_q", "_ballistic", "_swing_x", "primary_foot", "plan_com", "base_refs", "refs",
          "reference", "replan_due", "torque")  # fmt: skip


def python_twins() -> types.SimpleNamespace:
    """The law's functions as plain Python (the reference path), from their compiled
    functions' own code: each calls the others' twins; the model primitives they call
    (the plan's dense evaluation, the solves, the landing guard's impact) stay compiled."""
    env = dict(globals())
    for name in _NAMES:
        py = globals()[name].py_func
        env[name] = types.FunctionType(py.__code__, env, name, py.__defaults__)
    return types.SimpleNamespace(**{name: env[name] for name in _NAMES})

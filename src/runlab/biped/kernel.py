"""Compiled closed-form dynamics of the planar biped, for the simulator's hot loop.

:class:`~runlab.biped.model.PlanarBiped` (Pinocchio) is the reference model. This module
writes the same rigid-body system out by hand and compiles it with numba, because a 1 kHz
closed loop spends most of its time in the Python calls around Pinocchio, not in the
algorithms (see ``benchmarks/bench_biped.py``). The tests check every quantity against
Pinocchio to rounding, and the simulator can use either (``SimOptions.dynamics``).

Each of the 9 bodies has its COM at ``p_b = hip + sum_j c_bj e(phi_j)`` with the five
absolute angles ``phi = [th + pi/2, th + a1, th + b1, th + a2, th + b2] = D q + phi_0``
(``D`` constant, ``e(t) = [cos t, sin t]``). Hence

- ``J_b = [I_2, 0] + sum_j c_bj e'(phi_j) D_j`` and ``Jdot_b v = -sum_j c_bj phidot_j^2 e(phi_j)``;
- each body turns with one of the angles, so its angular Jacobian is a constant row of ``D``;
- ``M = sum_b m_b J_b^T J_b + I_b D_b^T D_b`` and, since ``Jdot_w = 0`` and planar bodies
  have no gyroscopic term, ``C v + G = sum_b m_b J_b^T (Jdot_b v + [0, g])`` (Eq. 6).
"""

from __future__ import annotations

import math

import numpy as np

from runlab._jit import jit, jit_inline
from runlab.biped.params import BipedParams

NQ = 7


def tables(params: BipedParams) -> tuple:
    """Body tables ``(mass, inertia, C, ang, Cfoot, D, g)`` of the closed form."""
    p = params
    d, db = p.link_length, p.trunk_com_offset
    mass = np.array([p.trunk_mass] + [p.link_mass] * 8)
    inertia = np.array([p.trunk_inertia] + [p.link_inertia] * 8)
    C = np.zeros((9, 5))
    ang = np.zeros(9, dtype=np.int64)
    C[0, 0] = db
    row = 1
    for leg in range(2):
        ja, jb = 1 + 2 * leg, 2 + 2 * leg
        # upper A, lower on knee A (parallel to B), upper B, lower on knee B (parallel to A)
        for ca, cb, turn in ((d / 2, 0.0, ja), (d, d / 2, jb), (0.0, d / 2, jb), (d / 2, d, ja)):
            C[row, ja], C[row, jb], ang[row] = ca, cb, turn
            row += 1
    Cfoot = np.zeros((2, 5))
    Cfoot[0, 1] = Cfoot[0, 2] = Cfoot[1, 3] = Cfoot[1, 4] = d
    D = np.zeros((5, NQ))
    D[0, 2] = 1.0
    for j, col in ((1, 3), (2, 4), (3, 5), (4, 6)):
        D[j, 2] = 1.0
        D[j, col] = 1.0
    return mass, inertia, C, ang, Cfoot, D, float(p.gravity)


@jit
def _dmul(D, x):
    """``D @ x`` for the absolute-angle map ``D`` without a BLAS call.

    Each row of ``D`` has one or two unit entries, so every product is exact and each
    entry is at most one rounded addition: any summation order (BLAS's included) gives the
    same bits, and a loop saves the call's overhead in this hot path.
    """
    out = np.zeros(D.shape[0])
    for j in range(D.shape[0]):
        for k in range(D.shape[1]):
            if D[j, k] != 0.0:
                out[j] += D[j, k] * x[k]
    return out


@jit
def _angles(q, v, D):
    phi = _dmul(D, q)
    phi[0] += 0.5 * math.pi
    return np.cos(phi), np.sin(phi), _dmul(D, v)


@jit
def _point(c, cs, sn, dphi, D, q, J, a):
    """Position of ``hip + sum_j c_j e(phi_j)``; writes its Jacobian (2, 7) and ``Jdot v``."""
    px, py = q[0], q[1]
    for k in range(NQ):
        J[0, k] = 0.0
        J[1, k] = 0.0
    J[0, 0] = 1.0
    J[1, 1] = 1.0
    a[0] = 0.0
    a[1] = 0.0
    for j in range(5):
        cj = c[j]
        if cj == 0.0:
            continue
        px += cj * cs[j]
        py += cj * sn[j]
        for k in range(2, NQ):
            if D[j, k] != 0.0:
                J[0, k] -= cj * sn[j] * D[j, k]
                J[1, k] += cj * cs[j] * D[j, k]
        w2 = dphi[j] * dphi[j]
        a[0] -= cj * w2 * cs[j]
        a[1] -= cj * w2 * sn[j]
    return px, py


@jit_inline
def _body_sums(q, tab, cs, sn, dphi, full, com, Jcom, dJcom):
    """``M`` (symmetric) and ``h`` summed over the bodies, and the total mass; with ``full``
    also the mass-weighted sums of the COM, its Jacobian and ``Jdot v`` (into ``com``,
    ``Jcom``, ``dJcom``), which do not enter ``M`` and ``h``."""
    mass, inertia, C, ang, _, D, g = tab
    M = np.zeros((NQ, NQ))
    h = np.zeros(NQ)
    J = np.empty((2, NQ))
    a = np.empty(2)
    mt = 0.0
    for b in range(mass.size):
        px, py = _point(C[b], cs, sn, dphi, D, q, J, a)
        m, I_b = mass[b], inertia[b]
        Dw = D[ang[b]]
        for i in range(NQ):
            for k in range(i, NQ):
                M[i, k] += m * (J[0, i] * J[0, k] + J[1, i] * J[1, k]) + I_b * Dw[i] * Dw[k]
            h[i] += m * (J[0, i] * a[0] + J[1, i] * (a[1] + g))
            if full:
                Jcom[0, i] += m * J[0, i]
                Jcom[1, i] += m * J[1, i]
        if full:
            com[0] += m * px
            com[1] += m * py
            dJcom[0] += m * a[0]
            dJcom[1] += m * a[1]
        mt += m
    for i in range(NQ):
        for k in range(i + 1, NQ):
            M[k, i] = M[i, k]
    return M, h, mt


@jit_inline
def _feet_terms(cs, sn, dphi, D, q, Cfoot):
    feet = np.zeros((2, 2))
    Jf = np.zeros((2, 2, NQ))
    dJf = np.zeros((2, 2))
    for leg in range(2):
        px, py = _point(Cfoot[leg], cs, sn, dphi, D, q, Jf[leg], dJf[leg])
        feet[leg, 0], feet[leg, 1] = px, py
    return feet, Jf, dJf


@jit
def all_terms(q, v, tab):
    """``M, h, com, vcom, Jcom, dJcom_v, feet (2, 2), Jfeet (2, 2, 7), dJfeet_v (2, 2)``."""
    D, Cfoot = tab[5], tab[4]
    cs, sn, dphi = _angles(q, v, D)
    com = np.zeros(2)
    Jcom = np.zeros((2, NQ))
    dJcom = np.zeros(2)
    M, h, mt = _body_sums(q, tab, cs, sn, dphi, True, com, Jcom, dJcom)
    com /= mt
    Jcom /= mt
    dJcom /= mt
    vcom = np.zeros(2)
    for i in range(NQ):
        vcom[0] += Jcom[0, i] * v[i]
        vcom[1] += Jcom[1, i] * v[i]
    feet, Jf, dJf = _feet_terms(cs, sn, dphi, D, q, Cfoot)
    return M, h, com, vcom, Jcom, dJcom, feet, Jf, dJf


@jit
def dynamics_terms(q, v, tab, with_feet):
    """``M, h, Jfeet, dJfeet_v``: what an acceleration needs, the same numbers as
    :func:`all_terms` without the COM terms (and, in flight, without the feet: zeros)."""
    D, Cfoot = tab[5], tab[4]
    cs, sn, dphi = _angles(q, v, D)
    none2, none27 = np.empty(0), np.empty((0, 0))
    M, h, _ = _body_sums(q, tab, cs, sn, dphi, False, none2, none27, none2)
    if with_feet:
        _, Jf, dJf = _feet_terms(cs, sn, dphi, D, q, Cfoot)
    else:
        Jf, dJf = np.zeros((2, 2, NQ)), np.zeros((2, 2))
    return M, h, Jf, dJf


@jit
def feet(q, tab):
    """Positions of both feet [m], shape (2, 2)."""
    Cfoot, D = tab[4], tab[5]
    phi = _dmul(D, q)
    phi[0] += 0.5 * math.pi
    cs, sn = np.cos(phi), np.sin(phi)
    out = np.empty((2, 2))
    for leg in range(2):
        out[leg, 0], out[leg, 1] = q[0], q[1]
        for j in range(5):
            out[leg, 0] += Cfoot[leg, j] * cs[j]
            out[leg, 1] += Cfoot[leg, j] * sn[j]
    return out


@jit
def com_velocity(q, v, tab):
    """Whole-body COM velocity [m/s], shape (2,), without the rest of :func:`all_terms`."""
    mass, C, D = tab[0], tab[2], tab[5]
    phi = _dmul(D, q)
    phi[0] += 0.5 * math.pi
    dphi = _dmul(D, v)
    out = np.zeros(2)
    mt = 0.0
    for b in range(mass.size):
        vx, vy = v[0], v[1]
        for j in range(5):
            vx -= C[b, j] * math.sin(phi[j]) * dphi[j]
            vy += C[b, j] * math.cos(phi[j]) * dphi[j]
        out[0] += mass[b] * vx
        out[1] += mass[b] * vy
        mt += mass[b]
    return out / mt




@jit
def com(q, v, tab):
    """Whole-body COM position [m], shape (2,): the same sums as :func:`all_terms`."""
    mass, C, D = tab[0], tab[2], tab[5]
    cs, sn, dphi = _angles(q, v, D)
    J = np.empty((2, NQ))
    a = np.empty(2)
    out = np.zeros(2)
    mt = 0.0
    for b in range(mass.size):
        px, py = _point(C[b], cs, sn, dphi, D, q, J, a)
        out[0] += mass[b] * px
        out[1] += mass[b] * py
        mt += mass[b]
    out /= mt
    return out

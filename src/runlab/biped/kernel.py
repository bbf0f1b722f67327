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
from numba import njit

from runlab.biped.params import BipedParams
from runlab.hybrid import bracket_update, trial_point

NQ = 7
_jit = njit(cache=True, nogil=True)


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


@_jit
def _angles(q, v, D):
    phi = D @ q
    phi[0] += 0.5 * math.pi
    return np.cos(phi), np.sin(phi), D @ v


@_jit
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


@_jit
def all_terms(q, v, tab):
    """``M, h, com, vcom, Jcom, dJcom_v, feet (2, 2), Jfeet (2, 2, 7), dJfeet_v (2, 2)``."""
    mass, inertia, C, ang, Cfoot, D, g = tab
    cs, sn, dphi = _angles(q, v, D)
    M = np.zeros((NQ, NQ))
    h = np.zeros(NQ)
    com = np.zeros(2)
    Jcom = np.zeros((2, NQ))
    dJcom = np.zeros(2)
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
            Jcom[0, i] += m * J[0, i]
            Jcom[1, i] += m * J[1, i]
        com[0] += m * px
        com[1] += m * py
        dJcom[0] += m * a[0]
        dJcom[1] += m * a[1]
        mt += m
    for i in range(NQ):
        for k in range(i + 1, NQ):
            M[k, i] = M[i, k]
    com /= mt
    Jcom /= mt
    dJcom /= mt
    vcom = np.zeros(2)
    for i in range(NQ):
        vcom[0] += Jcom[0, i] * v[i]
        vcom[1] += Jcom[1, i] * v[i]
    feet = np.zeros((2, 2))
    Jf = np.zeros((2, 2, NQ))
    dJf = np.zeros((2, 2))
    for leg in range(2):
        px, py = _point(Cfoot[leg], cs, sn, dphi, D, q, Jf[leg], dJf[leg])
        feet[leg, 0], feet[leg, 1] = px, py
    return M, h, com, vcom, Jcom, dJcom, feet, Jf, dJf


@_jit
def _cholesky(M):
    """Lower Cholesky factor of a symmetric positive definite matrix."""
    n = M.shape[0]
    L = np.zeros((n, n))
    for j in range(n):
        s = M[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        L[j, j] = math.sqrt(s)
        for i in range(j + 1, n):
            s = M[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / L[j, j]
    return L


@_jit
def _cho_solve(L, b):
    n = L.shape[0]
    y = np.empty(n)
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]
    return x


@_jit
def feet(q, tab):
    """Positions of both feet [m], shape (2, 2)."""
    Cfoot, D = tab[4], tab[5]
    phi = D @ q
    phi[0] += 0.5 * math.pi
    cs, sn = np.cos(phi), np.sin(phi)
    out = np.empty((2, 2))
    for leg in range(2):
        out[leg, 0], out[leg, 1] = q[0], q[1]
        for j in range(5):
            out[leg, 0] += Cfoot[leg, j] * cs[j]
            out[leg, 1] += Cfoot[leg, j] * sn[j]
    return out


@_jit
def com_velocity(q, v, tab):
    """Whole-body COM velocity [m/s], shape (2,), without the rest of :func:`all_terms`."""
    mass, C, D = tab[0], tab[2], tab[5]
    phi = D @ q
    phi[0] += 0.5 * math.pi
    dphi = D @ v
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


@_jit
def _constrained(L, J, qf, dJv):
    """``(qddot, lambda)`` of ``[M, -J^T; J, 0] [qdd; lam] = [M qf; -dJv]`` via the Schur
    complement ``J M^-1 J^T`` (Eq. 8), with ``L`` the Cholesky factor of ``M``."""
    X0 = _cho_solve(L, J[0].copy())
    X1 = _cho_solve(L, J[1].copy())
    s00 = J[0] @ X0
    s01 = J[0] @ X1
    s11 = J[1] @ X1
    r0 = -dJv[0] - J[0] @ qf
    r1 = -dJv[1] - J[1] @ qf
    det = s00 * s11 - s01 * s01
    lam = np.empty(2)
    lam[0] = (s11 * r0 - s01 * r1) / det
    lam[1] = (s00 * r1 - s01 * r0) / det
    return qf + X0 * lam[0] + X1 * lam[1], lam


@_jit
def accel(q, v, tau, mode, tab):
    """``(qddot, lambda, vcom)``: flight (``mode < 0``, Eq. 9) or stance on foot ``mode``
    (Eqs. 7-8, ``lambda`` the ground force on the foot [N])."""
    M, h, _, vcom, _, _, _, Jf, dJf = all_terms(q, v, tab)
    rhs = -h
    rhs[3:] += tau
    L = _cholesky(M)
    qf = _cho_solve(L, rhs)
    if mode < 0:
        return qf, np.zeros(2), vcom
    qdd, lam = _constrained(L, Jf[mode], qf, dJf[mode])
    return qdd, lam, vcom


@_jit
def rk4(q, v, dt, tau, mode, tab):
    """One classical Runge-Kutta 4 step under a held torque."""
    a1 = accel(q, v, tau, mode, tab)[0]
    q2, v2 = q + 0.5 * dt * v, v + 0.5 * dt * a1
    a2 = accel(q2, v2, tau, mode, tab)[0]
    q3, v3 = q + 0.5 * dt * v2, v + 0.5 * dt * a2
    a3 = accel(q3, v3, tau, mode, tab)[0]
    q4, v4 = q + dt * v3, v + dt * a3
    a4 = accel(q4, v4, tau, mode, tab)[0]
    return (q + dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4),
            v + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4))  # fmt: skip


@_jit
def events(q, v, tau, mode, tab):
    """Event values; each fires going from > 0 to <= 0.

    Flight: ``[foot0_y, foot1_y, vcom_y]`` (touchdowns, apex). Stance on leg ``m``:
    ``[lambda_y, swing_foot_y, 1]`` (liftoff, swing strike, unused).
    """
    f = feet(q, tab)
    out = np.empty(3)
    if mode < 0:
        out[0], out[1], out[2] = f[0, 1], f[1, 1], com_velocity(q, v, tab)[1]
        return out
    _, lam, _ = accel(q, v, tau, mode, tab)
    out[0], out[1], out[2] = lam[1], f[1 - mode, 1], 1.0
    return out


@_jit
def locate(q, v, dt, tau, mode, tab, k, g0, g1):
    """Illinois search for the step length at which event ``k`` crosses zero (to 1e-10 s)."""
    lo, hi, flo, fhi, side = 0.0, dt, g0, g1, 0
    for _ in range(60):
        hm = trial_point(lo, hi, flo, fhi)
        qm, vm = rk4(q, v, hm, tau, mode, tab)
        fm = events(qm, vm, tau, mode, tab)[k]
        lo, hi, flo, fhi, side = bracket_update(lo, hi, flo, fhi, side, hm, fm)
        if hi - lo < 1e-10:
            break
    return hi


@_jit
def impact(q, v, leg, tab):
    """Plastic impact of foot ``leg`` (Eq. 10): ``(v+, impulse)``, from
    ``[M, -J^T; J, 0] [v+; Lambda] = [M v-; 0]``."""
    M, _, _, _, _, _, _, Jf, _ = all_terms(q, v, tab)
    L = _cholesky(M)
    return _constrained(L, Jf[leg], v.copy(), np.zeros(2))


@_jit
def osc_affine(M, h, Jw, dJw_v, Jf, dJf, stance):
    """Task acceleration affine in the torque, ``wdd = A tau + b`` (Eqs. 8, 12-13).

    In stance the foot's constraint force is eliminated with the dynamically consistent
    null-space projector ``N = I - M^-1 J^T (J M^-1 J^T)^-1 J``.
    """
    Minv = np.linalg.inv(M)
    MiS = Minv[:, 3:].copy()  # M^-1 S^T
    if stance < 0:
        return Jw @ MiS, -(Jw @ (Minv @ h)) + dJw_v
    J = Jf[stance]
    MJt = Minv @ J.T
    Lam = np.linalg.inv(J @ MJt)
    N = np.eye(NQ) - MJt @ Lam @ J
    return Jw @ (N @ MiS), Jw @ (-(N @ (Minv @ h)) - MJt @ (Lam @ dJf[stance])) + dJw_v


class CompiledDynamics:
    """The biped's dynamics in compiled closed form, with the interface the loop needs.

    Parameters
    ----------
    params
        The same parameters as the Pinocchio model.
    """

    def __init__(self, params: BipedParams) -> None:
        self.params = params
        self.tab = tables(params)

    def terms(self, q: np.ndarray, v: np.ndarray) -> dict[str, np.ndarray]:
        """Same keys and values as :meth:`PlanarBiped.terms` (not validated: hot path)."""
        M, h, com, vcom, Jcom, dJcom, feet, Jf, dJf = all_terms(q, v, self.tab)
        return {"M": M, "h": h, "com": com, "vcom": vcom, "Jcom": Jcom, "dJcom_v": dJcom,
                "feet": feet, "Jfeet": Jf, "dJfeet_v": dJf}  # fmt: skip

    def dynamics_terms(self, q: np.ndarray, v: np.ndarray, stance_leg: int | None):
        """``(M, h, J, Jdot v)`` as :meth:`PlanarBiped.dynamics_terms`."""
        M, h, _, _, _, _, _, Jf, dJf = all_terms(q, v, self.tab)
        if stance_leg is None:
            return M, h, None, None
        return M, h, Jf[stance_leg], dJf[stance_leg]

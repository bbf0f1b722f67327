"""Independent, hand-written reference model of the planar biped (no Pinocchio).

Everything here follows the spec of issue 3, section 1, written out from scratch:

- ``q = [x, y, th, a1, b1, a2, b2]``; the hip is at ``p = (x, y)``; ``e(t) = [cos t, sin t]``.
- Trunk: mass ``m_b``, inertia ``I_b`` about its COM at ``p + d_b [-sin th, cos th]``,
  angular velocity ``th'``.
- Leg i, with ``al = th + a_i`` and ``be = th + b_i`` (links of length ``d_l``):

  ========================  =====================================  ==========
  link                      COM (midpoint)                          omega
  ========================  =====================================  ==========
  upper A                   ``p + d/2 e(al)``                       ``al'``
  lower on knee A (par. B)  ``p + d e(al) + d/2 e(be)``             ``be'``
  upper B                   ``p + d/2 e(be)``                       ``be'``
  lower on knee B (par. A)  ``p + d e(be) + d/2 e(al)``             ``al'``
  ========================  =====================================  ==========

  and ``foot_i = p + d (e(al) + e(be))``.

The COM Jacobians are written analytically. All functions accept complex ``q`` so that
derivatives of ``M`` and of the potential energy are taken by the complex step
(``f'(x) = Im f(x + i h) / h``), which is exact to rounding; this gives ``C(q, v) v`` from
the Christoffel identity ``C v = Mdot v - 1/2 d/dq (v^T M v)`` without truncation error.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab.biped import BipedParams

NQ = 7
IX, IY, ITH = 0, 1, 2
LEGS = ((3, 4), (5, 6))  # (a_i, b_i) indices, from the spec's ordering of q
CSTEP = 1e-30


def e(t):
    """Unit vector at angle ``t`` from +x (counter-clockwise)."""
    return np.array([np.cos(t), np.sin(t)])


def de(t):
    """``d e(t) / dt``."""
    return np.array([-np.sin(t), np.cos(t)])


def unit(i: int) -> np.ndarray:
    u = np.zeros(NQ)
    u[i] = 1.0
    return u


def cross2(r, f):
    """z component of the planar cross product ``r x f``."""
    return r[0] * f[1] - r[1] * f[0]


@dataclass
class Body:
    """One rigid body: mass, inertia about its COM, COM position and Jacobians.

    ``jac`` (2, 7) maps ``v`` to the COM velocity, ``w`` (7,) maps ``v`` to the angular
    velocity, and ``dj_v(v)`` is ``Jdot v`` of the COM (its acceleration when ``qdd = 0``).
    """

    mass: float
    inertia: float
    com: np.ndarray
    jac: np.ndarray
    w: np.ndarray
    terms: tuple  # ((coef, angle, angle_row), ...): com = p + sum coef e(angle)

    def dj_v(self, v: np.ndarray) -> np.ndarray:
        acc = np.zeros(2, dtype=np.result_type(self.com, v))
        for c, ang, row in self.terms:
            acc = acc - c * (row @ v) ** 2 * e(ang)
        return acc


def bodies(p: BipedParams, q) -> list[Body]:
    """The nine bodies (trunk, then the four links of leg 1, then those of leg 2)."""
    q = np.asarray(q)
    x, y, th = q[IX], q[IY], q[ITH]
    hip = np.array([x, y])
    dl, db = p.link_length, p.trunk_com_offset
    base = np.zeros((2, NQ), dtype=q.dtype)
    base[0, IX] = 1.0
    base[1, IY] = 1.0

    def make(mass, inertia, terms, w):
        com = hip.astype(q.dtype)
        jac = base.copy()
        for c, ang, row in terms:
            com = com + c * e(ang)
            jac = jac + c * np.outer(de(ang), row)
        return Body(mass, inertia, com, jac, w, tuple(terms))

    w_th = unit(ITH)
    # Trunk COM: p + d_b [-sin th, cos th] = p + d_b e(th + pi/2).
    out = [make(p.trunk_mass, p.trunk_inertia, [(db, th + np.pi / 2, w_th)], w_th)]
    for ia, ib in LEGS:
        al, be = th + q[ia], th + q[ib]
        wa, wb = w_th + unit(ia), w_th + unit(ib)
        ml, il = p.link_mass, p.link_inertia
        out.append(make(ml, il, [(dl / 2, al, wa)], wa))  # upper A
        out.append(make(ml, il, [(dl, al, wa), (dl / 2, be, wb)], wb))  # lower on knee A
        out.append(make(ml, il, [(dl / 2, be, wb)], wb))  # upper B
        out.append(make(ml, il, [(dl, be, wb), (dl / 2, al, wa)], wa))  # lower on knee B
    return out


def total_mass(p: BipedParams) -> float:
    return sum(b.mass for b in bodies(p, np.zeros(NQ)))


def mass_matrix(p: BipedParams, q) -> np.ndarray:
    """``sum_b m J_c^T J_c + I J_w^T J_w`` (no conjugation, so complex q works)."""
    q = np.asarray(q)
    M = np.zeros((NQ, NQ), dtype=q.dtype)
    for b in bodies(p, q):
        M = M + b.mass * b.jac.T @ b.jac + b.inertia * np.outer(b.w, b.w)
    return M


def potential(p: BipedParams, q):
    return sum(p.gravity * b.mass * b.com[1] for b in bodies(p, q))


def kinetic(p: BipedParams, q, v) -> float:
    return float(sum(
        0.5 * b.mass * (b.jac @ v) @ (b.jac @ v) + 0.5 * b.inertia * (b.w @ v) ** 2
        for b in bodies(p, q)
    ))  # fmt: skip


def dmass_dq(p: BipedParams, q) -> np.ndarray:
    """``dM/dq_k`` for k = 0..6, shape (7, 7, 7), by the complex step."""
    q = np.asarray(q, dtype=float)
    return np.array([mass_matrix(p, q + 1j * CSTEP * unit(k)).imag / CSTEP for k in range(NQ)])


def gravity_vector(p: BipedParams, q) -> np.ndarray:
    """``G(q) = dV/dq`` by the complex step."""
    q = np.asarray(q, dtype=float)
    return np.array([potential(p, q + 1j * CSTEP * unit(k)).imag / CSTEP for k in range(NQ)])


def coriolis_v(p: BipedParams, q, v) -> np.ndarray:
    """``C(q, v) v = Mdot v - 1/2 d/dq (v^T M v)`` (Christoffel symbols of the first kind)."""
    dM = dmass_dq(p, q)
    Mdot = np.einsum("kij,k->ij", dM, v)
    grad = np.einsum("i,kij,j->k", v, dM, v)
    return Mdot @ v - 0.5 * grad


def bias(p: BipedParams, q, v) -> np.ndarray:
    return coriolis_v(p, q, v) + gravity_vector(p, q)


def com(p: BipedParams, q) -> np.ndarray:
    bs = bodies(p, q)
    return sum(b.mass * b.com for b in bs) / sum(b.mass for b in bs)


def com_jacobian(p: BipedParams, q) -> np.ndarray:
    bs = bodies(p, q)
    return sum(b.mass * b.jac for b in bs) / sum(b.mass for b in bs)


def com_dj_v(p: BipedParams, q, v) -> np.ndarray:
    bs = bodies(p, q)
    return sum(b.mass * b.dj_v(v) for b in bs) / sum(b.mass for b in bs)


def foot(p: BipedParams, q, leg: int) -> np.ndarray:
    q = np.asarray(q)
    ia, ib = LEGS[leg]
    th = q[ITH]
    return np.array([q[IX], q[IY]]) + p.link_length * (e(th + q[ia]) + e(th + q[ib]))


def foot_jacobian(p: BipedParams, q, leg: int) -> np.ndarray:
    q = np.asarray(q)
    ia, ib = LEGS[leg]
    th = q[ITH]
    J = np.zeros((2, NQ))
    J[0, IX] = J[1, IY] = 1.0
    J += p.link_length * np.outer(de(th + q[ia]), unit(ITH) + unit(ia))
    J += p.link_length * np.outer(de(th + q[ib]), unit(ITH) + unit(ib))
    return J


def foot_dj_v(p: BipedParams, q, v, leg: int) -> np.ndarray:
    ia, ib = LEGS[leg]
    th = q[ITH]
    wa, wb = v[ITH] + v[ia], v[ITH] + v[ib]
    return -p.link_length * (wa**2 * e(th + q[ia]) + wb**2 * e(th + q[ib]))


def angular_momentum_about(p: BipedParams, q, v, point) -> float:
    """``sum_b I w + m (r_c - point) x v_c`` (z, counter-clockwise)."""
    point = np.asarray(point, dtype=float)
    return float(sum(
        b.inertia * (b.w @ v) + b.mass * cross2(b.com - point, b.jac @ v)
        for b in bodies(p, q)
    ))  # fmt: skip


def linear_momentum(p: BipedParams, q, v) -> np.ndarray:
    return sum(b.mass * (b.jac @ v) for b in bodies(p, q))

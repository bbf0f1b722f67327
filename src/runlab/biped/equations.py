"""The biped's equations of motion on the model terms: what a model-based controller uses.

The accelerations in flight and in stance on a pinned point foot (Eqs. 6-9,
:func:`solve`), the plastic impact (Eq. 10, :func:`impact`), the response to an impulse
on the hip (:func:`push`) and the Pinocchio backend's model terms (:func:`pin_all_terms`).
They are compiled and model side: the controller's landing guard
(:mod:`runlab.biped.landing`) and its task-space model read them without importing the
plant that integrates them (:mod:`runlab.biped.dynamics`, which runs the same functions).

The constrained solve uses the Cholesky factor of ``M`` and the Schur complement
``J M^-1 J^T``: ``[M, -J^T; J, 0] [qdd; lam] = [S^T tau - h; -Jdot v]`` (Eq. 8).
"""

from __future__ import annotations

import math

import numpy as np

from runlab._jit import jit
from runlab.biped.kernel import all_terms
from runlab.biped.model import PlanarBiped

FLIGHT = -1
"""Contact mode of flight; modes 0 and 1 are stance on that leg."""


@jit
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


@jit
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


@jit
def constrained(L, J, qf, dJv):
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


@jit
def solve(M, h, tau, mode, Jf, dJf):
    """``(qddot, lambda)`` from the terms: flight (``mode < 0``, Eq. 9) or stance on foot
    ``mode`` (Eqs. 6-8, ``lambda`` the ground force on the foot [N])."""
    rhs = -h
    rhs[3:] += tau
    L = _cholesky(M)
    qf = _cho_solve(L, rhs)
    if mode < 0:
        return qf, np.zeros(2)
    return constrained(L, Jf[mode], qf, dJf[mode])


@jit
def impact(q, v, leg, tab):
    """Plastic impact of foot ``leg`` (Eq. 10): ``(v+, impulse)``, from
    ``[M, -J^T; J, 0] [v+; Lambda] = [M v-; 0]``: the foot stops."""
    M, _, _, _, _, _, _, Jf, _ = all_terms(q, v, tab)
    L = _cholesky(M)
    return constrained(L, Jf[leg], v.copy(), np.zeros(2))


@jit
def push(q, v, impulse, mode, tab):
    """Velocity after a horizontal impulse ``impulse`` [N s] on the hip (the trunk's joint
    point): ``M dv = e_x impulse``, with the stance foot held (its constraint's impulse
    solved with it) in stance."""
    M = all_terms(q, v, tab)[0]
    L = _cholesky(M)
    f = np.zeros(v.shape[0])
    f[0] = impulse
    qf = v + _cho_solve(L, f)
    if mode < 0:
        return qf
    Jf = all_terms(q, v, tab)[7]
    return constrained(L, Jf[mode], qf, np.zeros(2))[0]


def pin_all_terms(q: np.ndarray, v: np.ndarray, robot: PlanarBiped) -> tuple:
    """:func:`~runlab.biped.kernel.all_terms`' tuple from Pinocchio
    (:meth:`PlanarBiped.terms`): the Pinocchio backend's model terms."""
    return tuple(robot.terms(q, v))

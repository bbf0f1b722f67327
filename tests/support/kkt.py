"""Reference contact dynamics: the dense KKT systems of stance (Eqs. 7-8), flight (Eq. 9) and
impact (Eq. 10), solved with numpy, to check runlab's compiled Schur-complement solves."""

from __future__ import annotations

import numpy as np

from runlab.biped.model import NQ, S


def flight_acceleration(M: np.ndarray, h: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """``qddot`` of Eq. (6) with ``lambda = 0`` (Eq. 9)."""
    return np.linalg.solve(M, S.T @ tau - h)


def stance_acceleration(
    M: np.ndarray, h: np.ndarray, J: np.ndarray, dJv: np.ndarray, tau: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``(qddot, lambda)`` with the stance foot pinned (Eqs. 6-8).

    Solves ``[M, -J^T; J, 0] [qddot; lambda] = [S^T tau - h; -Jdot v]``, which is Eq. (8)
    for ``lambda`` (the ground force on the foot [N]) and Eq. (6) for ``qddot``.
    """
    K = np.zeros((NQ + 2, NQ + 2))
    K[:NQ, :NQ] = M
    K[:NQ, NQ:] = -J.T
    K[NQ:, :NQ] = J
    rhs = np.concatenate([S.T @ tau - h, -dJv])
    sol = np.linalg.solve(K, rhs)
    return sol[:NQ], sol[NQ:]


def impact_map(M: np.ndarray, J: np.ndarray, v_minus: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Plastic impact of a point foot (Eq. 10): ``v+ = P(q) v-`` and the impulse [N s].

    Solves ``[M, -J^T; J, 0] [v+; Lambda] = [M v-; 0]``: the foot stops, and the
    impulse ``Lambda`` acts at the foot.
    """
    K = np.zeros((NQ + 2, NQ + 2))
    K[:NQ, :NQ] = M
    K[:NQ, NQ:] = -J.T
    K[NQ:, :NQ] = J
    sol = np.linalg.solve(K, np.concatenate([M @ v_minus, np.zeros(2)]))
    return sol[:NQ], sol[NQ:]

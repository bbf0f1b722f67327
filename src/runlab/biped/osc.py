"""Operational-space control of the biped's tasks (Khatib; Secer & Cinar, Eqs. 12-13)."""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.biped.model import NQ


@jit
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

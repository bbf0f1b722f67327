"""Momentum-based foot placement for the trunk (Secer & Cinar, Sec. IV-B, Eq. 16, Appendix).

Apex-to-apex trunk dynamics form a linear time-varying system (Eq. 16):

    Theta_{k+1} = A_k Theta_k + B_k dx_u + d_k,   Theta = [th, thdot]

with (READING-NOTES item 6, derived for runlab's counter-clockwise pitch)

    A_k = [[1, T_k], [0, 1]],   B_k = (1 / I_b) [D_k + (T_k - t_lo) I_k, I_k]^T,

``I_k = int G_y dt`` and ``D_k = int int G_y`` over stance, where ``G_y = m (yddot + g)`` is the
vertical ground force on the robot, ``T_k`` the stride time and ``t_lo`` the liftoff time
from the apex. Shifting the foot by ``dx_u`` (+x) makes the moment ``dx_u G_y`` about the
COM (counter-clockwise for dx_u > 0). The paper writes the same moment as ``dx_u R_y`` with
``R_y = -G_y`` (the force on the ground) for a pitch measured the other way; the product
``B_k dx_u`` is the same physical effect. A PID on the apex samples,
``dx_u = -K_i z_k - K_p th_k - K_d thdot_k`` with ``z_{k+1} = z_k - th_k``, places the
eigenvalues of the 3x3 closed loop ``A_cl = [[A_k - B_k K_pd, -B_k K_i], [-1, 0, 1]]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab.errors import InvalidParameter
from runlab.slip.return_map import SlipStep


@dataclass(frozen=True)
class StrideModel:
    """``A_k``, ``B_k`` of Eq. (16) for one planned SLIP stride."""

    A: np.ndarray
    B: np.ndarray
    impulse: float  # I_k [N s]
    double_integral: float  # D_k [N s^2]


def stride_model(step: SlipStep, trunk_inertia: float) -> StrideModel:
    """Eq. (16) matrices from the SLIP stride planned at apex k.

    ``I_k`` and ``D_k`` follow in closed form from the stance events, since
    ``G_y = m (yddot + g)``: ``I = m (vy_lo - vy_td) + m g T_st`` and
    ``D = m (y_lo - y_td - vy_td T_st) + m g T_st^2 / 2``.
    """
    m, g = step.params.mass, step.params.gravity
    td, lo = step.touchdown_state, step.liftoff_state
    ts = step.stance_duration
    impulse = m * (lo[3] - td[3]) + m * g * ts
    dbl = m * (lo[1] - td[1] - td[3] * ts) + 0.5 * m * g * ts**2
    T, t_lo = step.t_apex, step.t_liftoff
    A = np.array([[1.0, T], [0.0, 1.0]])
    B = np.array([dbl + (T - t_lo) * impulse, impulse]) / trunk_inertia
    return StrideModel(A=A, B=B, impulse=impulse, double_integral=dbl)


def closed_loop_matrix(model: StrideModel, gains: np.ndarray) -> np.ndarray:
    """``A_cl`` for gains ``[K_p, K_d, K_i]`` (state ``[th, thdot, z]``)."""
    A_aug, B_aug = _augmented(model)
    return A_aug - np.outer(B_aug, gains)


def _augmented(model: StrideModel) -> tuple[np.ndarray, np.ndarray]:
    A_aug = np.zeros((3, 3))
    A_aug[:2, :2] = model.A
    A_aug[2] = [-1.0, 0.0, 1.0]
    return A_aug, np.array([model.B[0], model.B[1], 0.0])


def place_gains(model: StrideModel, eigenvalues: tuple[float, float, float]) -> np.ndarray:
    """PID gains ``[K_p, K_d, K_i]`` placing the eigenvalues of ``A_cl`` (Ackermann's formula).

    Parameters
    ----------
    model
        ``A_k``, ``B_k`` of the stride.
    eigenvalues
        Desired closed-loop eigenvalues (real, inside the unit circle for stability).
    """
    lam = np.asarray(eigenvalues, dtype=float)
    if lam.shape != (3,) or not np.all(np.isfinite(lam)):
        raise InvalidParameter("eigenvalues", eigenvalues, "three finite real numbers")
    A, b = _augmented(model)
    C = np.column_stack([b, A @ b, A @ A @ b])
    if abs(np.linalg.det(C)) < 1e-14 * max(1.0, np.abs(C).max()) ** 3:
        raise InvalidParameter("stride", "uncontrollable (B_k ~ 0)", "a stride with stance")
    coeffs = np.poly(lam)  # characteristic polynomial, leading 1
    phi = A @ A @ A + coeffs[1] * A @ A + coeffs[2] * A + coeffs[3] * np.eye(3)
    return np.linalg.solve(C.T, np.array([0.0, 0.0, 1.0])) @ phi


class TrunkPID:
    """The discrete PID of Sec. IV-B with its integral state.

    Parameters
    ----------
    eigenvalues
        Desired closed-loop eigenvalues of ``A_cl``.
    trunk_inertia
        ``I_b`` [kg m^2].
    limit
        Saturation of ``|dx_u|`` [m].
    """

    def __init__(self, eigenvalues: tuple[float, float, float], trunk_inertia: float,
                 limit: float) -> None:  # fmt: skip
        self.eigenvalues = tuple(float(e) for e in eigenvalues)
        if any(abs(e) >= 1.0 for e in self.eigenvalues):
            raise InvalidParameter("eigenvalues", eigenvalues, "inside the unit circle")
        self.trunk_inertia = trunk_inertia
        self.limit = limit
        self.z = 0.0
        self.last_gains = np.zeros(3)

    def offset(self, step: SlipStep, pitch: float, pitch_rate: float) -> float:
        """``dx_u`` for apex k [m]; then advances ``z_{k+1} = z_k - th_k``."""
        model = stride_model(step, self.trunk_inertia)
        K = place_gains(model, self.eigenvalues)
        self.last_gains = K
        dx = -(K[0] * pitch + K[1] * pitch_rate + K[2] * self.z)
        self.z -= pitch
        return float(np.clip(dx, -self.limit, self.limit))

"""The contact-aided velocity in stance: the measured velocity with the stance foot fixed.

A robot's leg odometry takes the stance foot as pinned; the velocity it reports is the
measured one projected onto that constraint, ``v - M^-1 J^T (J M^-1 J^T)^-1 J v``
(``M`` the mass matrix, ``J`` the stance foot's Jacobian): the velocity after the plastic
impact map of that foot (Eq. 10, :func:`~runlab.biped.equations.impact`). On a soft contact
(MuJoCo's) the impact takes milliseconds, in which the landing foot still moves; a
task-space controller fed the raw velocity reacts to that motion and the robot falls
within a stride (:mod:`runlab.biped.mujoco_plant`).
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit
from runlab.biped import kernel
from runlab.biped.equations import impact
from runlab.biped.model import PlanarBiped


@jit
def stance_velocity(q, v, mode, tab):
    """The contact-aided velocity: ``v`` in flight (``mode < 0``), else ``v`` projected onto
    stance foot ``mode``'s constraint (the plastic impact map, Eq. 10) on the tables
    ``tab`` (:func:`runlab.biped.kernel.tables`). What a controller acts on whenever its
    velocity is measured rather than the state's own: a sample a tick old at a touchdown
    is the landing foot's pre-impact motion, which the stance law would fight."""
    if mode < 0:
        return v
    return impact(q, v, mode, tab)[0]


class ContactAidedVelocity:
    """The contact-aided velocity of one robot (its closed-form model, compiled).

    Parameters
    ----------
    robot
        The model whose mass matrix and foot Jacobians project the velocity.
    enabled
        False: pass the velocity through unchanged (the raw measurement).
    """

    def __init__(self, robot: PlanarBiped, enabled: bool = True) -> None:
        self.enabled = enabled
        self._tab = kernel.tables(robot.params)

    def velocity(self, q: np.ndarray, v: np.ndarray, mode: int) -> np.ndarray:
        """The velocity (7,) [m/s, rad/s] given to the controller at state ``(q, v)`` in
        ``mode``: ``v`` itself in flight (or when not :attr:`enabled`), else projected onto
        the stance foot ``mode``'s constraint."""
        if not self.enabled:
            return v
        return stance_velocity(q, v, mode, self._tab)

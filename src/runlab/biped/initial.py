"""Initial states of the biped: the apex posture that a run starts from.

Model side only (the model and the template's apex), so that a controller can read the
nominal posture (:func:`runlab.biped.tslip_vppc.nominal_hip_offset`) without importing the
closed loop.
"""

from __future__ import annotations

import math

import numpy as np

from runlab.biped.model import A1, A2, B1, B2, PlanarBiped
from runlab.errors import InvalidParameter
from runlab.parameters import real
from runlab.slip.params import ApexState


def initial_state(robot: PlanarBiped, apex: ApexState,
                  leg_length: float = 0.5) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """An apex state: trunk upright, COM at the apex, both legs straight down.

    Parameters
    ----------
    robot
        The model.
    apex
        COM height [m] and forward speed [m/s].
    leg_length
        Hip-to-foot length of both legs [m].

    Returns
    -------
    q, v : ndarray, shape (7,)
    """
    if not isinstance(robot, PlanarBiped):
        raise TypeError(f"robot must be a PlanarBiped, got {type(robot).__name__}")
    if not isinstance(apex, ApexState):
        raise TypeError(f"apex must be an ApexState, got {type(apex).__name__}")
    dl = robot.params.link_length
    leg_length = real("leg_length", leg_length)
    if not (0.0 < leg_length < 2 * dl):
        raise InvalidParameter("leg_length", leg_length, f"in (0, {2 * dl:g}) [m]")
    q = np.zeros(7)
    q[1] = 1.0
    phi = math.acos(leg_length / (2 * dl))
    q[A1], q[B1] = -math.pi / 2 + phi, -math.pi / 2 - phi
    q[A2], q[B2] = q[A1], q[B1]
    # Place the COM at the apex height.
    com = robot.com(q)
    q[1] += apex.height - com[1]
    q[0] -= com[0]
    v = np.zeros(7)
    v[0] = apex.speed
    for leg in (0, 1):
        if robot.foot_position(q, leg)[1] <= 0.01:
            raise InvalidParameter(
                "apex.height", apex.height, "high enough that the feet clear the ground at the apex"
            )
    return q, v

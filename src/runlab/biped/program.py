"""Layout of the program that the task-space controller exports for its law
(:meth:`runlab.biped.controller.SlipEmbeddingController.program`,
:mod:`runlab.biped.task_law`, :mod:`runlab.biped.compiled_loop`).

The program is the controller's decisions as arrays: the scalars ``P`` (:data:`PROG`), the
quintics' coefficients ``Qc`` (slots, 6, 2) and their intervals ``Qt`` (slots, 2)
(:data:`SLOT`), and the plan's dense arrays.
"""

from typing import NamedTuple

import numpy as np

from runlab.layout import layout

#: Which references are installed (``P[PROG.kind]``).
REF_FLIGHT = 0
REF_STANCE = 1

#: The scalar program ``P``.
PROG = layout(
    "Program",
    kind=1,  # REF_FLIGHT or REF_STANCE
    primary=1,  # the primary leg
    g=1,  # [m/s^2]
    kp=1,
    kd=1,  # the task gains
    min_load=1,
    friction=1,  # the stance shaping (ControllerParams.min_load, command_friction)
    release=1,  # the unloading's end (ControllerParams.release_load)
    clear=1,  # [m] the secondary foot's height in stance
    lo_t=1,  # [s] the ballistic flight's start (liftoff)
    lo_c=2,  # [m] its COM
    lo_v=2,  # [m/s] its COM velocity
    nseg=1,  # segments of the swing path
    foot_x_t1=1,  # [s] the swing path's end
    foot_x_target=1,  # [m] the foot target
    foot=2,  # [m] the stance foot
    plan_t0=1,  # [s] the plan's start (its apex)
    td_shift=1,  # [s] the plan's time shift at touchdown
    load_end=1,  # [s] plan time of mid-stance
    apex_pending=1,  # the apex update is still to come
    landing_window=1,  # [s]
    landing_force=1,  # [N]
    landing_margin=1,  # [m]
    landing_lookback=1,  # [s]
    act=4,  # the controller's actuator model, ActuatorParams.as_array()
    land_speed=1,  # [m/s]
    ground=1,  # [m] the ground level the controller believes (plans are relative to it)
    watch=1,  # [m/s] the push re-plan's trigger in this phase (replan_due; 0: off)
)

#: The quintic slots of ``Qc`` / ``Qt``.
SLOT = layout("QuinticSlots", swing=3, foot_y=1, lift=1, blend=2)


class Program(NamedTuple):
    """The program as the law reads it (:func:`runlab.biped.task_law.program` makes one).

    ``slip`` holds the SLIP plan's dense arrays when ``kind`` is 0, ``tslip`` the
    TSLIP-VPPC plan's when it is 1; the other one is a stand-in of the same types (numba
    types both).
    """

    P: np.ndarray  # (PROG.size,)
    Qc: np.ndarray  # (SLOT.size, 6, 2) quintic coefficients
    Qt: np.ndarray  # (SLOT.size, 2) their intervals [s]
    kind: int  # the plan's dense kind (0 SLIP, 1 TSLIP-VPPC)
    slip: tuple
    tslip: tuple
    t_apex: float  # [s] the plan's apex time

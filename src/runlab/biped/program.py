"""Layout of the reference program that the task-space controller exports for the compiled
loop (:meth:`runlab.biped.controller.SlipEmbeddingController.program`,
:mod:`runlab.biped.compiled_loop`).
"""

#: Which references are installed (``P[P_KIND]``).
REF_FLIGHT = 0
REF_STANCE = 1

# Layout of the scalar program P (SlipEmbeddingController.program).
P_KIND = 0  # REF_FLIGHT or REF_STANCE
P_PRIMARY = 1
P_G = 2
P_KP = 3
P_KD = 4
P_MIN_LOAD = 5
P_FRICTION = 6
P_CLEAR = 7
P_LO_T = 8
P_LO_C = 9  # 2
P_LO_V = 11  # 2
P_NSEG = 13
P_FOOT_X_T1 = 14
P_FOOT_X_TARGET = 15
P_FOOT = 16  # 2
P_PLAN_T0 = 18
P_TD_SHIFT = 19
P_LOAD_END = 20
P_APEX_PENDING = 21
P_LANDING_WINDOW = 22
P_LANDING_FORCE = 23  # [N]
P_ACT = 24  # 4: the controller's actuator model, ActuatorParams.as_array()
P_LAND_SPEED = 28
P_GROUND = 29  # [m] the ground level the controller believes (plans are relative to it)
P_SIZE = 30
# Quintic slots of Qc / Qt.
Q_SWING = 0  # 3
Q_FOOT_Y = 3
Q_LIFT = 4
Q_BLEND = 5  # 2

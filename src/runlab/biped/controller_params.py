"""Gains and contact shaping of the task-space controller (:mod:`runlab.biped.controller`).

Both controllers of Secer & Cinar's comparison (the momentum-based foot placement and
TSLIP-VPPC) run the same embedding with these parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

from runlab.parameters import bool_param, param, tuple_param, validate


@dataclass(frozen=True)
class ControllerParams:
    """Gains and shaping of the task-space controller and the trunk PID.

    Attributes
    ----------
    kp, kd : float
        Task-space PD gains [1/s^2], [1/s] (natural frequency ``sqrt(kp)``).
    clearance : float
        Swing-foot ground clearance [m].
    lift_time : float
        Time to lift a foot to ``clearance`` after liftoff [s].
    blend_time : float
        Duration of the reference blends at switches [s].
    land_speed : float
        Downward foot speed at touchdown [m/s].
    min_load : float
        Smallest normal force commanded in the loading half of stance, as a fraction of
        the body weight [-]. The SLIP's leg force is zero at touchdown, so an exact tracker
        would command a zero normal force there and the unilateral contact could open on
        any tracking error; the bound on the commanded COM acceleration,
        ``ydd >= -g (1 - min_load)``, keeps the foot loaded. It is released at
        mid-stance, so the robot lifts off with the SLIP. 0.2: on ground higher than
        believed a foot lands before the plan, with the template's force still near zero,
        and at 2% it rebounded off MuJoCo's soft contact (the hardware scenario in MuJoCo,
        10 seeds: 0/10 at 0.02, every run ending in ``no_apex`` within 31 strides; 5/10 at
        0.2).
    release_load : float
        End of the unloading, as a fraction of the body weight [-]. Past mid-stance, once the
        commanded normal force ``m (y'' + g)`` falls below ``release_load m g``, the stance
        leg pulls its foot off (``y'' = -g (1 + release_load)``) instead of tracking a force
        smaller than the model's error. With a +-20% error in the masses, a foot tracking the
        template's last few newtons pushed sideways as hard as down (friction ratio 1.02 at
        7 N, 0.2 m clearance, 10 seeds x 50 strides: 7/10 at 0, 10/10 at 0.05). 0: off.
    command_friction : float
        The stance COM acceleration command is clipped so that the ground force it implies,
        ``lambda = m (r_COM'' + g)`` with the stance foot fixed, stays inside a friction cone
        of this coefficient [-]. The SLIP's own force lies well inside (``cot`` of the
        touchdown angle, 0.45 at 4 m/s); what the clip removes are tracking corrections
        right after touchdown, when the normal force is still small. Keep it below the
        simulated ``mu``; ``inf`` turns the clip off.
    swing_reach : float
        Largest horizontal offset of the swing foot from the COM in flight [m]. Where one
        quintic to the touchdown target would swing the foot further ahead (above about
        2.5 m/s), the path brakes, hovers and retracts instead
        (:class:`~runlab.biped.trajectories.SwingPath`); otherwise the leg, and the
        mirrored secondary, would reach full extension.
    settle_height : float
        The swing foot reaches its touchdown target in x this high above the believed
        ground [m], and descends vertically from there: a foot still moving forward as it
        meets an unforeseen step up strikes the step's riser. Set it above the largest such
        step plus the foot's tracking lag (about 2 cm of descent at the default gains) and
        well below ``clearance``. Where ending there would swing the mirrored lifted foot
        backward or straighten the landing leg, the x motion ends as early as avoids both
        (:class:`~runlab.biped.controller.SlipEmbeddingController`'s swing path). Measured,
        hardware scenario at 7 cm and 0.2 m clearance, 30 seeds: 12/30 -> 25/30 on
        runlab's plant, 19/30 -> 22/30 in MuJoCo. 0 (default): the x motion ends at the
        planned touchdown, and the foot lands moving forward (0.8 m/s at 2 m/s and 0.2 m
        clearance).
    lift_accel : float
        Upward foot acceleration commanded at liftoff [m/s^2]. A foot that leaves the
        ground at rest with zero commanded acceleration can fall straight back under the
        tracking feedback; a positive start makes the unilateral liftoff consistent.
    trunk_control : bool
        Apply the momentum-based foot placement (Sec. IV-B).
    eigenvalues : tuple of float
        Desired eigenvalues of the 3x3 apex-to-apex closed loop, each in (-1, 1).
    dx_limit : float
        Saturation of the foot-placement offset [m].
    landing_window : float
        Look-ahead of the landing guard [s] (:mod:`runlab.biped.landing`): at a flight tick
        whose window contains the landing foot's predicted touchdown, the landing leg's
        torques are raised so that the torque held across the impact loads the foot. Keep
        it at the control period (default 1 ms, the default 1 kHz); 0 turns it off.
    landing_load : float
        Ground force the held torque must give right after the impact, as a fraction of
        the body weight [-].
    landing_lookback : float
        Below the believed ground the guard acts only on a foot that passed it at most
        ``landing_lookback`` [s] of its fall ago (plus twice ``landing_margin``): a contact
        inside the last tick, or one a tick of delay hides. A foot further down has found
        lower ground, and loading it there pushed the leg into the void (a step down in
        MuJoCo: the foot accelerated downward at 57 m/s^2 and landed at 2.5 m/s). Default
        two control periods.
    landing_margin : float
        The landing guard's look-ahead also covers a foot this high above the ground the
        controller believes [m]: the uncertainty of an estimated foot height (a controller
        acting on a state estimate; :func:`runlab.biped.sensors.controller_params` sets it
        from the sensor model). 0 (default): the state is known exactly.
    replan : bool
        Re-plan the stance at a touchdown far from the plan's (ground the controller was
        not told of): a SLIP stance from the measured touchdown state, with the leg's
        length then as its rest length and the stride's damping
        (:meth:`SlipEmbeddingController.notify`). Off: the stance joins the old plan at
        the plan time of the nearest COM position. Measured (2 m/s, 10 seeds): it takes
        the momentum controller from 0/10 to 10/10 over +-5 cm steps.
    replan_height : float
        The re-plan's trigger: the landing foot's height differs from the ground the
        controller believed by more than this [m]. Model errors do not move the ground, and
        re-planning on a touchdown that is merely early or late (up to 23 mm and 14 ms with
        10-20% model errors) felled the robot there.
    replan_speed : float
        The re-plan's other trigger: the measured COM velocity's distance from the plan's at
        touchdown grew by more than this since the last touchdown [m/s] (a push, which the
        controller is not told of, moved the robot off its plan; issue 23). A model error
        keeps the distance about the same at every stride (0.19 m/s at +-20%), and
        re-planning on it felled the robot, so the trigger is the change. In flight the
        trigger is the measured COM velocity's distance from the ballistic one planned
        (a push; nothing else changes it in flight), which re-plans the flight there
        (:func:`runlab.biped.task_law.replan_due`).
    replan_stance_speed : float
        The stance re-plan's trigger: after the touchdown's blend, the measured COM
        velocity is further than this from its reference [m/s]; the rest of the stance is
        then re-planned from the measured state, once a stance
        (:meth:`runlab.biped.planners.MomentumFootPlacement.resume`). A 40 N s push moves
        the COM 0.6 m/s; the task feedback keeps a +-20% model error's and 3x the sensor
        model's noise's below 0.15 m/s there, but a start from a state off the gait's
        (the robot put down near, not at, the gait's apex) passes 0.15 m/s, below 0.2.
    """

    kp: float = param(2500.0, unit="1/s^2", lo=0.0)
    kd: float = param(100.0, unit="1/s", lo=0.0)
    clearance: float = param(0.08, unit="m", lo=0.0, hi=0.5)
    lift_time: float = param(0.06, unit="s", lo=0.0, hi=1.0, lo_open=True)
    blend_time: float = param(0.04, unit="s", lo=0.0, hi=1.0, lo_open=True)
    land_speed: float = param(0.3, unit="m/s", lo=0.0, hi=5.0)
    min_load: float = param(0.2, unit="-", lo=0.0, hi=0.5)
    release_load: float = param(0.05, unit="-", lo=0.0, hi=0.5)
    command_friction: float = param(0.8, unit="-", lo=0.0, lo_open=True)
    swing_reach: float = param(0.45, unit="m", lo=0.0, hi=2.0, lo_open=True)
    settle_height: float = param(0.0, unit="m", lo=0.0, hi=0.5)
    lift_accel: float = param(10.0, unit="m/s^2", lo=0.0, hi=200.0)
    trunk_control: bool = bool_param(True, source="Sec. IV-B")
    eigenvalues: tuple[float, float, float] = tuple_param(
        (0.4, 0.45, 0.5), unit="-", length=3, lo=-1.0, hi=1.0, lo_open=True, hi_open=True,
        doc="a stable apex-to-apex loop"
    )
    dx_limit: float = param(0.15, unit="m", lo=0.0, hi=0.5)
    landing_window: float = param(1e-3, unit="s", lo=0.0, hi=0.05)
    landing_load: float = param(0.1, unit="-", lo=0.0, hi=2.0)
    landing_margin: float = param(0.0, unit="m", lo=0.0, hi=0.05)
    landing_lookback: float = param(2e-3, unit="s", lo=0.0, hi=1.0)
    replan: bool = bool_param(True)
    replan_height: float = param(0.005, unit="m", lo=0.0, hi=1.0)
    replan_speed: float = param(0.15, unit="m/s", lo=0.0, hi=100.0)
    replan_stance_speed: float = param(0.3, unit="m/s", lo=0.0, hi=100.0)

    def __post_init__(self) -> None:
        validate(self)

"""Options of the biped's simulation: the dynamics backend and :class:`SimOptions`.

Kept apart from the simulator so that a configuration (or ``runlab --help``) can name them
without importing the compiled dynamics or Pinocchio.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import StrEnum

import numpy as np

from runlab.biped.actuators import NO_LIMITS, ActuatorParams
from runlab.biped.mjcf import MujocoParams
from runlab.biped.sensors import NO_SENSORS, SensorModel
from runlab.errors import InvalidParameter
from runlab.parameters import bool_param, choice_param, int_param, param, validate
from runlab.units import rad


class Backend(StrEnum):
    """Where the model terms come from."""

    COMPILED = "compiled"
    """The closed form of :mod:`runlab.biped.kernel`, compiled (default, fast)."""
    PINOCCHIO = "pinocchio"
    """:class:`~runlab.biped.model.PlanarBiped` (Pinocchio), the reference."""

    @classmethod
    def parse(cls, value: str | Backend, name: str = "dynamics") -> Backend:
        """The backend named ``value``, else :class:`InvalidParameter` naming ``name``."""
        try:
            return cls(value)
        except ValueError:
            raise InvalidParameter(name, value, "'compiled' or 'pinocchio'") from None


BACKENDS = tuple(b.value for b in Backend)
#: The most step edges a ground profile has (:attr:`SimOptions.ground_profile`).
GROUND_EDGES = 64

#: The physics engines of the plant.
PLANTS = ("runlab", "mujoco")

#: The two paths of the loop (:mod:`runlab.biped.compiled_loop`): compiled, or its Python twin.
ENGINES = ("compiled", "python")


@dataclass(frozen=True)
class SimOptions:
    """Options of the hybrid simulation.

    Attributes
    ----------
    dt : float
        Control period (zero-order hold) [s]; default 1 kHz.
    substeps : int
        RK4 steps per control period.
    friction : float
        Friction coefficient ``mu``; ``|lambda_x| / lambda_y > mu`` is a failure [-].
    max_pitch : float
        ``|th|`` beyond this is a failure [rad] (45 deg).
    min_hip_height : float
        Hip below this height is a failure [m].
    leg_margin : float
        ``a - b`` within this of 0 (extended) or pi (folded) is a failure [rad].
    dynamics : str
        ``"compiled"`` (default): the closed form of :mod:`runlab.biped.kernel`;
        ``"pinocchio"``: the Pinocchio model, about 10 times slower, the same to rounding
        (:class:`~runlab.biped.dynamics.Backend`).
    update_on_event : bool
        Recompute the torque at a touchdown or liftoff inside a tick (``control ==
        "ideal"``, a zero-latency foot switch) instead of holding the previous mode's torque
        to the end of the tick (``"strict"``, the default: a zero-order hold as on a
        robot, contacts seen at the next tick). A flight torque held into stance unloads
        the foot right after the impact unless the controller's landing guard is on
        (``ControllerParams.landing_window``, default on): without it the Fig. 5 transient
        fails at stride 29 (``no_apex``, a bounce at 4 m/s).
    actuators : ActuatorParams
        Torque and torque-speed limits of the hip motors
        (:mod:`runlab.biped.actuators`); default off (ideal torque sources).
    ground_step_x, ground_step_height : float
        The plant's ground: height 0 before ``x = ground_step_x`` and
        ``ground_step_height`` from it on [m] (an unforeseen step: the controller is not
        told). Default: flat (a step of height 0).
    ground_profile : tuple of (float, float)
        A ground of many steps instead: ``(x_k, h_k)`` pairs, the ground ``h_k`` high from
        ``x_k`` up to the next edge [m] (0 before the first), the edges strictly increasing,
        at most :data:`GROUND_EDGES`, ``|h_k| <= 0.3``. Not with
        ``ground_step_height``. Default: none.
    sensor_delay : int
        The controller sees the state measured this many ticks earlier [ticks] (contact,
        the mode, it sees at once, as from a foot switch; :mod:`runlab.biped.sensing`).
    encoder_noise, encoder_rate_noise : float
        Standard deviations of the Gaussian noise on the four joint angles [rad] and rates
        [rad/s] the controller sees.
    imu_noise, imu_rate_noise : float
        The same for the trunk pitch [rad] and pitch rate [rad/s]. The hip position and
        velocity are seen exactly (a state estimator's job, not modelled).
    sensor_seed : int
        Seed of the noise (the same seed, the same run).
    push_time, push_impulse : float
        A horizontal push on the hip (the trunk's joint point) at the first tick at or
        after ``push_time`` [s], as an impulse [N s] (a pulse far shorter than a tick; the
        stance foot is held through it). 0 (default): no push.
    plant : str
        ``"runlab"`` (default): runlab's rigid-contact hybrid model; ``"mujoco"``: the same
        robot in MuJoCo (:mod:`runlab.biped.mujoco_plant`: soft contact with friction, a
        soft loop closure, contacts seen at ticks; strict control only).
    mujoco : MujocoParams
        MuJoCo's time step and contact settings (``plant="mujoco"``).
    sensors : SensorModel
        The robot's sensors and state estimator (:mod:`runlab.biped.sensors`,
        :mod:`runlab.biped.estimator`): when enabled the controller acts on the estimate
        from the IMU, the encoders and the contact detection, never on the state. Default
        off. Not with the raw noise options above; ``sensor_delay`` applies on top.
    engine : str
        ``"compiled"`` (default): the loop (:mod:`runlab.biped.compiled_loop`) runs
        compiled, with runlab's task-space controller's law in it
        (:mod:`runlab.biped.task_law`); ``"python"``: the same functions uncompiled, the
        readable reference path. Both give the same numbers (tested); the result's
        ``engine`` and ``engine_reason`` say which path ran and why.
    """

    dt: float = param(1e-3, unit="s", lo=1e-5, hi=0.05)
    substeps: int = int_param(1, lo=1, hi=100)
    friction: float = param(1.0, unit="-", lo=0.0, lo_open=True)
    max_pitch: float = param(rad(45.0), unit="rad", lo=0.0, hi=math.pi, lo_open=True)
    min_hip_height: float = param(0.15, unit="m", lo=0.0)
    leg_margin: float = param(0.03, unit="rad", lo=0.0, hi=0.5)
    dynamics: str = choice_param("compiled", BACKENDS)
    update_on_event: bool = bool_param(False)
    engine: str = choice_param("compiled", ENGINES)
    actuators: ActuatorParams = field(default_factory=lambda: NO_LIMITS)
    ground_step_x: float = param(0.0, unit="m")
    ground_step_height: float = param(0.0, unit="m", lo=-0.3, hi=0.3)
    ground_profile: tuple[tuple[float, float], ...] = ()
    sensor_delay: int = int_param(0, lo=0, hi=10)
    encoder_noise: float = param(0.0, unit="rad", lo=0.0, hi=0.1)
    encoder_rate_noise: float = param(0.0, unit="rad/s", lo=0.0, hi=10.0)
    imu_noise: float = param(0.0, unit="rad", lo=0.0, hi=0.1)
    imu_rate_noise: float = param(0.0, unit="rad/s", lo=0.0, hi=10.0)
    sensor_seed: int = int_param(0, lo=0, hi=2**32 - 1)
    push_time: float = param(0.0, unit="s", lo=0.0)
    push_impulse: float = param(0.0, unit="N s", lo=-500.0, hi=500.0)
    plant: str = choice_param("runlab", PLANTS)
    mujoco: MujocoParams = field(default_factory=MujocoParams)
    sensors: SensorModel = field(default_factory=lambda: NO_SENSORS)

    def __post_init__(self) -> None:
        validate(self)
        if not isinstance(self.actuators, ActuatorParams):
            raise InvalidParameter("actuators", self.actuators, "an ActuatorParams")
        if not isinstance(self.sensors, SensorModel):
            raise InvalidParameter("sensors", self.sensors, "a SensorModel")
        raw = (self.encoder_noise, self.encoder_rate_noise, self.imu_noise,
               self.imu_rate_noise)  # fmt: skip
        if self.sensors.enabled and any(raw):
            raise InvalidParameter("sensors", "a sensor model with raw noise",
                                   "either the sensor model or encoder_noise, "
                                   "encoder_rate_noise, imu_noise and imu_rate_noise")  # fmt: skip
        _check_profile(self.ground_profile)
        if self.ground_profile and self.ground_step_height != 0.0:
            raise InvalidParameter("ground_profile", "a profile with a ground step",
                                   "either ground_profile or ground_step_x and "
                                   "ground_step_height")  # fmt: skip
        if not isinstance(self.mujoco, MujocoParams):
            raise InvalidParameter("mujoco", self.mujoco, "a MujocoParams")
        if self.plant == "mujoco" and self.update_on_event:
            raise InvalidParameter("control", "ideal", "'strict' with plant='mujoco' (MuJoCo's "
                                   "contacts are seen at ticks)")  # fmt: skip

    @property
    def ground(self) -> np.ndarray:
        """The ground ``[x_1, h_1, ...]`` (:func:`runlab.biped.dynamics.ground_height`): the
        profile's edges, else ``[x_step, height]`` of the ground step."""
        if self.ground_profile:
            return np.array(self.ground_profile, dtype=float).reshape(-1)
        return np.array([self.ground_step_x, self.ground_step_height])

    @property
    def ground_edges(self) -> tuple[tuple[float, float], ...]:
        """The ground as ``(x, height)`` edges (none: flat)."""
        if self.ground_profile:
            return tuple((float(x), float(h)) for x, h in self.ground_profile)
        if self.ground_step_height != 0.0:
            return ((self.ground_step_x, self.ground_step_height),)
        return ()

    @property
    def exact_sensing(self) -> bool:
        """Whether the controller sees the true state, without delay or noise."""
        noise = (self.encoder_noise, self.encoder_rate_noise, self.imu_noise,
                 self.imu_rate_noise)  # fmt: skip
        return self.sensor_delay == 0 and not any(noise) and not self.sensors.enabled

    @property
    def control(self) -> str:
        """``"ideal"`` (the torque is recomputed at a contact event inside a tick) or
        ``"strict"`` (a zero-order hold: the torque changes only at ticks)."""
        return "ideal" if self.update_on_event else "strict"


def _check_profile(profile) -> None:
    """:class:`InvalidParameter` unless ``profile`` is a valid ``ground_profile``."""
    want = (f"a tuple of at most {GROUND_EDGES} (x [m], height [m]) pairs, x finite and "
            "strictly increasing, |height| <= 0.3")
    if not isinstance(profile, tuple) or len(profile) > GROUND_EDGES:
        raise InvalidParameter("ground_profile", profile, want)
    last = -math.inf
    for pair in profile:
        ok = isinstance(pair, tuple) and len(pair) == 2 and all(
            isinstance(z, int | float) and not isinstance(z, bool) and math.isfinite(z)
            for z in pair)  # fmt: skip
        if not ok or not pair[0] > last or not abs(pair[1]) <= 0.3:
            raise InvalidParameter("ground_profile", pair, want)
        last = pair[0]

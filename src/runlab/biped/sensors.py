"""The robot's sensors, with figures from named parts' data sheets, and the estimator's tuning.

With a :class:`SensorModel` on (``SimOptions(sensors=SensorModel(enabled=True))``, CLI
``--sensors mti1``), the controller no longer sees the state: at each control tick the
sensors are read and a state estimator (:mod:`runlab.biped.estimator`) gives the estimate
the controller acts on.

- **IMU** on the trunk at the hip: a Xsens MTi-1 class MEMS unit. Its data sheet gives the
  gyroscope's noise density 0.007 deg/s/sqrt(Hz) over a 255 Hz bandwidth and in-run bias
  stability 10 deg/h, and the accelerometer's noise density 120 ug/sqrt(Hz) over a 324 Hz
  bandwidth and in-run bias stability 0.03 mg. Each sample's noise is
  ``density * sqrt(bandwidth)`` (white noise over the bandwidth); the bias is a constant
  drawn per seed with the in-run figure as its standard deviation (the turn-on bias is
  taken as calibrated away at start-up). The IMU integrates over each tick, as 1 kHz units
  do: it reports the tick's mean angular rate and mean specific force (``Delta v / dt - g``),
  in the trunk's frame.
- **Joint encoders**: a 14-bit absolute magnetic encoder (16384 counts a turn, the AMS
  AS5047P class) on each motor, read through the 50:1 gear: a joint quantum of
  ``2 pi / (16384 * 50)`` rad. The joint rates are not measured: the estimator filters them
  from the angles.
- **Foot contact**: each leg's contact is detected ``contact_delay`` ticks late (a spring
  deflection or foot switch threshold), at touchdown and at liftoff alike.

``scale`` multiplies every noise, bias and quantum (the issue's "3x the noise").

What stays ideal: the controller's own phase switch (touchdown and liftoff, which its plan
and its stance leg follow) is told at the event itself, as the loop has always done; only
the estimator sees contact late.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from runlab.parameters import bool_param, int_param, param, validate

_DEG = math.pi / 180.0
_G0 = 9.80665

#: The sensor presets of ``--sensors``.
PRESETS = ("none", "mti1")


@dataclass(frozen=True)
class SensorModel:
    """The sensors and the estimator's tuning (SI units; defaults from the data sheets above).

    Attributes
    ----------
    enabled : bool
        Read the sensors and act on the estimate (False: the controller sees the state, or
        the raw noise of ``SimOptions.encoder_noise`` and the like).
    gyro_noise_density, gyro_bandwidth : float
        [rad/s/sqrt(Hz)], [Hz].
    gyro_bias : float
        Standard deviation of the constant gyro bias [rad/s].
    accel_noise_density, accel_bandwidth : float
        [m/s^2/sqrt(Hz)], [Hz].
    accel_bias : float
        Standard deviation of each accelerometer axis's constant bias [m/s^2].
    encoder_counts : int
        Counts per joint turn (motor encoder times gear).
    contact_delay : int
        Ticks from a touchdown or liftoff to its detection [ticks].
    scale : float
        Multiplies every noise, bias and quantum [-].
    foot_sd : float
        Estimator: standard deviation of the stance foot's position about its touchdown
        point (slip, ground compliance) [m].
    odometry_sd : float
        Estimator: standard deviation of the leg-kinematics hip velocity [m/s].
    contact_settle : int
        Estimator: ticks after a detected touchdown before the foot is taken as still (the
        impact's transient; a soft ground's foot moves for a few milliseconds) [ticks].
    unmodeled_accel : float
        Estimator: the least acceleration noise its prediction assumes (impacts, vibration,
        misalignment), per sample [m/s^2].
    landing_margin : float
        Controller: the height above the ground it believes within which its landing guard
        acts on the estimated foot [m] (``ControllerParams.landing_margin``, set by
        :func:`controller_params`). The believed ground is the estimated stance foot's
        height at the last touchdown, so the estimated foot's height above it carries the
        estimate's errors of two stances; the swing foot lands at about 0.3 m/s, which a
        1 ms look-ahead sees only 0.3 mm ahead. Measured at 2 m/s, 10 seeds x 50 strides,
        momentum: 0 m (the exact-state guard) 8/10 at the data sheet, 3 mm 10/10.
    """

    enabled: bool = bool_param(False)
    gyro_noise_density: float = param(0.007 * _DEG, unit="rad/s/sqrt(Hz)", lo=0.0, hi=1.0,
                                      source="MTi-1: 0.007 deg/s/sqrt(Hz)")  # fmt: skip
    gyro_bandwidth: float = param(255.0, unit="Hz", lo=0.0, lo_open=True, hi=1e5,
                                  source="Xsens MTi-1 data sheet")  # fmt: skip
    gyro_bias: float = param(10.0 * _DEG / 3600.0, unit="rad/s", lo=0.0, hi=1.0,
                             source="MTi-1: in-run bias stability 10 deg/h")  # fmt: skip
    accel_noise_density: float = param(120e-6 * _G0, unit="m/s^2/sqrt(Hz)", lo=0.0, hi=10.0,
                                       source="MTi-1: 120 ug/sqrt(Hz)")  # fmt: skip
    accel_bandwidth: float = param(324.0, unit="Hz", lo=0.0, lo_open=True, hi=1e5,
                                   source="Xsens MTi-1 data sheet")  # fmt: skip
    accel_bias: float = param(0.03e-3 * _G0, unit="m/s^2", lo=0.0, hi=10.0,
                              source="MTi-1: in-run bias stability 0.03 mg")  # fmt: skip
    encoder_counts: int = int_param(16384 * 50, lo=16, hi=2**40,
                                    source="14-bit motor encoder x 50:1 gear")  # fmt: skip
    contact_delay: int = int_param(2, lo=0, hi=50, unit="ticks", source="assumed")
    scale: float = param(1.0, unit="-", lo=0.0, hi=100.0)
    foot_sd: float = param(0.01, unit="m", lo=0.0, lo_open=True, hi=1.0)
    odometry_sd: float = param(0.2, unit="m/s", lo=0.0, lo_open=True, hi=10.0)
    contact_settle: int = int_param(1, lo=1, hi=100, unit="ticks")
    unmodeled_accel: float = param(0.2, unit="m/s^2", lo=0.0, hi=100.0)
    landing_margin: float = param(0.003, unit="m", lo=0.0, hi=0.05, source="runlab: measured")

    def __post_init__(self) -> None:
        validate(self)

    @property
    def gyro_sd(self) -> float:
        """Per-sample gyro noise [rad/s]."""
        return self.scale * self.gyro_noise_density * math.sqrt(self.gyro_bandwidth)

    @property
    def accel_sd(self) -> float:
        """Per-sample accelerometer noise, each axis [m/s^2]."""
        return self.scale * self.accel_noise_density * math.sqrt(self.accel_bandwidth)

    @property
    def quantum(self) -> float:
        """The joint angle's resolution [rad]."""
        return self.scale * 2.0 * math.pi / self.encoder_counts

    def as_dict(self) -> dict:
        """The JSON-ready figures the run used."""
        return {"preset": "mti1", "scale": self.scale, "gyro_sd_rad_per_s": self.gyro_sd,
                "gyro_bias_sd_rad_per_s": self.scale * self.gyro_bias,
                "accel_sd_m_per_s2": self.accel_sd,
                "accel_bias_sd_m_per_s2": self.scale * self.accel_bias,
                "encoder_quantum_rad": self.quantum,
                "contact_delay_ticks": self.contact_delay}  # fmt: skip


def controller_params(params, model: SensorModel):
    """``params`` (:class:`~runlab.biped.controller_params.ControllerParams`) for a controller
    acting on ``model``'s estimate: with its landing guard's margin; unchanged when the
    model is off."""
    if not model.enabled:
        return params
    return replace(params, landing_margin=model.landing_margin)


NO_SENSORS = SensorModel()
MTI1 = SensorModel(enabled=True)


def preset(name: str, scale: float = 1.0) -> SensorModel:
    """``"none"`` or ``"mti1"`` (with its noise scaled by ``scale``)."""
    from runlab.errors import InvalidParameter

    if name not in PRESETS:
        raise InvalidParameter("sensors", name, f"one of {', '.join(PRESETS)}")
    if name == "none":
        return NO_SENSORS
    return SensorModel(enabled=True, scale=scale)


def biases(model: SensorModel, seed: int) -> np.ndarray:
    """The seed's constant biases ``[gyro, accel_x, accel_y]`` [rad/s, m/s^2], from a stream
    of their own (the noise stream is untouched)."""
    z = np.random.default_rng([int(seed), 0x5E5]).standard_normal(3)
    return model.scale * np.array([model.gyro_bias * z[0], model.accel_bias * z[1],
                                   model.accel_bias * z[2]])  # fmt: skip

"""Parameters, apex states and step commands of the TSLIP-VPPC template (Secer & Cinar, Sec. IV-A).

Conventions
-----------
Planar, x forward, y up, SI units, radians. The state is the COM position ``(x, y)`` and the
trunk pitch ``th``, **counter-clockwise positive** as for runlab's biped (a forward lean is
``th < 0``). The paper's pitch is clockwise: ``theta_paper = -th``, and its VPP angle
``theta_vpp(paper) = -vpp_angle``; :func:`to_paper` and :func:`from_paper` are the one place
that converts.

- Trunk axis: ``e(th) = [-sin th, cos th]`` (up when upright).
- Hip: ``hip_offset`` below the COM along the axis, ``r_hip = COM - hip_offset e(th)``.
- Virtual pivot point (VPP): ``r_vpp = COM + vpp_distance e(th + vpp_angle)``, fixed in the
  trunk; ``vpp_distance < 0`` puts it below the COM.
- The massless leg runs from the hip to a point foot. In flight it is held at its rest
  length at the **absolute** angle ``touchdown_angle`` from the horizontal, foot ahead:
  the foot is at ``r_hip + l0 [cos a, -sin a]``, as for the SLIP (``runlab.slip``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from runlab.parameters import param, real, validate


@dataclass(frozen=True)
class TslipParams:
    """Physical parameters of the TSLIP-VPPC template.

    The defaults are those of the template embedded in runlab's biped (see
    :func:`runlab.biped.tslip_vppc.biped_tslip_params`): the robot's total mass, the trunk's
    inertia, and the leg of the SLIP that the momentum controller uses (COM-to-foot rest
    length 0.65 m = hip offset 0.13 m + hip-to-foot rest length 0.52 m, same stiffness).

    Attributes
    ----------
    mass : float
        Body mass ``m`` [kg].
    inertia : float
        Body pitch inertia about the COM ``I`` [kg m^2].
    stiffness : float
        Leg spring stiffness ``k`` [N/m].
    rest_length : float
        Hip-to-foot rest length ``l0`` [m].
    hip_offset : float
        COM-to-hip distance ``d_hip`` along the trunk axis [m] (the hip is below the COM).
    gravity : float
        Gravitational acceleration ``g`` [m/s^2].
    """

    mass: float = param(64.0, unit="kg", lo=0.0, lo_open=True, source="robot total mass")
    inertia: float = param(4.5, unit="kg m^2", lo=0.0, lo_open=True,
                           source="trunk inertia I_b, Sec. V")  # fmt: skip
    stiffness: float = param(25_000.0, unit="N/m", lo=0.0, lo_open=True,
                             source="the robot's SLIP (SlipParams.robot)")  # fmt: skip
    rest_length: float = param(0.52, unit="m", lo=0.0, lo_open=True,
                               source="SLIP l0 0.65 m minus the hip offset")  # fmt: skip
    hip_offset: float = param(0.13, unit="m", lo=0.0, source="robot COM-to-hip, nominal pose")
    gravity: float = param(9.81, unit="m/s^2", lo=0.0, lo_open=True, source="standard")

    def __post_init__(self) -> None:
        validate(self)

    @property
    def time_scale(self) -> float:
        """Spring-mass time scale ``sqrt(m / k)`` [s]."""
        return math.sqrt(self.mass / self.stiffness)


@dataclass(frozen=True)
class TslipApex:
    """Apex state ``Z = [y, xdot, th, thdot]`` of the TSLIP (Eq. 15): the top of a flight.

    Attributes
    ----------
    height : float
        COM height above the ground [m].
    speed : float
        Forward COM speed [m/s].
    pitch : float
        Trunk pitch ``th`` [rad], counter-clockwise positive (``-theta_paper``).
    pitch_rate : float
        ``dth/dt`` [rad/s]; constant in flight.
    """

    height: float = param(0.8, unit="m", lo=0.0, lo_open=True)
    speed: float = param(2.0, unit="m/s")
    pitch: float = param(0.0, unit="rad", lo=-math.pi / 2, hi=math.pi / 2)
    pitch_rate: float = param(0.0, unit="rad/s")

    def __post_init__(self) -> None:
        validate(self)

    def as_tuple(self) -> tuple[float, float, float, float]:
        """``(height, speed, pitch, pitch_rate)``."""
        return (self.height, self.speed, self.pitch, self.pitch_rate)


@dataclass(frozen=True)
class VppCommand:
    """One step's command of TSLIP-VPPC: the four unknowns of Eq. (15).

    Attributes
    ----------
    vpp_angle : float
        Angle of the VPP from the trunk axis [rad], counter-clockwise positive
        (``-theta_vpp(paper)``).
    vpp_distance : float
        Distance of the VPP from the COM along that direction [m]; negative below the COM.
    damping : float
        Leg damping ``d`` of the shifted-damping leg force [N s/m]; may be negative.
    touchdown_angle : float
        Absolute leg angle from the horizontal at touchdown, foot ahead [rad], in (0, pi).
    """

    vpp_angle: float = param(0.0, unit="rad", lo=-math.pi / 2, hi=math.pi / 2)
    vpp_distance: float = param(0.05, unit="m", lo=-2.0, hi=2.0)
    damping: float = param(0.0, unit="N s/m")
    touchdown_angle: float = param(1.3, unit="rad", lo=0.0, hi=math.pi, lo_open=True,
                                   hi_open=True)  # fmt: skip

    def __post_init__(self) -> None:
        validate(self)

    def as_tuple(self) -> tuple[float, float, float, float]:
        """``(vpp_angle, vpp_distance, damping, touchdown_angle)``."""
        return (self.vpp_angle, self.vpp_distance, self.damping, self.touchdown_angle)


def to_paper(pitch: float, vpp_angle: float = 0.0) -> tuple[float, float]:
    """The paper's clockwise ``(theta, theta_vpp)`` [rad] from runlab's ``(th, vpp_angle)``."""
    return -real("pitch", pitch), -real("vpp_angle", vpp_angle)


def from_paper(theta: float, theta_vpp: float = 0.0) -> tuple[float, float]:
    """runlab's counter-clockwise ``(th, vpp_angle)`` [rad] from the paper's clockwise
    ``(theta, theta_vpp)``."""
    return -real("theta", theta), -real("theta_vpp", theta_vpp)

"""Parameters and apex states of the extended SLIP template (Secer & Cinar, Sec. II).

Conventions
-----------
Planar, x forward (direction of travel), y up, SI units, radians. The foot is the origin
of the stance phase. ``touchdown_angle`` ``a`` is the leg angle from the horizontal ground
at touchdown, with the foot ahead of the COM: the foot lands ``l0 cos(a)`` ahead of the COM
and the COM is ``l0 sin(a)`` above the foot. The paper's ``alpha_td`` (Eq. 3,
``rho_td = l0 [cos alpha_td, sin alpha_td]``, the foot-to-COM vector) is ``pi - a``;
see :func:`runlab.slip.model.paper_alpha`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from runlab.parameters import param, validate


@dataclass(frozen=True)
class SlipParams:
    """Physical parameters of the extended SLIP.

    The damping ``d`` and touchdown angle are not parameters but per-step commands
    (see :func:`runlab.slip.return_map`), chosen by the dead-beat policy of Eq. (5).

    Attributes
    ----------
    mass : float
        Point mass ``m`` [kg].
    stiffness : float
        Leg spring stiffness ``k`` [N/m].
    rest_length : float
        Leg spring rest length ``l0`` [m].
    gravity : float
        Gravitational acceleration ``g`` [m/s^2].
    """

    mass: float = param(
        80.0, unit="kg", lo=0.0, lo_open=True, source="human model (Seyfarth et al. 2002)"
    )
    stiffness: float = param(
        20_000.0, unit="N/m", lo=0.0, lo_open=True, source="human model (Seyfarth et al. 2002)"
    )
    rest_length: float = param(
        1.0, unit="m", lo=0.0, lo_open=True, source="human model (Seyfarth et al. 2002)"
    )
    gravity: float = param(9.81, unit="m/s^2", lo=0.0, lo_open=True, source="standard")

    def __post_init__(self) -> None:
        validate(self)

    @property
    def time_scale(self) -> float:
        """Spring-mass time scale ``sqrt(m / k)`` [s]."""
        return math.sqrt(self.mass / self.stiffness)

    @classmethod
    def human(cls) -> SlipParams:
        """Classic human running model: m = 80 kg, k = 20 kN/m, l0 = 1 m."""
        return cls(mass=80.0, stiffness=20_000.0, rest_length=1.0)

    @classmethod
    def robot(cls) -> SlipParams:
        """SLIP embedded in the ATRIAS-like planar biped of Secer & Cinar, Sec. V.

        ``m = 64 kg`` is the robot's total mass (trunk 60 kg + 8 links of 0.5 kg).
        The paper gives no ``k`` or ``l0``; we choose ``l0 = 0.65 m`` (COM to foot) and
        ``k = 25 kN/m`` so that:

        - hopping in place at the lowest apex of Fig. 5 (0.72 m) still has 7 cm of flight
          (``l0 < 0.72 m`` is needed to touch down below the apex with a vertical leg);
        - the COM sits about 0.13 m above the hip, so the hip-to-foot leg is about
          0.52 m at touchdown and 0.38 m at the deepest compression (hopping from
          0.9 m), well inside the 1.0 m reach of two 0.5 m links;
        - the relative stiffness ``k l0 / (m g)`` is about 26, in the range of human and
          robot running, giving stance times of 0.15-0.2 s.
        """
        return cls(mass=64.0, stiffness=25_000.0, rest_length=0.65)


@dataclass(frozen=True)
class ApexState:
    """Apex state ``Z = [y, xdot]`` of the SLIP (Sec. II-B): the top of a flight phase.

    Attributes
    ----------
    height : float
        COM height above the ground at the apex [m].
    speed : float
        Forward (horizontal) COM speed at the apex [m/s]; +x is the direction of travel.
    """

    height: float = param(1.0, unit="m", lo=0.0, lo_open=True)
    speed: float = param(5.0, unit="m/s")

    def __post_init__(self) -> None:
        validate(self)

    def as_tuple(self) -> tuple[float, float]:
        """``(height, speed)``."""
        return (self.height, self.speed)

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

from runlab.errors import InvalidParameter
from runlab.parameters import param, validate

#: The spring-mass time scale ``sqrt(m / k)`` a SLIP may have [s].
TIME_SCALE = (1e-4, 10.0)
#: The relative stiffness ``k l0 / (m g)`` a SLIP may have (humans and robots: 10-30).
RELATIVE_STIFFNESS = (0.1, 1e5)
#: Largest apex height [m] and speed [m/s] the maps and solvers take as a start or target
#: (far beyond any runner; past them the integrators' scales overflow).
SOLVER_LIMITS = (1e3, 1e3)


def check_apex(name: str, apex: object) -> ApexState:
    """``apex`` as an :class:`ApexState` within :data:`SOLVER_LIMITS`: else TypeError (not
    an ApexState) or :class:`InvalidParameter`."""
    if not isinstance(apex, ApexState):
        raise TypeError(f"{name} must be an ApexState, got {type(apex).__name__}")
    if apex.height > SOLVER_LIMITS[0] or abs(apex.speed) > SOLVER_LIMITS[1]:
        raise InvalidParameter(name, apex, f"a height <= {SOLVER_LIMITS[0]:g} m and a speed "
                               f"within +-{SOLVER_LIMITS[1]:g} m/s")  # fmt: skip
    return apex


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
        80.0, unit="kg", lo=1e-3, hi=1e5, source="human model (Seyfarth et al. 2002)"
    )
    stiffness: float = param(
        20_000.0, unit="N/m", lo=1e-2, hi=1e9, source="human model (Seyfarth et al. 2002)"
    )
    rest_length: float = param(
        1.0, unit="m", lo=1e-3, hi=100.0, source="human model (Seyfarth et al. 2002)"
    )
    gravity: float = param(9.81, unit="m/s^2", lo=0.01, hi=1000.0, source="standard")

    def __post_init__(self) -> None:
        validate(self)
        # Time scales a running SLIP can have; outside them the stance integrator's steps
        # and the dead-beat search's scales lose meaning (a spring of 5e-324 N/m never
        # returns, 1e300 N/m never leaves the first step).
        ts = self.time_scale
        if not TIME_SCALE[0] <= ts <= TIME_SCALE[1]:
            raise InvalidParameter("SlipParams.stiffness", self.stiffness,
                                   f"such that sqrt(m / k) is in [{TIME_SCALE[0]:g}, "
                                   f"{TIME_SCALE[1]:g}] s (it is {ts:.3g} s)")  # fmt: skip
        rel = self.relative_stiffness
        if not RELATIVE_STIFFNESS[0] <= rel <= RELATIVE_STIFFNESS[1]:
            raise InvalidParameter("SlipParams.stiffness", self.stiffness,
                                   f"such that k l0 / (m g) is in [{RELATIVE_STIFFNESS[0]:g}, "
                                   f"{RELATIVE_STIFFNESS[1]:g}] (it is {rel:.3g}: a leg that "
                                   "cannot hold the body, or a rigid one)")  # fmt: skip

    @property
    def relative_stiffness(self) -> float:
        """``k l0 / (m g)``: the spring force at full compression in body weights [-]."""
        return self.stiffness * self.rest_length / (self.mass * self.gravity)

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

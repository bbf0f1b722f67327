"""Design parameters of the BID controller and its point-mass biped (Englsberger et al., Sec. IV).

Conventions
-----------
3D, z up, SI units, radians. ``z_floor`` is the floor height; all heights ``dz_*`` are
measured from it. Time in stance ``t_s`` runs from 0 at touchdown to ``T_s`` at take-off.
"""

from __future__ import annotations

from dataclasses import dataclass

from runlab.errors import InvalidParameter
from runlab.parameters import param, validate

_SEC4 = "Englsberger et al., Sec. IV"


@dataclass(frozen=True)
class BIDParams:
    """Parameters of the BID planner, controller and plant.

    Attributes
    ----------
    m : float
        Point mass [kg].
    dz_apex : float
        Desired apex height above the floor ``Delta z_apex,des`` [m] (Eq. 15).
    dz_TD : float
        Desired touchdown height above the floor ``Delta z_TD,des`` [m] (Eq. 7).
    T_s : float
        Stance time [s].
    dx_com_TD : float
        Lateral CoM sway ``Delta x_com,TD`` at touchdown, left/right of the heading [m]
        (Sec. III-G).
    d_apex_TD_min : float
        Least height between apex and touchdown ``Delta_apex,TD,min`` [m] (Eq. 7).
    g : float
        Gravitational acceleration [m/s^2].
    n_cmp : float
        Number of evaluation times of the CMP objective (Eqs. 21-27); an integer >= 2.
    projection : bool
        Project the desired leg force on the leg direction (Eq. 29). Fig. 12 turns it off.
    z_floor : float
        Floor height [m].
    """

    m: float = param(50.0, unit="kg", lo=1e-3, hi=1e5, source=_SEC4)
    dz_apex: float = param(1.1, unit="m", lo=0.0, lo_open=True, hi=100.0, source=_SEC4)
    dz_TD: float = param(1.0, unit="m", lo=0.0, lo_open=True, hi=100.0, source=_SEC4)
    T_s: float = param(0.15, unit="s", lo=1e-3, hi=10.0, source=_SEC4)
    dx_com_TD: float = param(0.06, unit="m", lo=0.0, hi=10.0, source=_SEC4)
    d_apex_TD_min: float = param(0.05, unit="m", lo=0.0, lo_open=True, hi=10.0, source=_SEC4)
    g: float = param(9.81, unit="m/s^2", lo=0.01, hi=1000.0, source="standard")
    n_cmp: float = param(10, unit="1", lo=2, hi=10_000, source="Englsberger et al., Sec. III-D")
    projection: bool = True
    z_floor: float = param(0.0, unit="m", lo=-1e6, hi=1e6, source="design choice")

    def __post_init__(self) -> None:
        validate(self)
        n = self.n_cmp
        if n != int(n):
            raise InvalidParameter("BIDParams.n_cmp", n, "an integer >= 2")
        object.__setattr__(self, "n_cmp", int(n))
        if not isinstance(self.projection, bool):
            raise InvalidParameter("BIDParams.projection", self.projection, "True or False")
        if self.dz_TD > self.dz_apex:
            raise InvalidParameter(
                "BIDParams.dz_TD", self.dz_TD, f"<= dz_apex = {self.dz_apex:g} [m]"
            )

    @property
    def weight(self) -> float:
        """Weight ``m g`` [N]."""
        return self.m * self.g

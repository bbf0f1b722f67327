"""TSLIP-VPPC on the full biped: the baseline of Secer & Cinar (Sec. IV-A).

The same task-space embedding (:class:`~runlab.biped.controller.SlipEmbeddingController`,
with the same contact shaping) follows another reference plan: the COM path and the foothold
of a dead-beat TSLIP-VPPC stride (:mod:`runlab.tslip`, Eq. 15), with no foot-placement
offset (``dx_u = 0``). The trunk is not a task: its pitch follows from the COM path.

Planning:

- at **liftoff** (and at the start) a provisional stride from the apex that the ballistic
  COM flight will reach, with the pitch extrapolated at the measured rate, to aim the foot;
- at the **apex** the stride is planned again from the measured ``(y, xdot, th, thdot)``:
  the robot's trunk pitch in flight is not ballistic (the swinging legs exchange angular
  momentum with it), so the template's flight prediction is not used there.

The paper does not say when its TSLIP-VPPC plans. ``apex_replan=False`` is the other
reading: the stride planned at liftoff is kept to the next liftoff (the apex only logs it).

Template parameters (:func:`biped_tslip_params`):

- ``mass``: the robot's total mass, as for the SLIP;
- ``inertia``: the **trunk's** ``I_b``. The template's body is the trunk; the legs'
  angular momentum is a disturbance for both controllers alike (the momentum controller's
  ``B_k`` uses ``I_b`` too). The whole-body centroidal inertia in the nominal pose is
  larger by the legs' share, which changes as they swing;
- ``hip_offset``: COM to hip in the nominal apex posture of :func:`runlab.biped.initial_state`;
- ``rest_length = 0.65 m - hip_offset`` and ``stiffness = 25 kN/m``: the leg of the SLIP
  that the momentum controller embeds (COM-to-foot rest length 0.65 m).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from runlab.biped.actuators import ActuatorParams
from runlab.biped.controller import ControllerParams, SlipEmbeddingController
from runlab.biped.initial import initial_state
from runlab.biped.model import PlanarBiped
from runlab.biped.planners import MeasuredState, StepStride, StrideLog, ballistic
from runlab.errors import InvalidParameter, StepFailure
from runlab.slip.options import StanceOptions
from runlab.slip.params import ApexState
from runlab.tslip import TslipApex, TslipDeadbeat, TslipParams, TslipStep, deadbeat_step
from runlab.tslip import simulate_step as tslip_step

#: The COM-to-foot rest length of the robot's SLIP [m] (:meth:`runlab.slip.SlipParams.robot`).
SLIP_REST_LENGTH = 0.65


def nominal_hip_offset(robot: PlanarBiped) -> float:
    """COM-to-hip distance [m] in the nominal apex posture (upright, legs 0.5 m long)."""
    q, _ = initial_state(robot, ApexState(1.0, 0.0))
    return float(robot.com(q)[1] - q[1])


def biped_tslip_params(robot: PlanarBiped, stiffness: float = 25_000.0,
                       rest_length: float = SLIP_REST_LENGTH) -> TslipParams:  # fmt: skip
    """The TSLIP-VPPC template embedded in ``robot`` (choices in the module docstring);
    ``rest_length`` is the COM-to-foot rest length of the momentum controller's SLIP [m]
    (a gait of :mod:`runlab.biped.gait`), the template's own leg being shorter by the hip
    offset."""
    dh = nominal_hip_offset(robot)
    return TslipParams(mass=robot.total_mass, inertia=robot.params.trunk_inertia,
                       stiffness=stiffness, rest_length=rest_length - dh, hip_offset=dh,
                       gravity=robot.params.gravity)  # fmt: skip


@dataclass(frozen=True)
class TslipStride(StepStride):
    """A planned TSLIP-VPPC stride in world time (a :class:`~runlab.hybrid.StridePlan`).

    Attributes
    ----------
    step : TslipStep
        The template stride, times from its starting apex.
    t0 : float
        World time of the starting apex [s].
    command : TslipDeadbeat
        The dead-beat command that made ``step``.
    target : TslipApex
    log : StrideLog or None
        The apex decision (set on the apex re-plan).
    """

    DENSE_KIND = 1

    step: TslipStep
    t0: float
    command: TslipDeadbeat
    target: TslipApex
    log: StrideLog | None = None

    @property
    def foot_x(self) -> float:
        """The template's foothold [m] (no offset)."""
        return self.step.foot_x


# The measured apex speed can be a hair below zero when hopping in place.
_OPTIONS = StanceOptions(allow_reversal=True)


class TslipVppcPlanner:
    """Dead-beat TSLIP-VPPC strides (Eq. 15) toward apex targets with an upright trunk.

    Parameters
    ----------
    tslip
        The embedded template.
    targets
        Desired apex (height, speed) after each stride; pitch and rate targets are 0.
    vpp_above
        Bound the VPP above the COM (:func:`runlab.tslip.deadbeat_step`).
    apex_replan
        Plan the stride again at the apex from the measured pitch (True), or keep the one
        planned at liftoff (False).
    """

    def __init__(self, tslip: TslipParams, targets: Sequence[ApexState],
                 vpp_above: bool = False, apex_replan: bool = True) -> None:  # fmt: skip
        if not targets:
            raise InvalidParameter("targets", "[]", "a non-empty list of ApexState")
        self.tslip = tslip
        self.targets = list(targets)
        self.vpp_above = vpp_above
        self.apex_replan = bool(apex_replan)
        self.stride = -1
        self._guess = None
        self._current: TslipStride | None = None

    def _target(self) -> TslipApex:
        t = self.targets[min(max(self.stride, 0), len(self.targets) - 1)]
        return TslipApex(t.height, t.speed, 0.0, 0.0)

    def _stride(self, t_ap: float, c_ap: np.ndarray, vx: float, th: float,
                w: float) -> TslipStride:  # fmt: skip
        if not abs(th) < 0.5 * math.pi:  # the template's pitch range: the trunk falls over
            raise StepFailure("pitch_out_of_range", f"the trunk pitch predicted at the next "
                              f"apex, {math.degrees(th):.1f} deg, is beyond +-90 deg",
                              time=t_ap)  # fmt: skip
        apex = TslipApex(float(c_ap[1]), float(vx), float(th), float(w))
        target = self._target()
        cmd = deadbeat_step(self.tslip, apex, target, guess=self._guess,
                            vpp_above=self.vpp_above, options=_OPTIONS)  # fmt: skip
        self._guess = cmd.command()
        step = tslip_step(self.tslip, apex, cmd, x0=float(c_ap[0]), options=_OPTIONS)
        return TslipStride(step, t_ap, cmd, target)

    def plan(self, m: MeasuredState) -> TslipStride:
        """A provisional stride at liftoff; the stride from the measured apex at the apex."""
        g = self.tslip.gravity
        if m.event != "apex" or self._current is None:
            if m.event != "replan":
                self.stride += 1
            t_ap = m.t + m.vcom[1] / g
            c_ap, _, _ = ballistic(m.t, m.com, m.vcom, g, t_ap)
            th = m.pitch + m.pitch_rate * (t_ap - m.t)
            self._current = self._stride(t_ap, c_ap, m.vcom[0], th, m.pitch_rate)
            return self._current
        cur = self._current
        # The COM apex of the robot is that of its ballistic flight, planned at liftoff.
        c_ap = np.array([cur.step.x0, cur.step.apex.height])
        new = (self._stride(cur.t0, c_ap, cur.step.apex.speed, m.pitch, m.pitch_rate)
               if self.apex_replan else cur)  # fmt: skip
        cmd = new.command
        pred = cmd.predicted
        log = StrideLog(
            t_apex=cur.t0, apex=ApexState(new.step.apex.height, new.step.apex.speed),
            target=ApexState(new.target.height, new.target.speed), pitch=m.pitch,
            pitch_rate=m.pitch_rate, dx_u=0.0, damping=cmd.damping,
            touchdown_angle=cmd.touchdown_angle, exact=cmd.exact,
            predicted_next=None if pred is None else (pred.pitch, pred.pitch_rate),
            vpp=(cmd.vpp_angle, cmd.vpp_distance),
        )  # fmt: skip
        self._current = TslipStride(new.step, cur.t0, cmd, new.target, log)
        return self._current


def tslip_vppc_controller(robot: PlanarBiped, targets: Sequence[ApexState],
                          params: ControllerParams | None = None,
                          tslip: TslipParams | None = None, dynamics: str = "compiled",
                          vpp_above: bool = False,
                          actuators: ActuatorParams | None = None,
                          apex_replan: bool = True,
                          ) -> SlipEmbeddingController:  # fmt: skip
    """TSLIP-VPPC on the biped: the same embedding and contact shaping as
    :func:`runlab.biped.default_controller`, following dead-beat TSLIP strides
    (``vpp_above``, ``apex_replan``: :class:`TslipVppcPlanner`)."""
    planner = TslipVppcPlanner(tslip or biped_tslip_params(robot), targets, vpp_above,
                               apex_replan)
    return SlipEmbeddingController(robot, planner, params or ControllerParams(),
                                   dynamics=dynamics, actuators=actuators)  # fmt: skip

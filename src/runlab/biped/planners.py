"""Step-to-step planners of the biped: dead-beat SLIP strides and momentum-based foot placement.

A planner turns a measured state at a stride boundary into a :class:`StridePlan` (the COM
path, its event times and the foot target) that the task-space controller
(:class:`~runlab.biped.controller.SlipEmbeddingController`) tracks. Two moments count:

- at **liftoff** (and at the start) the coming stride is planned from the apex that the
  ballistic flight will reach (Secer & Cinar, Sec. III-B; Eq. 5 dead-beat on the SLIP);
- at the **apex** the trunk pitch is measured and the momentum-based foot placement
  (Sec. IV-B, Eq. 16) shifts the foot target by ``dx_u``.

Another template (e.g. TSLIP-VPPC) plugs in as another planner.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from runlab._jit import jit
from runlab.biped.trunk import TrunkPID, stride_model
from runlab.errors import InvalidParameter
from runlab.slip.deadbeat import DeadbeatCommand, deadbeat_step
from runlab.slip.options import StanceOptions
from runlab.slip.params import ApexState, SlipParams
from runlab.slip.return_map import SlipStep, resume_stance, simulate_step

# The robot's measured apex speed can be a hair below zero when hopping in place.
_PLAN_OPTIONS = StanceOptions(allow_reversal=True)


def biped_slip_params(total_mass: float, gravity: float, stiffness: float = 25_000.0,
                      rest_length: float = 0.65) -> SlipParams:  # fmt: skip
    """The SLIP embedded in the robot: its total mass [kg], and runlab's ``k``, ``l0``.

    See :meth:`runlab.slip.SlipParams.robot` for why ``k = 25 kN/m`` and ``l0 = 0.65 m``.
    """
    return SlipParams(mass=total_mass, stiffness=stiffness, rest_length=rest_length,
                      gravity=gravity)  # fmt: skip


@jit
def ballistic_xy(t0, cx, cy, vx, vy, g, t):
    """COM position, velocity and acceleration ``(x, y, vx, vy, ax, ay)`` [m, m/s, m/s^2] at
    ``t`` [s] of a flight from ``(t0, c, v)`` under gravity ``g`` [m/s^2]: the one formula of
    the planners' Python (:func:`ballistic`) and the compiled law
    (:mod:`runlab.biped.task_law`)."""
    s = t - t0
    return cx + vx * s + 0.0, cy + vy * s + -0.5 * g * s * s, vx + 0.0, vy + -g * s, 0.0, -g


def ballistic(t0: float, c0: np.ndarray, v0: np.ndarray, g: float,
              t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """COM position, velocity and acceleration (2,) at ``t`` of a flight from
    ``(t0, c0, v0)`` (:func:`ballistic_xy`)."""
    x, y, vx, vy, ax, ay = ballistic_xy(t0, c0[0], c0[1], v0[0], v0[1], g, t)
    return np.array([x, y]), np.array([vx, vy]), np.array([ax, ay])


@dataclass(frozen=True)
class MeasuredState:
    """What the controller measured at a stride boundary.

    Attributes
    ----------
    event : str
        ``"liftoff"`` (also used at the start, in flight), ``"apex"``, or ``"replan"``:
        a flight re-planned after a push, which plans as at a liftoff the stride already
        under way (its schedule target; its apex decision again, when taken).
    t : float
        Time of the measurement [s].
    com, vcom : ndarray, shape (2,)
        COM position [m] and velocity [m/s].
    pitch, pitch_rate : float
        Trunk pitch [rad] and its rate [rad/s], counter-clockwise positive; at an apex,
        taken back to the apex instant.
    """

    event: str
    t: float
    com: np.ndarray
    vcom: np.ndarray
    pitch: float = 0.0
    pitch_rate: float = 0.0


@dataclass
class StrideLog:
    """What the planner decided at one apex (stride k)."""

    t_apex: float
    apex: ApexState
    target: ApexState
    pitch: float
    pitch_rate: float
    dx_u: float
    damping: float
    touchdown_angle: float
    exact: bool
    predicted_next: tuple[float, float] | None = None  # predicted next (th, thdot)
    gains: tuple[float, float, float] = (0.0, 0.0, 0.0)
    vpp: tuple[float, float] | None = None  # TSLIP-VPPC: (vpp_angle [rad], vpp_distance [m])


class StepStride:
    """A template stride in world time, read from its step (``self.step``, times from the
    starting apex): the parts of a :class:`~runlab.hybrid.StridePlan` that both templates
    share. ``DENSE_KIND`` names the step's dense arrays for the compiled loop (0 a
    :class:`runlab.slip.SlipStep`, 1 a :class:`runlab.tslip.TslipStep`)."""

    DENSE_KIND = 0

    @property
    def t_touchdown(self) -> float:
        """Touchdown time from the starting apex [s]."""
        return self.step.t_touchdown

    @property
    def t_liftoff(self) -> float:
        """Liftoff time from the starting apex [s]."""
        return self.step.t_liftoff

    @property
    def t_apex(self) -> float:
        """Time of the next apex from the starting apex [s]."""
        return self.step.t_apex

    def com_state_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Template COM position, velocity, acceleration at stride time ``t`` [s]."""
        return self.step.com_state_at(t)

    def dense(self) -> tuple[int, tuple, float]:
        """``(DENSE_KIND, the step's dense arrays, t_apex)`` for the compiled loop."""
        return self.DENSE_KIND, self.step._dense_args, self.step.t_apex


@dataclass(frozen=True)
class SlipStride(StepStride):
    """A planned SLIP stride in world time: the :class:`~runlab.hybrid.StridePlan` of the biped.

    Attributes
    ----------
    step : SlipStep
        The template stride, times from its starting apex.
    t0 : float
        World time of the starting apex [s].
    foot_offset : float
        Shift of the foot target from the SLIP's foothold [m] (``dx_u``).
    command : DeadbeatCommand
        The dead-beat command that made ``step``.
    target : ApexState
        The apex the stride aims at.
    log : StrideLog or None
        The apex decision, once the apex was planned.
    """

    step: SlipStep
    t0: float
    foot_offset: float
    command: DeadbeatCommand
    target: ApexState
    log: StrideLog | None = None

    @property
    def foot_x(self) -> float:
        """Foot target on the ground [m]: the SLIP foothold plus the offset."""
        return self.step.foot_x + self.foot_offset


class SlipStridePlanner:
    """Dead-beat SLIP strides (Eq. 5) toward a schedule of apex targets.

    Parameters
    ----------
    slip
        The embedded SLIP.
    targets
        Desired apex after each stride; the last one is held after the schedule ends.
    """

    def __init__(self, slip: SlipParams, targets: Sequence[ApexState]) -> None:
        if not targets:
            raise InvalidParameter("targets", "[]", "a non-empty list of ApexState")
        self.slip = slip
        self.targets = list(targets)
        self.stride = -1
        self._guess = None

    def target(self) -> ApexState:
        """The apex target of the current stride."""
        return self.targets[min(max(self.stride, 0), len(self.targets) - 1)]

    def plan(self, m: MeasuredState, foot_offset: float = 0.0) -> SlipStride:
        """The stride from the apex that the flight measured at liftoff will reach."""
        if m.event != "replan":
            self.stride += 1
        g = self.slip.gravity
        t_ap = m.t + m.vcom[1] / g
        apex_c, _, _ = ballistic(m.t, m.com, m.vcom, g, t_ap)
        apex = ApexState(apex_c[1], m.vcom[0])
        target = self.target()
        cmd = deadbeat_step(self.slip, apex, target, strict=False, guess=self._guess,
                            options=_PLAN_OPTIONS)  # fmt: skip
        self._guess = (cmd.damping, cmd.touchdown_angle)
        step = simulate_step(self.slip, apex, cmd.damping, cmd.touchdown_angle, x0=apex_c[0],
                             options=_PLAN_OPTIONS)  # fmt: skip
        return SlipStride(step, t_ap, foot_offset, cmd, target)


class MomentumFootPlacement:
    """SLIP strides with the momentum-based foot placement of Sec. IV-B.

    At liftoff it plans the SLIP stride (:class:`SlipStridePlanner`); at the apex the trunk
    PID on the apex-to-apex LTV model (Eq. 16) gives ``dx_u`` and the foot target moves by it.
    The offset is kept until the next apex, so the foot is first aimed with the last one.

    Parameters
    ----------
    slip_planner
        The template planner.
    trunk_inertia
        ``I_b`` [kg m^2].
    eigenvalues
        Desired closed-loop eigenvalues of the 3x3 apex-to-apex loop.
    dx_limit
        Saturation of ``|dx_u|`` [m].
    enabled
        With False, ``dx_u = 0`` (trunk control off); the LTV prediction is still logged.
    """

    def __init__(self, slip_planner: SlipStridePlanner, trunk_inertia: float,
                 eigenvalues: tuple[float, float, float], dx_limit: float,
                 enabled: bool = True) -> None:  # fmt: skip
        self.slip_planner = slip_planner
        self.trunk_inertia = trunk_inertia
        self.pid = TrunkPID(eigenvalues, trunk_inertia, dx_limit)
        self.enabled = enabled
        self.dx_u = 0.0
        self._current: SlipStride | None = None
        # The stride's apex decision: the offset and the PID's integral before it, which a
        # re-plan after it takes back (the decision is then taken again).
        self._before: tuple[float, float] | None = None

    def plan(self, m: MeasuredState) -> SlipStride:
        """The plan at a liftoff or a re-plan, or the foot-shifted plan at an apex."""
        if m.event == "replan" and self._before is not None:
            self.dx_u, self.pid.z = self._before
        if m.event != "apex" or self._current is None:
            if m.event != "replan":
                self._before = None
            self._current = self.slip_planner.plan(m, self.dx_u)
            return self._current
        cur = self._current
        th, thd = m.pitch, m.pitch_rate
        self._before = (self.dx_u, self.pid.z)
        self.dx_u = self.pid.offset(cur.step, th, thd) if self.enabled else 0.0
        model = stride_model(cur.step, self.trunk_inertia)
        pred = model.A @ np.array([th, thd]) + model.B * self.dx_u
        cmd = cur.command
        log = StrideLog(
            t_apex=cur.t0, apex=cur.step.apex, target=cur.target, pitch=th, pitch_rate=thd,
            dx_u=self.dx_u, damping=cmd.damping, touchdown_angle=cmd.touchdown_angle,
            exact=cmd.exact, predicted_next=(float(pred[0]), float(pred[1])),
            gains=tuple(float(g) for g in self.pid.last_gains),
        )  # fmt: skip
        self._current = SlipStride(cur.step, cur.t0, self.dx_u, cmd, cur.target, log)
        return self._current

    def resume(self, plan: SlipStride, t: float, state: np.ndarray, foot_x: float,
               momentum: float) -> SlipStride:  # fmt: skip
        """The stride with its stance resumed at plan time ``t`` from the measured COM
        ``state`` (``[x, y, vx, vy]``, above the believed ground), after a push
        (:func:`~runlab.slip.return_map.resume_stance`), and the foot placement of Sec.
        IV-B applied to the rest of the stance.

        The push also turned the trunk (a push at the hip has a moment about the COM), and
        the next apex decision comes too late for it (60 N s mid-stance: 1.7 rad/s, 42 deg
        at the next touchdown). So the rest of the stance is resumed over a template
        foothold moved until the stance foot ``foot_x`` [m] is ``dx`` from it, the offset
        whose moment ``dx G_y`` (Eq. 19, integrated over the rest of the stance) brings the
        measured angular momentum about the COM, ``momentum`` [kg m^2/s], to ``I_b`` times
        the trunk rate this stride's decision predicted for the next apex (the Appendix's
        ``l = I_b thdot + l_limbs``, the limbs' share left to the disturbance as there);
        ``|dx| <= dx_limit``. The whole body's momentum, not the trunk's rate: in stance
        the hip torques trade rate between the trunk and the legs, and only the ground
        force's moment changes the sum. With the trunk control off, or before the stride's
        decision, the foothold stays.
        """
        step = resume_stance(plan.step, t, state)
        log = plan.log
        if not self.enabled or log is None or log.predicted_next is None:
            return dataclasses.replace(plan, step=step)
        p = step.params
        impulse = p.mass * (step.liftoff_state[3] - state[3]) + p.mass * p.gravity * (
            step.t_liftoff - t)  # int G_y over the rest of the stance [N s]
        if not impulse > 0.0:
            return dataclasses.replace(plan, step=step)
        dx = (self.trunk_inertia * log.predicted_next[1] - momentum) / impulse
        dx = float(np.clip(dx, -self.pid.limit, self.pid.limit))
        step = resume_stance(plan.step, t, state, foot_x - dx)
        return dataclasses.replace(plan, step=step)

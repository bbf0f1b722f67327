"""Task-space SLIP embedding with a primary/secondary leg state machine (Sec. III-B).

Tasks (Eq. 14): ``w = [r_COM - r_f1; r_COM - r_f2]``, primary leg first.

- Stance: the primary (stance) leg makes the COM track the planned COM trajectory in world
  coordinates; the secondary (swing) leg mirrors the primary horizontally,
  ``w2_x = -w1_x``, and holds its foot ``clearance`` above the ground.
- Flight: the primary leg (the next stance leg) moves its foot to the plan's foot target,
  arriving at the planned touchdown time with zero horizontal ground speed and a small
  downward speed: a quintic in height, and in x a brake-hover-retract path of quintics
  relative to the ballistic COM (``SwingPath``). The secondary (just lifted) leg mirrors it
  horizontally and lifts its foot to ``clearance``.
- In stance the commanded COM acceleration keeps the implied ground force loaded while the
  template force builds up (``min_load``) and inside a friction cone (``command_friction``);
  once the unloading template force falls below ``release_load`` the leg pulls its foot off.
- Plans come from a step planner (:mod:`runlab.biped.planners`): at liftoff the next
  stride, from the measured (ballistic) state; at the apex the foot target of the
  momentum-based foot placement (Sec. IV-B). The controller only follows a
  :class:`~runlab.hybrid.StridePlan`: its COM path, event times and foot target.
- At every role or reference switch a quintic blend takes the measured task state onto the
  new reference, so commanded task states are continuous (the paper's unspecified "slight
  modification" of Eq. 14).
- Contact is taken as it comes, on ground the controller is not told about. At a touchdown
  the stance joins the plan at the plan time whose COM position is nearest the measured one
  (between the apex and mid-stance), not at the planned touchdown time, so an early or late
  touchdown starts the stance where the COM really is; the stance foot's height becomes the
  believed ground level, and the next strides are planned above it. When that level moved
  (a step), the stance is re-planned from the measured touchdown state
  (:meth:`SlipEmbeddingController._replan_stance`, ``ControllerParams.replan``). A foot that
  has not
  landed by the planned time keeps its leg vector and extends at ``land_speed``, falling
  with the body onto lower ground. Under a strict hold the landing guard
  (:mod:`runlab.biped.landing`) loads the foot across the impact.

Torques come from Khatib's operational-space law (Eqs. 12-13): the task acceleration is
affine in the torque, ``wdd = E1 S^T tau + b``, with the stance foot's constraint force
eliminated through Eq. (8); ``tau`` solves ``E1 S^T tau = wdd_des - b`` with
``wdd_des = wdd_d + K_d (wd_d - wd) + K_p (w_d - w)``.

The controller keeps no logs: it reports its decisions through the ``record`` callable that
the simulator passes to :meth:`SlipEmbeddingController.start`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from typing import Any

import numpy as np

from runlab.biped import kernel, task_law
from runlab.biped.actuators import NO_LIMITS, ActuatorParams
from runlab.biped.controller_params import ControllerParams
from runlab.biped.equations import FLIGHT, pin_all_terms
from runlab.biped.model import TH, PlanarBiped
from runlab.biped.options import Backend
from runlab.biped.planners import MeasuredState, SlipStride, ballistic
from runlab.biped.program import PROG, REF_FLIGHT, REF_STANCE, SLOT, Program
from runlab.biped.trajectories import Blend, Quintic, SwingPath
from runlab.errors import RunlabError, StepFailure
from runlab.hybrid.protocols import StepPlanner, StridePlan
from runlab.slip.options import StanceOptions
from runlab.slip.params import ApexState
from runlab.slip.return_map import simulate_step
from runlab.tslip import TslipApex
from runlab.tslip import simulate_step as tslip_step
from runlab.tslip.model import hip_state

Record = Callable[[str, Any], None]


#: The longest landing leg a settled swing path may plan, as a fraction of the leg's full
#: extension (``2 link_length``): the five-bar's knees stay 0.63 rad apart, away from the
#: singular straight leg (``ControllerParams.settle_height``).
SETTLE_EXTENSION = 0.95

#: The slowest forward ground speed a settled swing path may give the mirrored lifted foot
#: [m/s] (its offset from the COM mirrors the landing foot's): moving backward right
#: after liftoff, it met the riser of a step down it had just left.
SETTLE_LIFTED_SPEED = 0.0

class SlipEmbeddingController:
    """Primary/secondary state machine + operational-space control, following a planner.

    Parameters
    ----------
    robot
        The model the controller uses for its kinematics and dynamics (the exact plant
        model by default).
    planner
        Where the stride plans come from, e.g.
        :class:`~runlab.biped.planners.MomentumFootPlacement`.
    params
        Gains and shaping.
    dynamics
        Where the model terms come from (:class:`~runlab.biped.options.Backend`); the two
        agree to rounding.
    actuators
        The joints' torque limits the controller plans within (:mod:`runlab.biped.priority`:
        the COM task first); default none.
    """

    def __init__(
        self,
        robot: PlanarBiped,
        planner: StepPlanner,
        params: ControllerParams | None = None,
        dynamics: Backend | str = Backend.COMPILED,
        actuators: ActuatorParams | None = None,
    ) -> None:
        self.backend = Backend.parse(dynamics)
        # The model terms the law reads, as kernel.all_terms' tuple, from either backend.
        self._tab = kernel.tables(robot.params)
        self._model = self._tab if self.backend is Backend.COMPILED else robot
        self._terms = kernel.all_terms if self.backend is Backend.COMPILED else pin_all_terms
        self.robot = robot
        self.planner = planner
        self.p = params or ControllerParams()
        self.g = robot.params.gravity
        self.primary = 0
        self._record: Record = _ignore
        self._plan: StridePlan | None = None
        self._apex_pending = False
        self._td_shift = 0.0
        self._stance_foot = None
        self._lo_state = None  # (t, com, vcom) of the last liftoff / start
        self._hip_offset = np.zeros(2)  # hip minus COM at the last flight's start [m]
        self._settle_leg = SETTLE_EXTENSION * 2.0 * robot.params.link_length  # [m]
        self._foot_x = None  # SwingPath of the foot's x offset from the ballistic COM
        self._foot_x_target = 0.0
        self._foot_y = None
        self._lift = None
        self._blends: list[Blend] = []  # of the two tasks, from the last reference switch
        self._ref_kind = REF_FLIGHT
        self._program: Program | None = None  # program(), until the next decision
        self._last_reference: tuple | None = None  # (t, mode, program, COM reference)
        self._landing_force = self.p.landing_load * robot.total_mass * self.g  # [N]
        self.actuators = actuators or NO_LIMITS
        self._act = self.actuators.as_array()
        # The ground level the controller believes in [m]: the height of the last stance
        # foot, measured at its touchdown. Plans are made relative to it.
        self._ground = 0.0
        # The last touchdown's COM velocity off its plan's [m/s] (the push re-plan's trigger).
        self._last_off = 0.0
        # Whether this stance may still be re-planned on a push (task_law.replan_due): a
        # planner that resumes its stances (the momentum controller's SLIP strides).
        self._can_resume = hasattr(planner, "resume")
        self._stance_watch = False

    # ---------------------------------------------------------------- planning
    def _plan_stride(self, t: float, c: np.ndarray, cv: np.ndarray, th: float,
                     thd: float, event: str = "liftoff") -> None:  # fmt: skip
        self._lo_state = (t, c, cv)
        self._plan = self.planner.plan(MeasuredState(event, t, self._above_ground(c), cv,
                                                     th, thd))  # fmt: skip
        self._apex_pending = True

    def _ballistic(self, t: float):
        t0, c0, v0 = self._lo_state
        return ballistic(t0, c0, v0, self.g, t)

    def _fit_primary_foot(self, t: float, p0, v0, a0) -> None:
        plan = self._plan
        t_td = plan.t0 + plan.t_touchdown
        t_td = max(t_td, t + 1e-3)
        if self._foot_y is None or self._foot_y.t1 != t_td:
            self._foot_y = Quintic.fit(t, t_td, p0[1], v0[1], a0[1], self._ground,
                                       -self.p.land_speed, 0.0)  # fmt: skip
        self._fit_foot_x(t, t_td, p0[0], v0[0], a0[0])

    def _settle_time(self, t: float, t_td: float) -> float:
        """The time the foot's height path passes ``settle_height`` above the believed
        ground (``t_td`` when off, or the foot is already that low) [s]."""
        h = self._ground + self.p.settle_height
        if self.p.settle_height <= 0.0 or self._foot_y(t)[0][0] <= h:
            return t_td
        s = np.linspace(t, t_td, 129)
        y = np.array([self._foot_y(si)[0][0] for si in s])
        i = int(np.flatnonzero(y > h)[-1])  # the last sample above h (s[0] is one)
        lo, hi = s[i], s[min(i + 1, s.size - 1)]
        for _ in range(30):  # bisection on the height path's crossing of h
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self._foot_y(mid)[0][0] > h else (lo, mid)
        return lo

    def _fit_foot_x(self, t: float, t_td: float, px: float, vx: float, ax: float) -> None:
        """Horizontal foot path, as an offset from the ballistic COM (:class:`SwingPath`).

        It ends at the plan's foot target with zero ground speed. The offset is shaped
        (brake, hover, retract) so the foot does not swing far ahead of the COM mid-flight,
        where the leg (and the mirrored secondary) would reach full extension.

        With ``settle_height`` the x motion ends when the foot's height path passes that
        height above the believed ground, so the foot descends vertically onto its target
        (one moving forward as it lands meets the riser of an unforeseen step up), or
        later, as early as keeps two things: the mirrored lifted foot does not move
        backward over the ground (the offset's rate stays at most the COM's speed less
        :data:`SETTLE_LIFTED_SPEED`), since the shorter x motion swings the landing foot
        faster and the mirror swings the lifted foot back into the step it left; and the
        planned landing leg, from the hip predicted as the ballistic COM plus the offset
        measured at the flight's start, stays within :data:`SETTLE_EXTENSION` of full
        extension (at 4 m/s the last centimetres of descent take long, and a path settled
        there straightened the leg).
        """
        c0, cv0, ca0 = self._ballistic(t)
        u0, du0, ddu0 = px - c0[0], vx - cv0[0], ax - ca0[0]
        self._foot_x_target = self._plan.foot_x

        def path(t1: float) -> SwingPath:
            c1, cv1, _ = self._ballistic(t1)
            return SwingPath.fit(t, t1, u0, du0, ddu0, self._foot_x_target - c1[0], -cv1[0],
                                 self.p.swing_reach)  # fmt: skip

        def settle_ok(sp: SwingPath) -> bool:
            ts = np.linspace(sp.t0, sp.t1, 33)
            u, du = np.array([sp(si)[:2] for si in ts])[:, :, 0].T
            if du.max() > max(cv0[0] - SETTLE_LIFTED_SPEED, du0) + 1e-9:
                return False  # the mirrored lifted foot would move backward
            for si, ui in zip(ts, u, strict=True):  # the landing leg within SETTLE_EXTENSION
                c = self._ballistic(si)[0]
                d = np.array([c[0] + ui, self._foot_y(si)[0][0]]) - (c + self._hip_offset)
                if np.hypot(d[0], d[1]) > self._settle_leg:
                    return False
            return True

        lo, hi = self._settle_time(t, t_td), t_td
        if lo < hi and not settle_ok(path(lo)):
            for _ in range(20):  # the earliest end that keeps both
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if not settle_ok(path(mid)) else (lo, mid)
            lo = hi
        self._foot_x = path(lo)

    def _lift_trajectory(self, t: float, y0: float) -> Quintic:
        """Secondary foot height after liftoff: up to ``clearance`` in ``lift_time``."""
        return Quintic.fit(t, t + self.p.lift_time, y0, 0.0, self.p.lift_accel,
                           max(self._ground + self.p.clearance, y0), 0.0, 0.0)  # fmt: skip

    def _primary_foot(self, t: float):
        """The primary foot's desired position, velocity and acceleration at ``t`` in flight
        (:func:`~runlab.biped.task_law.primary_foot`, the law's own path)."""
        x, y, vx, vy, ax, ay = task_law.primary_foot(self.program(), t)
        return np.array([x, y]), np.array([vx, vy]), np.array([ax, ay])

    def _above_ground(self, c: np.ndarray) -> np.ndarray:
        """A COM position with its height above the believed ground."""
        return c - np.array([0.0, self._ground])

    def _touchdown_shift(self, t: float, com: np.ndarray) -> float:
        """Time shift of the plan at a touchdown: the plan time, between the starting apex
        and mid-stance, whose COM position is nearest the measured one ``com`` [m], so that
        an early or late touchdown joins the plan where the COM really is.

        The position, not the height alone: near the apex the height hardly changes while
        the COM moves at the running speed, so a touchdown soon after a low apex, with the
        estimate's COM a millimetre above the plan's apex, joined the plan at its apex, 5 cm
        behind the COM; the blend's pull back braked with 1 kN and spun the trunk to 2.5
        rad/s (the hardware scenario in MuJoCo, seed 3).
        """
        plan, ground = self._plan, self._ground

        def d2(tau: float) -> float:
            p = plan.com_state_at(tau)[0]
            return float((p[0] - com[0]) ** 2 + (p[1] + ground - com[1]) ** 2)

        taus = np.linspace(0.0, self._load_end(), 33)
        k = int(np.argmin([d2(tau) for tau in taus]))
        lo, hi = taus[max(k - 1, 0)], taus[min(k + 1, len(taus) - 1)]
        # Golden section on the bracket around the nearest sample, one new point a step.
        r = 0.5 * (np.sqrt(5.0) - 1.0)
        a, b = hi - r * (hi - lo), lo + r * (hi - lo)
        fa, fb = d2(a), d2(b)
        for _ in range(30):
            if fa <= fb:
                hi, b, fb = b, a, fa
                a = hi - r * (hi - lo)
                fa = d2(a)
            else:
                lo, a, fa = a, b, fb
                b = lo + r * (hi - lo)
                fb = d2(b)
        return t - plan.t0 - 0.5 * (lo + hi)

    def _touchdown_speed_error(self, cv: np.ndarray) -> float:
        """How far the measured COM velocity ``cv`` at touchdown is from the plan's [m/s]."""
        plan = self._plan
        if not hasattr(plan, "com_state_at"):
            return 0.0
        planned = plan.com_state_at(plan.t_touchdown)[1]
        return float(np.hypot(cv[0] - planned[0], cv[1] - planned[1]))

    def _replan_stance(self, t: float, q: np.ndarray, v: np.ndarray) -> None:
        """Re-plan the stance at a touchdown on ground the controller did not expect
        (:meth:`notify` calls it when the landing foot's height moved by more than
        ``replan_height``): the template's stance from the measured state. That is the
        stance from the virtual apex whose ballistic fall meets the measured COM position and
        velocity (and, for TSLIP-VPPC, the trunk's pitch and rate), with the leg's touchdown
        length as the rest length (COM to foot for the SLIP, the template's hip to foot for
        the TSLIP), the measured leg angle and the stride's damping (and VPP). The SLIP's foot
        stays the stride's ``dx_u`` behind the real one, so the stance keeps the apex
        decision's trunk action (Sec. IV-B).

        A stance that joined the old plan at the measured height would start from a COM
        ahead of or behind the plan's and with another velocity, which the task feedback
        corrects with large forces that pitch the trunk (42 deg at +-3 cm)."""
        plan = self._plan
        if not self.p.replan or not hasattr(plan, "step"):
            return
        r = self.robot
        c, cv = r.com(q), r.com_velocity(q, v)
        planned = float(plan.com_state_at(plan.t_touchdown)[0][1]) + self._ground
        late = t - (plan.t0 + plan.t_touchdown)
        if cv[1] >= 0.0:
            return
        g = plan.step.params.gravity
        foot = self._stance_foot
        x0 = float(c[0] + cv[0] * cv[1] / g)  # the virtual apex, -cv_y / g before
        height = float(c[1] - self._ground) + 0.5 * cv[1] ** 2 / g
        try:
            if isinstance(plan, SlipStride):
                # The SLIP's foot stays dx_u behind the real one (the stride's trunk action)
                rel = c - foot + np.array([plan.foot_offset, 0.0])
                length, angle = float(np.hypot(*rel)), float(np.arctan2(rel[1], -rel[0]))
                slip = dataclasses.replace(plan.step.params, rest_length=length)
                step = simulate_step(slip, ApexState(height, float(cv[0])),
                                     plan.command.damping, angle, x0=x0)  # fmt: skip
                new = dataclasses.replace(plan, step=step, t0=t - step.t_touchdown,
                                          foot_offset=float(foot[0]) - step.foot_x)  # fmt: skip
            else:  # TSLIP-VPPC: the template's hip, below the COM, touches down
                tp = plan.step.params
                th, w = float(q[TH]), float(v[TH])
                hx, hy, _, _ = hip_state(c[0], c[1], th, cv[0], cv[1], w, tp.hip_offset)
                rel = np.array([hx, hy]) - foot
                length, angle = float(np.hypot(*rel)), float(np.arctan2(rel[1], -rel[0]))
                apex = TslipApex(height, float(cv[0]), th + w * cv[1] / g, w)
                cmd = dataclasses.replace(plan.command.command(), touchdown_angle=angle)
                step = tslip_step(dataclasses.replace(tp, rest_length=length), apex, cmd,
                                  x0=x0, options=StanceOptions(allow_reversal=True))  # fmt: skip
                new = dataclasses.replace(plan, step=step, t0=t - step.t_touchdown)
        except RunlabError:
            return  # no template stance from here: keep joining the old plan
        self._plan = new
        self._td_shift = 0.0
        self._record("replan", (t, float(c[1] - planned), late))

    def _load_end(self) -> float:
        """Plan time of mid-stance [s], where the loading half of stance ends."""
        plan = self._plan
        return 0.5 * (plan.t_touchdown + plan.t_liftoff)

    def _install(self, t: float, q: np.ndarray, v: np.ndarray, kind: int) -> None:
        """Switch to the references of ``kind`` (``REF_FLIGHT``/``REF_STANCE``), with blends
        from the measured task state onto them."""
        self._ref_kind = kind
        self._blends = []
        prog = self.program()
        p, vel, _, _ = task_law.base_refs(prog, t)
        w, wd = self._task_state(q, v)
        self._blends = [Blend(t, self.p.blend_time, w[2 * i:2 * i + 2] - p[2 * i:2 * i + 2],
                              wd[2 * i:2 * i + 2] - vel[2 * i:2 * i + 2]) for i in range(2)]
        for i, blend in enumerate(self._blends):  # the program with its blends: program()'s
            _put(prog.Qc, prog.Qt, SLOT.blend + i, blend._q)
        self._program = prog

    def _task_state(self, q, v):
        r = self.robot
        legs = (self.primary, 1 - self.primary)
        c = r.com(q)
        w = np.concatenate([c - r.foot_position(q, leg) for leg in legs])
        Jw = np.vstack([r.com_jacobian(q) - r.foot_jacobian(q, leg) for leg in legs])
        return w, Jw @ v

    def _start_flight(self, t: float, q: np.ndarray, v: np.ndarray, lifted: int) -> None:
        """Plan from the flight state, aim the primary foot and lift the ``lifted`` one."""
        r = self.robot
        c = r.com(q)
        self._hip_offset = q[:2] - c
        self._plan_stride(t, c, r.com_velocity(q, v), float(q[TH]), float(v[TH]))
        f = r.foot_position(q, self.primary)
        fv = r.foot_jacobian(q, self.primary) @ v
        self._foot_y = None
        self._fit_primary_foot(t, f, fv, np.zeros(2))
        sec = r.foot_position(q, lifted)
        self._lift = self._lift_trajectory(t, sec[1])
        self._install(t, q, v, REF_FLIGHT)

    # ---------------------------------------------------------------- interface
    def start(self, t: float, q: np.ndarray, v: np.ndarray, record: Record | None = None) -> None:
        """Start in flight near an apex; ``record(kind, value)`` receives the decisions
        (``"stride"``: a :class:`~runlab.biped.planners.StrideLog` per apex,
        ``"foot_error"``: touchdown foot x minus its target [m],
        ``"touchdown_speed_error"``: the COM velocity's distance from the plan's at each
        touchdown [m/s], ``"replan_trigger"``: ``(t, why)`` of each re-plan, ``why`` one
        of ``"ground"`` and ``"speed"`` (at a touchdown), ``"flight"`` and ``"stance"``
        (:meth:`decide`), ``"stride_replan"``: the :class:`~runlab.biped.planners.StrideLog`
        of an apex decision taken again after a flight re-plan, which ``"stride"`` keeps
        one per stride)."""
        self._record = record or _ignore
        self._last_off = 0.0
        self._start_flight(t, q, v, 1 - self.primary)

    def notify(self, event: str, t: float, q: np.ndarray, v: np.ndarray, leg: int) -> None:
        """React to a contact event (``"touchdown"`` or ``"liftoff"`` of ``leg``).

        ``"apex"`` (a loop's located apex, ``leg = -1``) changes nothing: the apex decision
        (the foot placement of Sec. IV-B) is taken at the plan's apex instant, at the first
        control call after it (:meth:`decide`), so it does not depend on how a loop finds
        apexes (located in a step by runlab's plant, interpolated between ticks by MuJoCo's
        loop, or not at all).
        """
        r = self.robot
        if event == "touchdown":
            if leg != self.primary:
                self.primary = leg  # the other foot landed first: it becomes the stance leg
            self._stance_foot = r.foot_position(q, leg)
            self._stance_watch = self._can_resume
            ground, self._ground = self._ground, float(self._stance_foot[1])
            self._td_shift = self._touchdown_shift(t, r.com(q))
            # A push moves the touchdown off the plan at once; a model error, by the same
            # amount at every stride: the trigger is the change from the last touchdown's.
            off = self._touchdown_speed_error(r.com_velocity(q, v))
            jump, self._last_off = off - self._last_off, off
            self._record("touchdown_speed_error", off)
            why = ("ground" if abs(self._ground - ground) > self.p.replan_height
                   else "speed" if jump > self.p.replan_speed else None)  # fmt: skip
            if why is not None and self.p.replan:
                self._record("replan_trigger", (t, why))
                self._replan_stance(t, q, v)
            self._record("foot_error", float(self._stance_foot[0] - self._plan.foot_x))
            if self._apex_pending:  # touchdown before the apex tick: apply the apex update now
                self._apex_update(t, q, v)
            self._install(t, q, v, REF_STANCE)
        elif event == "liftoff":
            cv = r.com_velocity(q, v)
            if cv[1] <= 0.0:
                raise StepFailure("no_apex", "the COM is not rising at liftoff", time=t)
            # The just-lifted leg becomes the secondary; the swing leg becomes primary.
            self.primary = 1 - leg
            self._start_flight(t, q, v, leg)

    def _apex_decision(self, t: float, q: np.ndarray, v: np.ndarray, kind: str) -> None:
        """The planner's apex decision (foot placement, Sec. IV-B), its log recorded as
        ``kind``."""
        self._apex_pending = False
        dt = t - self._plan.t0
        # Back to the apex instant: at most one tick, or, after a flight re-plan past the
        # apex, to the new flight's virtual apex (the flight keeps the angular momentum).
        th = q[TH] - v[TH] * dt
        _, c, cv = self._lo_state
        self._plan = self.planner.plan(MeasuredState("apex", t, self._above_ground(c), cv, th,
                                                     v[TH]))  # fmt: skip
        if self._plan.log is not None:
            self._record(kind, self._plan.log)

    def _apex_update(self, t: float, q: np.ndarray, v: np.ndarray) -> None:
        """The apex decision (:meth:`_apex_decision`) and the re-aimed foot."""
        self._apex_decision(t, q, v, "stride")
        if self._stance_foot is None or t < self._plan.t0 + self._plan.t_touchdown:
            # Re-aim the primary foot from its current desired state; a plan whose
            # touchdown time moved (TSLIP-VPPC re-plans the stride) re-times the foot too.
            p, vv, a = self._primary_foot(t)
            t_td = self._plan.t0 + self._plan.t_touchdown
            if t_td != self._foot_y.t1 and t_td > t + 1e-3 and self._stance_foot is None:
                self._fit_primary_foot(t, p, vv, a)
            else:
                self._fit_foot_x(t, self._foot_y.t1, p[0], vv[0], a[0])

    def program(self) -> Program:
        """The controller's decisions as arrays, which its law reads
        (:func:`runlab.biped.task_law.torque`, in :meth:`control` or in runlab's loop).

        Returns a :class:`~runlab.biped.program.Program`: the scalars ``P`` (layout
        ``PROG``), the quintic coefficients ``Qc`` and their time intervals ``Qt`` (slots
        ``SLOT``: three swing-path segments, the foot height, the lift, the two blends), and
        the plan's dense arrays (:meth:`~runlab.biped.planners.StepStride.dense`).
        """
        P = np.zeros(PROG.size)
        Qc = np.zeros((SLOT.size, 6, 2))
        Qt = np.zeros((SLOT.size, 2))
        p = self.p
        P[PROG.kind] = self._ref_kind
        P[PROG.primary] = self.primary
        P[PROG.g], P[PROG.kp], P[PROG.kd] = self.g, p.kp, p.kd
        P[PROG.min_load] = p.min_load
        P[PROG.release] = p.release_load
        P[PROG.friction] = p.command_friction
        P[PROG.clear] = self._ground + p.clearance
        P[PROG.ground] = self._ground
        t0, c0, v0 = self._lo_state
        P[PROG.lo_t] = t0
        P[PROG.lo_c : PROG.lo_c + 2] = c0
        P[PROG.lo_v : PROG.lo_v + 2] = v0

        def put(slot, quintic):
            _put(Qc, Qt, slot, quintic)

        if self._ref_kind == REF_FLIGHT:
            segs = self._foot_x.segments
            P[PROG.nseg] = len(segs)
            for i, seg in enumerate(segs):
                put(SLOT.swing + i, seg)
            P[PROG.foot_x_t1], P[PROG.foot_x_target] = self._foot_x.t1, self._foot_x_target
            put(SLOT.foot_y, self._foot_y)
            put(SLOT.lift, self._lift)
        else:
            P[PROG.foot : PROG.foot + 2] = self._stance_foot
        for i, blend in enumerate(self._blends):
            put(SLOT.blend + i, blend._q)
        plan = self._plan
        P[PROG.plan_t0], P[PROG.td_shift] = plan.t0, self._td_shift
        P[PROG.load_end] = self._load_end()
        P[PROG.apex_pending] = self._apex_pending
        P[PROG.landing_window] = p.landing_window
        P[PROG.landing_force] = self._landing_force
        P[PROG.landing_margin] = p.landing_margin
        P[PROG.landing_lookback] = p.landing_lookback
        P[PROG.act : PROG.act + 4] = self._act
        P[PROG.land_speed] = p.land_speed
        # One stance re-plan per stance (a re-plan that failed leaves the plan as it was).
        if not p.replan:
            P[PROG.watch] = 0.0
        elif self._ref_kind == REF_FLIGHT:
            P[PROG.watch] = p.replan_speed
        else:
            P[PROG.watch] = p.replan_stance_speed if self._stance_watch else 0.0
        return task_law.program(P, Qc, Qt, plan.dense())

    def current_program(self) -> Program:
        """:meth:`program`, kept until the next decision."""
        if self._program is None:
            self._program = self.program()
        return self._program

    def planned_com_state(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The plan's COM position, velocity and acceleration at ``t`` [m, m/s, m/s^2],
        re-anchored at the touchdown and above the believed ground
        (:func:`~runlab.biped.task_law.plan_com`, what the stance law tracks)."""
        x, y, vx, vy, ax, ay = task_law.plan_com(self.current_program(), t)
        return np.array([x, y]), np.array([vx, vy]), np.array([ax, ay])

    def reference(self, t: float, mode: int) -> np.ndarray:
        """The COM position tracked at ``t`` [m]: the plan in stance, ballistic in flight
        (:func:`~runlab.biped.task_law.reference`)."""
        prog = self.current_program()
        last = self._last_reference
        if last is not None and last[0] == t and last[1] == mode and last[2] is prog:
            return last[3]  # the control call's own (the same function at the same instant)
        return task_law.reference(prog, t, mode)

    def decide(self, t: float, q: np.ndarray, v: np.ndarray, mode: int,
               terms: tuple | None = None) -> None:  # fmt: skip
        """The decision that a control call may have to make first: the apex update of the
        plan (foot placement) at the first flight call after the planned apex, and a
        re-plan when the robot has left its plan (:func:`~runlab.biped.task_law.replan_due`,
        on ``terms``, the controller model's at ``(q, v)``, computed if not given)."""
        if mode == FLIGHT and self._apex_pending and t >= self._plan.t0:
            self._stance_foot = None
            self._apex_update(t, q, v)
            self._program = None
        prog = self.current_program()
        if prog.P[PROG.watch] <= 0.0:
            return
        if terms is None:
            terms = self._terms(q, v, self._model)
        if task_law.replan_due(prog, t, v, mode, terms[4]):
            if mode == FLIGHT:
                self._flight_replan(t, q, v)
            else:
                self._stance_replan(t, q, v)
            self._program = None

    def _stance_replan(self, t: float, q: np.ndarray, v: np.ndarray) -> None:
        """Re-plan the rest of a SLIP stance from the measured state, after a push the
        controller was not told of (issue 23): the template's stance resumed there over the
        stance foot, its leg force continuous, the foot placement applied to its rest
        (:meth:`~runlab.biped.planners.MomentumFootPlacement.resume`). Tracking the old
        plan instead brakes (or drives) the COM against the push, with a force off the
        leg's line that spins the trunk (4.4 rad/s after 40 N s mid-stance). At most once
        a stance."""
        self._stance_watch = False
        plan, r = self._plan, self.robot
        c, cv = r.com(q), r.com_velocity(q, v)
        state = np.array([c[0], c[1] - self._ground, cv[0], cv[1]])
        try:
            self._plan = self.planner.resume(plan, t - plan.t0 - self._td_shift, state,
                                             float(self._stance_foot[0]),
                                             r.centroidal_angular_momentum(q, v))
        except RunlabError:
            return  # no template stance from here: keep the plan
        self._record("replan_trigger", (t, "stance"))
        self._install(t, q, v, REF_STANCE)

    def _flight_replan(self, t: float, q: np.ndarray, v: np.ndarray) -> None:
        """Re-plan in flight from the measured state, after a push the controller was not
        told of (issue 23): the stride from the measured ballistic flight, as at a liftoff
        (the same stride of the schedule); past the apex, the apex decision again at the
        new flight's (virtual) apex, with the trunk's state taken back to it; the primary
        foot re-aimed at the new foothold from its path's current state."""
        r = self.robot
        decided = not self._apex_pending
        self._record("replan_trigger", (t, "flight"))
        self._stance_foot = None
        p, vv, a = self._primary_foot(t)  # on the old flight: its path is relative to it
        c = r.com(q)
        self._hip_offset = q[:2] - c
        self._plan_stride(t, c, r.com_velocity(q, v), float(q[TH]), float(v[TH]),
                          "replan")  # fmt: skip
        if decided:
            self._apex_decision(t, q, v, "stride_replan")
        self._fit_primary_foot(t, p, vv, a)

    def control(self, t: float, q: np.ndarray, v: np.ndarray, mode: int) -> np.ndarray:
        """Joint torques ``[tau_a1, tau_b1, tau_a2, tau_b2]`` [N m] for the coming tick: the
        decision due first (:meth:`decide`), then the law
        (:func:`runlab.biped.task_law.torque`) on this controller's model terms."""
        terms = self._terms(q, v, self._model)  # the decision's and the law's
        self.decide(t, q, v, mode, terms)
        prog = self.current_program()
        try:
            tau, base = task_law.torque(prog, t, q, v, mode, terms, self._tab)
        except np.linalg.LinAlgError:
            raise StepFailure("task_singular", "the task-space matrix E1 S^T is singular",
                              time=t) from None  # fmt: skip
        # The base path is the COM reference when it is the one the mode asks for.
        if (mode != FLIGHT) == (prog.P[PROG.kind] != REF_FLIGHT):
            self._last_reference = (t, mode, prog, base)
        return tau


def _put(Qc: np.ndarray, Qt: np.ndarray, slot: int, quintic: Quintic) -> None:
    """Write ``quintic`` into the program's quintic ``slot``."""
    n = quintic.coeffs.shape[1]
    Qc[slot, :, :n] = quintic.coeffs
    Qt[slot] = quintic.t0, quintic.t1


def _ignore(kind: str, value: Any) -> None:
    """The default ``record``: decisions are not kept."""

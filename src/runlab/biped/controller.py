"""Task-space SLIP embedding with a primary/secondary leg state machine (Sec. III-B).

Tasks (Eq. 14): ``w = [r_COM - r_f1; r_COM - r_f2]``, primary leg first.

- Stance: the primary (stance) leg makes the COM track the SLIP COM trajectory in world
  coordinates; the secondary (swing) leg mirrors the primary horizontally,
  ``w2_x = -w1_x``, and holds its foot ``clearance`` above the ground.
- Flight: the primary leg (the next stance leg) moves its foot to the SLIP touchdown target,
  shifted by the trunk controller's ``dx_u``, arriving at the SLIP's touchdown time with
  zero horizontal ground speed and a small downward speed: a quintic in height, and in x a
  brake-hover-retract path of quintics relative to the ballistic COM (``SwingPath``). The
  secondary (just lifted) leg mirrors it horizontally and lifts its foot to ``clearance``.
- In stance the commanded COM acceleration keeps the implied ground force loaded while the
  SLIP force builds up (``min_load``) and inside a friction cone (``command_friction``).
- At liftoff the roles swap and the next SLIP stride is planned by ``deadbeat_step`` from the
  apex predicted from the (ballistic) liftoff state; at that apex the trunk PID gives ``dx_u``
  from the measured pitch (Sec. IV-B) and the foot target is updated.
- At every role or reference switch a quintic blend takes the measured task state onto the
  new reference, so commanded task states are continuous (the paper's unspecified "slight
  modification" of Eq. 14).

Torques come from Khatib's operational-space law (Eqs. 12-13): the task acceleration is
affine in the torque, ``wdd = E1 S^T tau + b``, with the stance foot's constraint force
eliminated through Eq. (8); ``tau`` solves ``E1 S^T tau = wdd_des - b`` with
``wdd_des = wdd_d + K_d (wd_d - wd) + K_p (w_d - w)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from runlab.biped.kernel import CompiledDynamics, osc_affine
from runlab.biped.model import TH, PlanarBiped
from runlab.biped.simulate import FLIGHT
from runlab.biped.trajectories import Blend, Quintic, SwingPath
from runlab.biped.trunk import TrunkPID, stride_model
from runlab.errors import InvalidParameter, StepFailure
from runlab.parameters import param, validate
from runlab.slip.deadbeat import deadbeat_step
from runlab.slip.options import StanceOptions
from runlab.slip.params import ApexState, SlipParams
from runlab.slip.return_map import SlipStep, simulate_step

_PLAN_OPTIONS = StanceOptions(allow_reversal=True)


def biped_slip_params(robot: PlanarBiped, stiffness: float = 25_000.0,
                      rest_length: float = 0.65) -> SlipParams:  # fmt: skip
    """The SLIP embedded in the robot: its total mass, and runlab's ``k``, ``l0`` choice.

    See :meth:`runlab.slip.SlipParams.robot` for why ``k = 25 kN/m`` and ``l0 = 0.65 m``.
    """
    return SlipParams(mass=robot.total_mass, stiffness=stiffness, rest_length=rest_length,
                      gravity=robot.params.gravity)  # fmt: skip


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
        mid-stance, so the robot lifts off with the SLIP.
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
    """

    kp: float = param(2500.0, unit="1/s^2", lo=0.0)
    kd: float = param(100.0, unit="1/s", lo=0.0)
    clearance: float = param(0.08, unit="m", lo=0.0, hi=0.5)
    lift_time: float = param(0.06, unit="s", lo=0.0, hi=1.0, lo_open=True)
    blend_time: float = param(0.04, unit="s", lo=0.0, hi=1.0, lo_open=True)
    land_speed: float = param(0.3, unit="m/s", lo=0.0, hi=5.0)
    min_load: float = param(0.02, unit="-", lo=0.0, hi=0.5)
    command_friction: float = param(0.8, unit="-", lo=0.0, lo_open=True)
    swing_reach: float = param(0.45, unit="m", lo=0.0, hi=2.0, lo_open=True)
    lift_accel: float = param(10.0, unit="m/s^2", lo=0.0, hi=200.0)
    trunk_control: bool = True
    eigenvalues: tuple[float, float, float] = (0.4, 0.45, 0.5)
    dx_limit: float = param(0.15, unit="m", lo=0.0, hi=0.5)

    def __post_init__(self) -> None:
        validate(self)
        eig = self.eigenvalues
        ok = isinstance(eig, tuple | list) and len(eig) == 3 and all(
            isinstance(x, int | float) and not isinstance(x, bool) and -1.0 < x < 1.0
            for x in eig
        )
        if not ok:
            raise InvalidParameter(
                "ControllerParams.eigenvalues", eig, "three real numbers in (-1, 1), a stable loop"
            )
        object.__setattr__(self, "eigenvalues", tuple(float(x) for x in eig))


@dataclass
class StrideLog:
    """What the controller planned and saw at one apex (stride k)."""

    t_apex: float
    apex: ApexState
    target: ApexState
    pitch: float
    pitch_rate: float
    dx_u: float
    damping: float
    touchdown_angle: float
    exact: bool
    predicted_next: tuple[float, float] | None = None  # LTV prediction of (th, thdot)
    gains: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class _Ref:
    """A reference of one task (2-vector): function of t -> (p, v, a)."""

    fn: object
    blend: Blend | None = None

    def __call__(self, t: float):
        p, v, a = self.fn(t)
        if self.blend is not None:
            bp, bv, ba = self.blend(t)
            return p + bp, v + bv, a + ba
        return p, v, a


class SlipEmbeddingController:
    """Primary/secondary state machine + operational-space control + trunk PID.

    Parameters
    ----------
    robot
        The plant model (the controller uses the exact model).
    targets
        Desired apex after each stride; the last one is held after the schedule ends.
    slip
        SLIP parameters (default :func:`biped_slip_params`).
    params
        Gains and shaping.
    dynamics
        Where the model terms come from: ``"compiled"`` (default,
        :mod:`runlab.biped.kernel`) or ``"pinocchio"`` (:meth:`PlanarBiped.terms`); the
        two agree to rounding.
    """

    def __init__(
        self,
        robot: PlanarBiped,
        targets: list[ApexState],
        slip: SlipParams | None = None,
        params: ControllerParams | None = None,
        dynamics: str = "compiled",
    ) -> None:
        if not targets:
            raise InvalidParameter("targets", "[]", "a non-empty list of ApexState")
        if dynamics == "compiled":
            self._terms = CompiledDynamics(robot.params).terms
        elif dynamics == "pinocchio":
            self._terms = robot.terms
        else:
            raise InvalidParameter("dynamics", dynamics, "'compiled' or 'pinocchio'")
        self.robot = robot
        self.targets = list(targets)
        self.slip = slip or biped_slip_params(robot)
        self.p = params or ControllerParams()
        self.pid = TrunkPID(self.p.eigenvalues, robot.params.trunk_inertia, self.p.dx_limit)
        self.primary = 0
        self.k = 0
        self.strides: list[StrideLog] = []
        self.stance_errors: list[float] = []  # |r_COM - r_SLIP| per stance tick [m]
        self.stance_error_by_stride: dict[int, list[float]] = {}
        self.foot_errors: list[float] = []  # touchdown foot x vs target [m]
        self.com_ref_log: list[tuple[float, float, float]] = []  # (t, x, y) per control call
        self._guess = None
        self._apex_pending = False
        self._plan: SlipStep | None = None
        self._plan_t0 = 0.0
        self._dx_u = 0.0
        self._td_shift = 0.0
        self._stance_foot = None
        self._lo_state = None  # (t, com, vcom) of the last liftoff / start
        self._foot_x = None  # SwingPath of the foot's x offset from the ballistic COM
        self._foot_x_target = 0.0
        self._foot_y = None
        self._lift = None
        self._refs: list[_Ref] = []
        self._slip_cache: tuple = (None, None, None, None)  # (t, plan, td_shift, state)

    # ---------------------------------------------------------------- planning
    def _target(self) -> ApexState:
        return self.targets[min(self.k, len(self.targets) - 1)]

    def _plan_stride(self, t_apex: float, x_apex: float, apex: ApexState) -> None:
        target = self._target()
        # The robot's measured apex speed can be a hair below zero when hopping in place.
        cmd = deadbeat_step(self.slip, apex, target, strict=False, guess=self._guess,
                            options=_PLAN_OPTIONS)  # fmt: skip
        self._guess = (cmd.damping, cmd.touchdown_angle)
        self._plan = simulate_step(self.slip, apex, cmd.damping, cmd.touchdown_angle, x0=x_apex,
                                   options=_PLAN_OPTIONS)  # fmt: skip
        self._plan_t0 = t_apex
        self._cmd = cmd
        self._apex_pending = True

    def _ballistic(self, t: float):
        t0, c0, v0 = self._lo_state
        s = t - t0
        g = self.slip.gravity
        p = c0 + v0 * s + np.array([0.0, -0.5 * g * s * s])
        return p, v0 + np.array([0.0, -g * s]), np.array([0.0, -g])

    def _fit_primary_foot(self, t: float, p0, v0, a0) -> None:
        plan = self._plan
        t_td = self._plan_t0 + plan.t_touchdown
        t_td = max(t_td, t + 1e-3)
        self._fit_foot_x(t, t_td, p0[0], v0[0], a0[0])
        if self._foot_y is None or self._foot_y.t1 != t_td:
            self._foot_y = Quintic.fit(t, t_td, p0[1], v0[1], a0[1], 0.0, -self.p.land_speed, 0.0)

    def _fit_foot_x(self, t: float, t_td: float, px: float, vx: float, ax: float) -> None:
        """Horizontal foot path, as an offset from the ballistic COM (:class:`SwingPath`).

        It ends at the touchdown target (``foot_x + dx_u``) with zero ground speed. The
        offset is shaped (brake, hover, retract) so the foot does not swing far ahead of the
        COM mid-flight, where the leg (and the mirrored secondary) would reach full extension.
        """
        c0, cv0, ca0 = self._ballistic(t)
        c1, cv1, _ = self._ballistic(t_td)
        self._foot_x_target = self._plan.foot_x + self._dx_u
        self._foot_x = SwingPath.fit(t, t_td, px - c0[0], vx - cv0[0], ax - ca0[0],
                                     self._foot_x_target - c1[0], -cv1[0],
                                     self.p.swing_reach)  # fmt: skip

    def _lift_trajectory(self, t: float, y0: float) -> Quintic:
        """Secondary foot height after liftoff: up to ``clearance`` in ``lift_time``."""
        return Quintic.fit(t, t + self.p.lift_time, y0, 0.0, self.p.lift_accel,
                           max(self.p.clearance, y0), 0.0, 0.0)  # fmt: skip

    def _primary_foot(self, t):
        py, vy, ay = self._foot_y(t)
        if t >= self._foot_x.t1:  # late touchdown: hold the target in the world
            return (np.array([self._foot_x_target, py[0]]), np.array([0.0, vy[0]]),
                    np.array([0.0, ay[0]]))  # fmt: skip
        u, du, ddu = self._foot_x(t)
        c, cv, ca = self._ballistic(t)
        return (np.array([c[0] + u[0], py[0]]), np.array([cv[0] + du[0], vy[0]]),
                np.array([ca[0] + ddu[0], ay[0]]))  # fmt: skip

    # ---------------------------------------------------------------- references
    def _flight_refs(self):
        def primary(t):
            c, cv, ca = self._ballistic(t)
            f, fv, fa = self._primary_foot(t)
            return c - f, cv - fv, ca - fa

        def secondary(t):
            w, wv, wa = primary(t)
            c, cv, ca = self._ballistic(t)
            h, hv, ha = self._lift(t)
            return (np.array([-w[0], c[1] - h[0]]), np.array([-wv[0], cv[1] - hv[0]]),
                    np.array([-wa[0], ca[1] - ha[0]]))  # fmt: skip

        return primary, secondary

    def _plan_time(self, t: float) -> float:
        """Time in the planned SLIP step, re-anchored to the actual touchdown."""
        return t - self._plan_t0 - self._td_shift

    def _slip_com(self, t):
        # The stance references and the log ask for the same instant several times a tick.
        t0, plan, shift, state = self._slip_cache
        if not (t0 == t and plan is self._plan and shift == self._td_shift):
            state = self._plan.com_state_at(self._plan_time(t))
            self._slip_cache = (t, self._plan, self._td_shift, state)
        return state

    def _loading(self, t: float) -> bool:
        """In the first half of the planned SLIP stance."""
        plan = self._plan
        return self._plan_time(t) < 0.5 * (plan.t_touchdown + plan.t_liftoff)

    def _stance_refs(self):
        foot = self._stance_foot
        clear = self.p.clearance

        def primary(t):
            c, cv, ca = self._slip_com(t)
            return c - foot, cv, ca

        def secondary(t):
            c, cv, ca = self._slip_com(t)
            return (np.array([-(c[0] - foot[0]), c[1] - clear]), np.array([-cv[0], cv[1]]),
                    np.array([-ca[0], ca[1]]))  # fmt: skip

        return primary, secondary

    def _install(self, t, q, v, fns) -> None:
        """New references with blends from the measured task state."""
        w, wd = self._task_state(q, v)
        self._refs = []
        for i, fn in enumerate(fns):
            p, vel, _ = fn(t)
            blend = Blend(t, self.p.blend_time, w[2 * i:2 * i + 2] - p, wd[2 * i:2 * i + 2] - vel)
            self._refs.append(_Ref(fn, blend))

    def _task_state(self, q, v):
        r = self.robot
        legs = (self.primary, 1 - self.primary)
        c = r.com(q)
        w = np.concatenate([c - r.foot_position(q, leg) for leg in legs])
        Jw = np.vstack([r.com_jacobian(q) - r.foot_jacobian(q, leg) for leg in legs])
        return w, Jw @ v

    # ---------------------------------------------------------------- interface
    def start(self, t: float, q: np.ndarray, v: np.ndarray) -> None:
        """Start at an apex (flight, COM vertical velocity ~0)."""
        r = self.robot
        c, cv = r.com(q), r.com_velocity(q, v)
        self._lo_state = (t, c, cv)
        g = self.slip.gravity
        t_ap = t + cv[1] / g
        apex_c, _, _ = self._ballistic(t_ap)
        self._plan_stride(t_ap, apex_c[0], ApexState(apex_c[1], cv[0]))
        f = r.foot_position(q, self.primary)
        fv = r.foot_jacobian(q, self.primary) @ v
        self._foot_y = None
        self._fit_primary_foot(t, f, fv, np.zeros(2))
        sec = r.foot_position(q, 1 - self.primary)
        self._lift = self._lift_trajectory(t, sec[1])
        self._install(t, q, v, self._flight_refs())

    def notify(self, event: str, t: float, q: np.ndarray, v: np.ndarray, leg: int) -> None:
        r = self.robot
        if event == "touchdown":
            if leg != self.primary:
                self.primary = leg  # the other foot landed first: it becomes the stance leg
            self._stance_foot = r.foot_position(q, leg)
            planned = self._plan_t0 + self._plan.t_touchdown
            self._td_shift = t - planned
            x_target = self._plan.foot_x + self._dx_u
            self.foot_errors.append(float(self._stance_foot[0] - x_target))
            if self._apex_pending:  # touchdown before the apex tick: apply the apex update now
                self._apex_update(t, q, v)
            self._install(t, q, v, self._stance_refs())
            self.stance_error_by_stride[self.k] = []
        elif event == "liftoff":
            c, cv = r.com(q), r.com_velocity(q, v)
            if cv[1] <= 0.0:
                raise StepFailure("no_apex", "the COM is not rising at liftoff", time=t)
            self.k += 1
            self._lo_state = (t, c, cv)
            g = self.slip.gravity
            t_ap = t + cv[1] / g
            apex_c, _, _ = self._ballistic(t_ap)
            # The just-lifted leg becomes the secondary; the swing leg becomes primary.
            self.primary = 1 - leg
            self._plan_stride(t_ap, apex_c[0], ApexState(apex_c[1], cv[0]))
            f = r.foot_position(q, self.primary)
            fv = r.foot_jacobian(q, self.primary) @ v
            self._foot_y = None
            self._fit_primary_foot(t, f, fv, np.zeros(2))
            sec = r.foot_position(q, leg)
            self._lift = self._lift_trajectory(t, sec[1])
            self._install(t, q, v, self._flight_refs())

    def _apex_update(self, t: float, q: np.ndarray, v: np.ndarray) -> None:
        """Trunk PID at apex k (Sec. IV-B): new ``dx_u`` and foot target."""
        self._apex_pending = False
        dt = t - self._plan_t0
        th = q[TH] - v[TH] * dt  # back to the apex instant (at most one tick)
        thd = v[TH]
        plan, cmd = self._plan, self._cmd
        if self.p.trunk_control:
            self._dx_u = self.pid.offset(plan, th, thd)
        else:
            self._dx_u = 0.0
        model = stride_model(plan, self.robot.params.trunk_inertia)
        pred = model.A @ np.array([th, thd]) + model.B * self._dx_u
        self.strides.append(StrideLog(
            t_apex=self._plan_t0, apex=plan.apex, target=self._target(), pitch=th,
            pitch_rate=thd, dx_u=self._dx_u, damping=cmd.damping,
            touchdown_angle=cmd.touchdown_angle, exact=cmd.exact,
            predicted_next=(float(pred[0]), float(pred[1])),
            gains=tuple(float(g) for g in self.pid.last_gains),
        ))  # fmt: skip
        if self._stance_foot is None or t < self._plan_t0 + self._plan.t_touchdown:
            # Re-aim the primary foot from its current desired state.
            p, vv, a = self._primary_foot(t)
            self._fit_foot_x(t, self._foot_x.t1, p[0], vv[0], a[0])

    def control(self, t: float, q: np.ndarray, v: np.ndarray, mode: int) -> np.ndarray:
        """Joint torques ``[tau_a1, tau_b1, tau_a2, tau_b2]`` [N m] for the coming tick."""
        if mode == FLIGHT and self._apex_pending and t >= self._plan_t0:
            self._stance_foot = None
            self._apex_update(t, q, v)
        T = self._terms(q, v)
        legs = (self.primary, 1 - self.primary)
        Jf_all, dJf_all = T["Jfeet"], T["dJfeet_v"]
        Jw = np.vstack([T["Jcom"] - Jf_all[leg] for leg in legs])
        dJw_v = np.concatenate([T["dJcom_v"] - dJf_all[leg] for leg in legs])
        w = np.concatenate([T["com"] - T["feet"][leg] for leg in legs])
        wd = Jw @ v
        A, b = osc_affine(T["M"], T["h"], Jw, dJw_v, Jf_all, dJf_all, mode)
        # The COM reference: the SLIP stance in stance, the ballistic path from liftoff in flight.
        c_ref = self._slip_com(t)[0] if mode != FLIGHT else self._ballistic(t)[0]
        self.com_ref_log.append((t, float(c_ref[0]), float(c_ref[1])))
        if mode != FLIGHT:
            err = float(np.linalg.norm(T["com"] - c_ref))
            self.stance_errors.append(err)
            self.stance_error_by_stride.setdefault(self.k, []).append(err)
        ref = np.empty(4)
        ref_v = np.empty(4)
        ref_a = np.empty(4)
        for i, r in enumerate(self._refs):
            p, vv, a = r(t)
            ref[2 * i:2 * i + 2], ref_v[2 * i:2 * i + 2], ref_a[2 * i:2 * i + 2] = p, vv, a
        wdd = ref_a + self.p.kd * (ref_v - wd) + self.p.kp * (ref - w)
        if mode != FLIGHT:
            # lambda = m (r_COM'' + g) with the stance foot fixed (w1 = r_COM - r_f1).
            g = self.slip.gravity
            if self._loading(t):
                wdd[1] = max(wdd[1], -g * (1.0 - self.p.min_load))
            limit = self.p.command_friction * max(wdd[1] + g, 0.0)
            wdd[0] = min(max(wdd[0], -limit), limit)
        try:
            return np.linalg.solve(A, wdd - b)
        except np.linalg.LinAlgError:
            raise StepFailure("task_singular", "the task-space matrix E1 S^T is singular",
                              time=t) from None  # fmt: skip


def initial_state(robot: PlanarBiped, apex: ApexState, clearance: float = 0.08,
                  leg_length: float | None = None) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """An apex state: trunk upright, COM at the apex, feet below the hip.

    The primary leg (0) is at the touchdown length; the secondary (1) is lifted so that its
    foot is ``clearance`` above the ground at most.
    """
    from runlab.biped.model import A1, A2, B1, B2

    dl = robot.params.link_length
    L = leg_length if leg_length is not None else 0.5
    q = np.zeros(7)
    q[1] = 1.0
    phi = math.acos(L / (2 * dl))
    q[A1], q[B1] = -math.pi / 2 + phi, -math.pi / 2 - phi
    q[A2], q[B2] = q[A1], q[B1]
    # Place the COM at the apex height.
    com = robot.com(q)
    q[1] += apex.height - com[1]
    q[0] -= com[0]
    # Secondary foot no lower than the primary (shorten it if needed).
    v = np.zeros(7)
    v[0] = apex.speed
    for leg in (0, 1):
        if robot.foot_position(q, leg)[1] <= 0.01:
            raise InvalidParameter(
                "apex.height", apex.height, "high enough that the feet clear the ground at the apex"
            )
    return q, v

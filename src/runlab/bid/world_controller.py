"""The BID controller of :mod:`runlab.bid.world`: per-stance floors, targeted footholds and
a known external force around the compiled planner (:func:`runlab.bid.planner.preview_general`).

It runs :mod:`runlab.bid.controller`'s kernels (the planner, the swing reference, the
leg-force command of Eqs. 28 and 1 less ``f_hat``, the stance feedback) and adds the
footholds :class:`runlab.bid.world.WorldOptions` asks for beyond the flat floor; the Python
loop of :mod:`runlab.bid.world` drives it (on the flat floor with the paper's feet the
compiled loop runs :class:`runlab.bid.controller.BIDController` instead).

Footholds are chosen in flight only, by re-planning the CoM targets (the foot targets follow
them): on stepping stones the foot target after next goes to its stone's centre; on a known
map the coming target is held on its planned floor, away from its edges. At touchdown the
stance is planned around the foot where it landed (beyond the paper's flat floor, where the
foot is put at the plan's mean CMP): a foothold is never moved there.
"""

from __future__ import annotations

import numpy as np

from runlab.bid.controller import commanded_leg_force, feedback_force
from runlab.bid.flight import touchdown_height
from runlab.bid.params import BIDParams
from runlab.bid.planner import (
    PV_DT_TD1,
    PV_FOOT1,
    PV_FOOT2,
    PV_PX1,
    PV_PY1,
    PV_PZ1,
    PV_SIZE,
    PV_T_TD2,
    PV_TARGET2,
    PV_TARGET3,
    Accel,
    Command,
    CoMState,
    Floors,
    Targets,
    gait,
    preview_general,
)
from runlab.bid.swing import swing_reference

#: How far from a known floor's edges [m] a coming foot target is held.
FLOOR_INSET = 0.02


class WorldController:
    """The BID controller with per-stance floors, targeted footholds and a force estimate.

    Parameters
    ----------
    p
        Design parameters.
    o
        :class:`runlab.bid.world.WorldOptions`.
    terrain
        The ground the controller plans on (the real one on a known map).
    leg
        The first stance leg.
    """

    def __init__(self, p: BIDParams, o, terrain, leg: int) -> None:
        self.p, self.o, self.terrain = p, o, terrain
        self.pv = np.zeros(PV_SIZE)
        self.gait = gait(p)  # the planner's fixed parameters
        self.leg = leg  # stance leg in stance, next stance leg in flight
        self.stance = False
        self.k = 0  # index of the next (or current) stance
        self.ts = 0.0
        self.plan = np.zeros(17)
        self.foot = np.zeros(3)
        self.floor = p.z_floor  # floor under the current stance
        self.belief = p.z_floor  # believed ground (unforeseen terrain)
        self.feet = np.zeros((2, 3))
        self.liftoff = np.zeros((2, 3))
        self.t_liftoff = np.zeros(2)
        self.target = np.zeros((2, 3))  # foot targets (x, y) on their planned floors (z)
        self.t_arrive = np.zeros(2)
        self.f_hat = np.zeros(3)
        self.tick = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        self.held = 0  # flight ticks whose coming foot target was held on its floor
        self.next_floor = None  # known map: the floor of the coming landing
        self.held_feedback = np.zeros(3)  # stance feedback of the last tick [N]

    # ---------------------------------------------------------------- planning
    def floors(self) -> tuple[float, float, float]:
        """Floors under stance 1, stance 2 and at TD3, as the controller knows them."""
        o = self.o
        if o.stones is not None:
            st = o.stones
            return tuple(st.planned(self.k + j).height for j in range(3))
        if not o.known:
            return self.belief, self.belief, self.belief
        t = self.terrain
        leg, other = self.leg, 1 - self.leg
        t3 = self.pv[PV_TARGET3 : PV_TARGET3 + 2]
        # The coming landing's floor was chosen when the last stance was planned (held for
        # the flight: a target that drifts over an edge late must not switch it).
        z1 = self.next_floor if self.next_floor is not None else t.height_at(*self.target[leg, :2])
        if self.stance:
            z1 = self.floor
        return z1, t.height_at(*self.target[other, :2]), t.height_at(t3[0], t3[1])

    def _run(self, s, t, at_td, zf, targets=None) -> int:
        a = self.f_hat / self.p.m
        t0, nx, ny, vx, vy, phi, yaw = self.tick
        kk = t - t0
        side = 1.0 if self.leg == 0 else -1.0
        exp = targets is not None
        tx2, ty2, tx3, ty3 = targets if exp else (0.0, 0.0, 0.0, 0.0)
        return preview_general(
            CoMState(t, s[0], s[1], s[2], s[3], s[4], s[5], at_td),
            Command(nx + vx * kk, ny + vy * kk, vx, vy, phi + yaw * kk, yaw, side), self.gait,
            Floors(zf[0], zf[1], zf[2]), Accel(a[0], a[1], a[2]),
            Targets(exp, tx2, ty2, tx3, ty3), self.pv,
        )  # fmt: skip

    def plan_from(self, s, t, at_td, zf, foot1=None, stones=None) -> int:
        """Preview from state ``s`` on floors ``zf``; then re-target (the feet are affine in
        the CoM targets at TD2 and TD3, so two extra plans give exact slopes):

        - ``foot1`` [m] (2,): the CoM target at TD2 puts stance 1's mean CMP there;
        - ``stones`` ``(S0, S1, S2)`` [m] (2,) each: stance 1's stone and the next two. The
          CoM target at TD3 repeats the CoM-to-foot offset for the stone after: scaled by
          the step-length ratio ``(S2 - S1) / (S1 - S0)`` along x, mirrored along y (the CoM
          sways from foot to foot). Without ``foot1`` the target at TD2 then puts stance 2's
          foot target on ``S1``, and stance 1's foot is where its plan puts it (on its
          stone when the steps before went to plan). Holding stance 1's foot as well leaves
          the CoM no freedom: its pendulum-like motion between fixed footholds grows from
          step to step (measured: a foot held on its stone's edge stays there and the run
          diverges), so a coming foot that would leave its stone does, and the run fails.
        """
        status = self._run(s, t, at_td, zf)
        if status or (foot1 is None and stones is None):
            return status
        pv = self.pv
        base = np.array([pv[PV_TARGET2], pv[PV_TARGET2 + 1], pv[PV_TARGET3], pv[PV_TARGET3 + 1]])
        f0 = pv[PV_FOOT1 : PV_FOOT1 + 4].copy()
        slopes = []
        for d in ((1.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 1.0)):
            status = self._run(s, t, at_td, zf, tuple(base + np.array(d)))
            if status:
                return status
            slopes.append(pv[PV_FOOT1 : PV_FOOT1 + 4] - f0)
        d2, d3 = slopes  # feet (x1, y1, x2, y2) per metre of TD2 target, of TD3 target
        t2, t3 = base[:2].copy(), base[2:].copy()
        if stones is not None:
            s0, s1, s2 = (np.asarray(v) for v in stones)
            # t3 = c + sig t2: the CoM-to-foot offset at the next touchdown scaled with the
            # step length along x (a longer step is a faster one), mirrored sideways (the CoM
            # sways between the feet)
            r = (s2[0] - s1[0]) / (s1[0] - s0[0]) if abs(s1[0] - s0[0]) > 1e-6 else 1.0
            sig = np.array([r, -1.0])
            c = s2 - sig * s1
        if foot1 is not None:
            t2 = base[:2] + (np.asarray(foot1) - f0[:2]) / d2[:2]
            if stones is not None:
                t3 = c + sig * t2
        else:
            t2 = (s1 - f0[2:] + d2[2:] * base[:2] - d3[2:] * (c - base[2:])) / (
                d2[2:] + sig * d3[2:])  # fmt: skip
            t3 = c + sig * t2
        return self._run(s, t, at_td, zf, (t2[0], t2[1], t3[0], t3[1]))

    def _stones(self):
        st = self.o.stones
        return tuple((st.planned(self.k + j).x, st.planned(self.k + j).y) for j in range(3))

    def _held_on_floor(self, f, floor):
        """``f`` (2,) [m] held on the known ground of height ``floor``, ``FLOOR_INSET`` from
        its edges, or None when it is there already (or the map cannot say)."""
        project = getattr(self.terrain, "project", None)
        if project is None:
            return None
        if (abs(self.terrain.height_at(f[0], f[1]) - floor) <= 1e-12
                and self.terrain.margin(f[0], f[1]) >= FLOOR_INSET):  # fmt: skip
            return None
        g = project(f[0], f[1], floor, FLOOR_INSET)
        return None if np.allclose(g, f[:2], atol=0.0) else g

    def preview(self, s, t, at_td):
        """Plan with this controller's floors and footholds; returns ``(status, floors)``.

        On a known map the floors are looked up at the previewed feet, which depend on the
        floors: re-planned until they agree (at most four plans). The coming foot target is
        then held on its floor (a re-plan of the swing, in flight)."""
        o = self.o
        zf = self.floors()
        pv = self.pv
        if o.stones is not None:  # the foot after next on its stone; the coming one free
            return self.plan_from(s, t, at_td, zf, stones=self._stones()), zf
        for _ in range(4):
            status = self.plan_from(s, t, at_td, zf)
            if status or not o.known:
                return status, zf
            self._set_targets(t)
            new = self.floors()
            if new == zf:
                break
            zf = new
        on = self._held_on_floor(pv[PV_FOOT1 : PV_FOOT1 + 2], zf[0])
        if on is not None:
            self.held += 1
            status = self.plan_from(s, t, at_td, zf, foot1=on)
        return status, zf

    def _set_targets(self, t) -> None:
        pv, leg, other = self.pv, self.leg, 1 - self.leg
        self.target[leg, :2] = pv[PV_FOOT1 : PV_FOOT1 + 2]
        self.target[other, :2] = pv[PV_FOOT2 : PV_FOOT2 + 2]
        self.t_arrive[leg] = t + pv[PV_DT_TD1]
        self.t_arrive[other] = pv[PV_T_TD2]

    # ---------------------------------------------------------------- state machine
    def control(self, t, s, tick) -> int:
        """A control tick at ``t``: re-plan in flight (the foot targets move)."""
        self.tick = (t, *tick)
        if self.stance:
            return 0
        status, zf = self.preview(s, t, False)
        if status:
            return status
        self._set_targets(t)
        self.target[self.leg, 2] = zf[0]
        self.target[1 - self.leg, 2] = zf[1]
        return 0

    def swing(self, t) -> None:
        """The paper's swing feet at ``t``: each swing foot at its reference
        (:func:`runlab.bid.swing.swing_reference`) on the flat floor."""
        for i in range(2):
            if self.stance and i == self.leg:
                continue
            self.feet[i] = swing_reference(self.liftoff[i, 0], self.liftoff[i, 1],
                                           self.t_liftoff[i], self.target[i, 0],
                                           self.target[i, 1], self.t_arrive[i], t,
                                           self.p.z_floor)  # fmt: skip

    def guard(self, s) -> float:
        """Touchdown height [m] of the flight guard (Eq. 7 on stance 1's floor)."""
        p = self.p
        zf = self.target[self.leg, 2]
        ge = p.g - self.f_hat[2] / p.m
        return zf + touchdown_height(s[2], s[5], zf, p.dz_TD, p.d_apex_TD_min, ge)

    def touchdown(self, t, s, floor, foot_xy=None) -> int:
        """Start stance at ``t``, state ``s``, on ``floor`` [m]. ``foot_xy`` [m]: where the
        foot landed, and the stance is planned around it (on stones, stance 2's foot target
        on the next stone as well); None: the paper's foot, put at the plan's mean CMP."""
        o = self.o
        if o.stones is None and not o.known:
            self.belief = floor
        zf = self.floors() if o.known else (floor, floor, floor)
        zf = (floor, zf[1], zf[2])
        stones = self._stones() if o.stones is not None else None
        status = self.plan_from(s, t, True, zf, foot1=foot_xy, stones=stones)
        if status:
            return status
        if o.known and o.stones is None:
            self.next_floor = self.floors()[1]
        pv = self.pv
        self.plan[0:5] = pv[PV_PZ1 : PV_PZ1 + 5]
        self.plan[5:11] = pv[PV_PX1 : PV_PX1 + 6]
        self.plan[11:17] = pv[PV_PY1 : PV_PY1 + 6]
        f = pv[PV_FOOT1 : PV_FOOT1 + 2] if foot_xy is None else foot_xy
        self.foot[:] = (f[0], f[1], floor)
        self.floor = floor
        other = 1 - self.leg
        self.target[other, :2] = pv[PV_FOOT2 : PV_FOOT2 + 2]
        self.target[other, 2] = zf[1]
        self.t_arrive[other] = pv[PV_T_TD2]
        self.feet[self.leg] = self.foot
        self.stance = True
        self.ts = 0.0
        return 0

    def leg_force(self, ts) -> np.ndarray:
        """Commanded leg force [N] (:func:`runlab.bid.controller.commanded_leg_force`: Eq. 28
        with (1), less the known force ``f_hat``) plus the held stance feedback."""
        pl = self.plan
        return np.array(commanded_leg_force(ts, pl[0:5], pl[5:11], pl[11:17], self.p.m, self.p.g,
                                            self.f_hat, self.held_feedback))  # fmt: skip

    def feedback(self, ts, s) -> np.ndarray:
        """Stance feedback [N] at stance time ``ts`` from the measured state ``s`` (6,)
        (:func:`runlab.bid.controller.feedback_force` with ``WorldOptions.stance_gains``)."""
        kp, kd = self.o.stance_gains
        pl = self.plan
        return np.array(feedback_force(ts, pl[0:5], pl[5:11], pl[11:17], s, self.p.m, kp, kd))

    def advance(self, t, h) -> bool:
        """Advance the stance timer; take off at ``T_s``."""
        self.ts += h
        if not self.ts >= self.p.T_s - 1e-12:
            return False
        self.liftoff[self.leg] = self.foot
        self.t_liftoff[self.leg] = t
        self.leg = 1 - self.leg
        self.stance = False
        self.k += 1
        return True

"""The biped on a second physics engine: MuJoCo, driven by runlab's controllers at 1 kHz.

:class:`MujocoBiped` loads the MJCF of :mod:`runlab.biped.mjcf` and maps between MuJoCo's
11 tree coordinates and runlab's 7 (:func:`coordinate_map`: ``qpos = G q``, the knees
following the parallelogram). :func:`simulate_mujoco` is the closed loop: at every tick it
reads the state and the contacts from MuJoCo, tells the controller of touchdowns and
liftoffs, holds the controller's torque on the four hip motors for ``dt`` (a strict
zero-order hold; contact is only seen at ticks) and steps MuJoCo ``dt / timestep`` times.
It returns the same :class:`~runlab.biped.simulate.BipedResult` as runlab's plant.

What differs from runlab's plant, by construction:

- contact is soft: a foot sinks into the ground under load (``max_penetration``), an
  impact takes a few milliseconds instead of an instant (Eq. 10's plastic impulse), and
  friction is Coulomb's with slip (``max_constraint_drift`` is the stance foot's slip);
- the parallelogram is closed by a soft equality constraint (``max_loop_error``);
- contact events are seen at the next tick (no event location inside a tick), through a
  debounced foot switch (:class:`~runlab.biped.mjcf.MujocoParams`);
- in stance the controller sees the velocity projected onto the stance constraint
  (``contact_aided``, default on), ``v - M^-1 J^T (J M^-1 J^T)^-1 J v``: the estimate of
  a robot whose stance foot is taken as fixed (leg odometry). MuJoCo's soft impact takes
  milliseconds, so right after a touchdown the measured foot still moves; without the
  projection the task-space feedback reacts to that motion and the robot falls within a
  stride (measured: 2 m/s, first stride);
- a push (``SimOptions.push_impulse``) is a force pulse on the hip over one tick, not an
  impulse.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np

from runlab.biped.coordinates import A1, A2, B1, B2, NQ, TH, X, Y
from runlab.biped.dynamics import FLIGHT, BipedDynamics
from runlab.biped.mjcf import JOINTS, MujocoParams, mjcf_xml
from runlab.biped.model import LEG_JOINTS, PlanarBiped, check_state
from runlab.biped.options import SimOptions
from runlab.biped.params import BipedParams
from runlab.biped.result import (
    ControlLog,
    checked_torque,
    finish,
    new_result,
    pose_failure,
    start_state,
)
from runlab.biped.sensing import Sensing
from runlab.errors import InvalidParameter, StepFailure
from runlab.hybrid.failure import Failure
from runlab.hybrid.protocols import Controller

#: runlab's coordinate of each MuJoCo joint that is one of them (the knees are not).
_OWN = {"x": X, "z": Y, "pitch": TH, "a1": A1, "b1": B1, "a2": A2, "b2": B2}


#: MuJoCo's warnings (its C code would print them on stdout, into a ``--json`` output),
#: counted by message; :func:`simulate_mujoco` records a run's own.
WARNINGS: Counter[str] = Counter()


def _warn(message: str) -> None:
    WARNINGS[message.strip()] += 1


def _mujoco():
    import mujoco

    if mujoco.get_mju_user_warning() is not _warn:
        mujoco.set_mju_user_warning(_warn)
    return mujoco


def coordinate_map(model: Any) -> np.ndarray:
    """``G`` (11, 7) with MuJoCo's ``qpos = G q`` (and ``qvel = G v``) for runlab's ``q``.

    The knee of link A turns by ``b - a`` relative to A, the knee of B by ``a - b``
    (:mod:`runlab.biped.model`); MuJoCo's joint order is read from the model.
    """
    G = np.zeros((model.nq, NQ))
    adr = {n: int(model.joint(n).qposadr[0]) for n in JOINTS}
    for name, col in _OWN.items():
        G[adr[name], col] = 1.0
    for i, (ia, ib) in enumerate(LEG_JOINTS, start=1):
        G[adr[f"knee_a{i}"], ib], G[adr[f"knee_a{i}"], ia] = 1.0, -1.0
        G[adr[f"knee_b{i}"], ia], G[adr[f"knee_b{i}"], ib] = 1.0, -1.0
    return G


class MujocoBiped:
    """The biped as a MuJoCo model, in runlab's coordinates.

    Parameters
    ----------
    params
        Masses and lengths (default the paper's).
    settings
        MuJoCo's time step, integrator and contact settings.
    friction
        Foot-ground friction coefficient [-].
    ground_step
        ``(x_step, height)`` of an unforeseen ground step [m]; (0, 0): flat.

    Attributes
    ----------
    model, data
        MuJoCo's ``MjModel`` and ``MjData``.
    G : ndarray (11, 7)
        The coordinate map (:func:`coordinate_map`).
    xml : str
        The MJCF it was built from.
    """

    def __init__(self, params: BipedParams | None = None, settings: MujocoParams | None = None,
                 *, friction: float = 1.0, ground_step: tuple[float, float] = (0.0, 0.0),
                 ) -> None:  # fmt: skip
        mj = _mujoco()
        self.params = params or BipedParams()
        self.settings = settings or MujocoParams()
        self.xml = mjcf_xml(self.params, self.settings, friction=friction,
                            ground_step=ground_step)  # fmt: skip
        self.model = mj.MjModel.from_xml_string(self.xml)
        self.data = mj.MjData(self.model)
        self.G = coordinate_map(self.model)
        self._own = np.array([int(self.model.joint(n).qposadr[0]) for n in
                              ("x", "z", "pitch", "a1", "b1", "a2", "b2")])  # fmt: skip
        self._feet = [int(self.model.geom(f"foot{i}").id) for i in (1, 2)]
        site = self.model.site
        self._sites = [(int(site(f"foot_a{i}").id), int(site(f"foot_b{i}").id)) for i in (1, 2)]
        self._x_dof = int(self.model.joint("x").dofadr[0])
        self._force6 = np.zeros(6)

    # ----------------------------------------------------------------- coordinates
    def to_mujoco(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo's ``qpos, qvel`` (11,) of runlab's state (the loop closed)."""
        return self.G @ q, self.G @ v

    def from_mujoco(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """runlab's ``q, v`` (7,): the root and the four hip joints (the knees follow)."""
        return qpos[self._own].copy(), qvel[self._own].copy()

    def set_state(self, q: np.ndarray, v: np.ndarray) -> None:
        """Put MuJoCo in runlab's state ``(q, v)`` and recompute its derived quantities."""
        q, v = check_state("q", q), check_state("v", v)
        self.data.qpos[:], self.data.qvel[:] = self.to_mujoco(q, v)
        _mujoco().mj_forward(self.model, self.data)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """runlab's ``q, v`` now."""
        return self.from_mujoco(self.data.qpos, self.data.qvel)

    # ----------------------------------------------------------------- dynamics
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """MuJoCo's mass matrix mapped to runlab's coordinates, ``G^T M_mj G`` (7, 7)."""
        mj = _mujoco()
        self.set_state(q, np.zeros(NQ))
        M = np.zeros((self.model.nv, self.model.nv))
        try:
            mj.mj_fullM(self.model, self.data, M)  # MuJoCo >= 3.3
        except TypeError:
            mj.mj_fullM(self.model, M, self.data.qM)
        return self.G.T @ M @ self.G

    def bias_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """MuJoCo's ``qfrc_bias`` (Coriolis, centrifugal, gravity) in runlab's coordinates,
        ``G^T qfrc_bias`` (7,) [N, N m]."""
        self.set_state(q, v)
        return self.G.T @ self.data.qfrc_bias

    def loop_error(self) -> float:
        """Largest distance between the two lower links' ends of a leg now [m]."""
        x = self.data.site_xpos
        return max(float(np.linalg.norm(x[a] - x[b])) for a, b in self._sites)

    def feet(self) -> np.ndarray:
        """Foot positions (2, 2) in runlab's plane (x, height) [m]."""
        x = self.data.site_xpos
        return np.array([[x[a][0], x[a][2]] for a, _ in self._sites])

    def contacts(self) -> tuple[np.ndarray, np.ndarray, float]:
        """Each foot's ground force (2, 2) [N] in the plane (zero without contact), and the
        deepest penetration [m] of a loaded foot."""
        mj = _mujoco()
        force = np.zeros((2, 2))
        depth = 0.0
        d = self.data
        for k in range(d.ncon):
            c = d.contact[k]
            for leg, g in enumerate(self._feet):
                if g in (c.geom1, c.geom2):
                    mj.mj_contactForce(self.model, d, k, self._force6)
                    # Contact frame: rows of c.frame are the normal and two tangents; the
                    # force acts on geom2 (the foot when the foot is geom2).
                    f = self._force6[:3] @ c.frame.reshape(3, 3)
                    sign = 1.0 if c.geom2 == g else -1.0
                    force[leg] += sign * f[[0, 2]]
                    if self._force6[0] > 0.0:
                        depth = max(depth, -float(c.dist))
        return force, depth

    def step(self, tau: np.ndarray, n: int, push_force: float = 0.0) -> None:
        """Hold the hip torques ``tau`` (4,) [N m] (and a horizontal force on the hip [N])
        for ``n`` MuJoCo steps."""
        mj = _mujoco()
        self.data.ctrl[:] = tau
        self.data.qfrc_applied[:] = 0.0
        # The hip is the trunk body's origin, moved only by the x slide: J^T e_x = e_x.
        self.data.qfrc_applied[self._x_dof] = push_force
        for _ in range(n):
            mj.mj_step(self.model, self.data)

    def unstable(self) -> bool:
        """Whether MuJoCo reported a bad acceleration (a diverging simulation)."""
        mj = _mujoco()
        return bool(self.data.warning[mj.mjtWarning.mjWARN_BADQACC].number > 0)


def _ticks(opt: SimOptions, settings: MujocoParams) -> int:
    n = opt.dt / settings.timestep
    if abs(n - round(n)) > 1e-9 * n or round(n) < 1:
        raise InvalidParameter("MujocoParams.timestep", settings.timestep,
                               f"dt / an integer (dt = {opt.dt:g} s)")  # fmt: skip
    return round(n)


def simulate_mujoco(
    robot: PlanarBiped,
    controller: Controller,
    q0: np.ndarray,
    v0: np.ndarray,
    t_end: float,
    *,
    options: SimOptions | None = None,
    settings: MujocoParams | None = None,
    stop: Callable[[Any], bool] | None = None,
    progress: Callable[[float], None] | None = None,
):
    """Simulate the biped in MuJoCo in closed loop from a flight state.

    The same contract as :func:`runlab.biped.simulate.simulate` (the same controller, the
    same :class:`~runlab.biped.simulate.BipedResult`, the same failure checks), on
    :class:`MujocoBiped` built from ``robot.params``. Only the strict zero-order hold
    exists here (``options.control == "strict"``): MuJoCo's contacts are seen at ticks.

    Events:

    - touchdown of leg ``i``: at the first tick at which foot ``i`` carries a normal
      force; a second foot loaded in stance is a ``swing_strike``;
    - liftoff: at the first tick at which the stance foot carries none;
    - apex: the COM vertical velocity changes sign in flight between two ticks; the apex
      is interpolated linearly between them.

    Returns
    -------
    BipedResult
        With ``plant == "mujoco"``, ``max_penetration`` [m] (deepest loaded foot),
        ``max_loop_error`` [m] (the parallelogram's closure) and ``max_constraint_drift``
        [m] (the stance foot's slip from where it landed).
    """
    from runlab.biped.saturation import saturate

    opt = options or SimOptions()
    settings = settings or MujocoParams()
    if opt.update_on_event:
        raise InvalidParameter("control", "ideal", "'strict' on the MuJoCo plant (contacts "
                               "are seen at ticks)")  # fmt: skip
    q, v = start_state(robot, q0, v0, t_end)
    n_sub = _ticks(opt, settings)
    warned = WARNINGS.copy()
    ground = (opt.ground_step_x, opt.ground_step_height)
    plant = MujocoBiped(robot.params, settings, friction=opt.friction, ground_step=ground)
    plant.set_state(q, v)
    rigid = BipedDynamics(robot)  # the controller's velocity estimate in stance
    act = opt.actuators.as_array()
    res = new_result(robot, t_end, opt.dt)
    T, Q, V, TAU, F, MODE = res.t, res.q, res.v, res.tau, res.force, res.mode
    res.plant = "mujoco"
    res.engine, res.engine_reason = "mujoco", "plant='mujoco': MuJoCo steps the robot"
    mode, t, n = FLIGHT, 0.0, 0
    foot_anchor, t_landed, unloaded = None, 0.0, 0
    log = ControlLog(controller)
    sensor = Sensing(opt, len(res.t))
    wall0 = time.perf_counter()

    def fail(reason: str, message: str, tt: float) -> None:
        res.failure = Failure(reason, message, tt, np.concatenate([q, v]))

    def record(kind: str, value: Any) -> None:
        res.records[kind].append(value)

    def event(name: str, tt: float, leg: int) -> None:
        res.events.append((tt, name, leg))
        res.event_count[name] += 1
        try:
            controller.notify(name, tt, *sensor.measure(q, v), leg)
        except StepFailure as err:
            fail(err.reason, str(err), tt)

    try:
        controller.start(t, q, v, record)
    except StepFailure as err:
        fail(err.reason, str(err), t)
    pushed = opt.push_impulse == 0.0
    prev: tuple[float, np.ndarray, np.ndarray, float] | None = None
    while res.failure is None and t < t_end - 1e-12:
        q, v = plant.state()
        forces, depth = plant.contacts()
        res.max_penetration = max(res.max_penetration, depth)
        res.max_loop_error = max(res.max_loop_error, plant.loop_error())
        loaded = [leg for leg in (0, 1) if forces[leg][1] > 0.0]
        vz = float(robot.com_velocity(q, v)[1])
        if mode == FLIGHT and prev is not None and prev[3] > 0.0 >= vz:
            t0, q0_, v0_, vz0 = prev
            s = vz0 / (vz0 - vz)
            qa, va = q0_ + s * (q - q0_), v0_ + s * (v - v0_)
            ta = t0 + s * (t - t0)
            res.apexes.append({"t": ta, "q": qa, "v": va, "com": robot.com(qa),
                               "vcom": robot.com_velocity(qa, va)})  # fmt: skip
            event("apex", ta, -1)
        if mode == FLIGHT:
            if loaded:
                leg = max(loaded, key=lambda k: forces[k][1])
                mode = leg
                foot_anchor, t_landed, unloaded = plant.feet()[leg], t, 0
                event("touchdown", t, leg)
        else:
            unloaded = 0 if mode in loaded else unloaded + 1
            settled = t >= t_landed + settings.landing_window - 1e-12
            lifted = plant.feet()[mode][1] > foot_anchor[1] + settings.liftoff_clearance
            if unloaded and (lifted or (settled and unloaded >= settings.liftoff_ticks)):
                event("liftoff", t, mode)
                mode, foot_anchor = FLIGHT, None
        if res.failure is None and mode != FLIGHT and any(k != mode for k in loaded):
            fail("swing_strike", f"swing foot {1 - mode} hit the ground in stance", t)
        if res.failure is not None:
            break
        prev = (t, q, v, vz) if mode == FLIGHT else None
        T[n], Q[n], V[n], MODE[n] = t, q, v, mode
        if mode != FLIGHT:
            F[n] = forces[mode]
        sensor.tick(q, v)
        qm, vm = sensor.seen(q, v)
        if mode != FLIGHT and settings.contact_aided:
            vm = rigid.impact(qm, vm, mode)
        tau = checked_torque(controller, t, qm, vm, mode, fail)
        if tau is None:
            break
        if opt.actuators.enabled:
            tau = tau.copy()
            saturate(tau, v, act)
        log.add(t, mode, robot.com(q))
        TAU[n] = tau
        n += 1
        push = 0.0
        if not pushed and t >= opt.push_time - 1e-12:
            push, pushed = opt.push_impulse / opt.dt, True
            record("push", (t, opt.push_impulse))
        h = min(opt.dt, t_end - t)
        plant.step(tau, n_sub if h >= opt.dt - 1e-12 else max(1, round(h / settings.timestep)),
                   push)  # fmt: skip
        t += h
        q, v = plant.state()
        if not math.isfinite(float(q.sum() + v.sum())) or plant.unstable():
            fail("non_finite_state", "MuJoCo's state diverged", t)
            break
        if foot_anchor is not None:
            drift = float(np.linalg.norm(plant.feet()[mode] - foot_anchor))
            res.max_constraint_drift = max(res.max_constraint_drift, drift)
        bad = pose_failure(q, opt)  # MuJoCo's contacts keep the feet up: no gap check
        if bad is not None:
            fail(*bad, t)
        if progress is not None:
            progress(t)
        if stop is not None and stop(res):
            break
    finish(res, n, t, q, v, mode, log, wall0)
    for msg, k in (WARNINGS - warned).items():
        res.records["mujoco_warning"].append((msg, k))
    return res

"""The biped on a second physics engine: MuJoCo, driven by runlab's controllers at 1 kHz.

:class:`MujocoBiped` loads the MJCF of :mod:`runlab.biped.mjcf` and reads it in runlab's
coordinates (:class:`~runlab.biped.mujoco_map.MujocoMap`: ``qpos = G q``, the knees
following the parallelogram). :func:`simulate_mujoco` runs it in the biped's one loop
(:func:`runlab.biped.loop.drive`, the driver runlab's plant has too) with MuJoCo's segment
(:class:`~runlab.biped.mujoco_loop.MujocoLoop`): at every tick it reads the state and the
contacts from MuJoCo, tells the controller of touchdowns and liftoffs
(:class:`~runlab.biped.foot_switch.FootSwitch`) and apexes
(:class:`~runlab.biped.apex_detector.ApexDetector`), holds the controller's torque on the
four hip motors for ``dt`` (a strict zero-order hold; contact is only seen at ticks) and
steps MuJoCo ``dt / timestep`` times. It returns the same
:class:`~runlab.biped.simulate.BipedResult` as runlab's plant. Those pieces are public, and
a loop of one's own built on them gives this loop's numbers (``examples/mujoco_user_loop.py``).

What differs from runlab's plant, by construction:

- contact is soft: a foot sinks into the ground under load (``max_penetration``), an
  impact takes a few milliseconds instead of an instant (Eq. 10's plastic impulse), and
  friction is Coulomb's with slip (``max_constraint_drift`` is the stance foot's slip);
- the parallelogram is closed by a soft equality constraint (``max_loop_error``);
- contact events are seen at the next tick (no event location inside a tick), through a
  debounced foot switch (:class:`~runlab.biped.mjcf.MujocoParams`);
- in stance the controller sees the velocity projected onto the stance constraint
  (``contact_aided``, default on; :class:`~runlab.biped.contact_aided.ContactAidedVelocity`),
  ``v - M^-1 J^T (J M^-1 J^T)^-1 J v``: the estimate of
  a robot whose stance foot is taken as fixed (leg odometry). MuJoCo's soft impact takes
  milliseconds, so right after a touchdown the measured foot still moves; without the
  projection the task-space feedback reacts to that motion and the robot falls within a
  stride (measured: 2 m/s, first stride);
- a push (``SimOptions.push_impulse``) is a force pulse on the hip over one tick, not an
  impulse.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from typing import Any

import numpy as np

from runlab.biped.coordinates import NQ
from runlab.biped.loop import drive
from runlab.biped.mjcf import MujocoParams, mjcf_xml
from runlab.biped.model import PlanarBiped, check_state
from runlab.biped.mujoco_loop import MujocoLoop
from runlab.biped.mujoco_map import MujocoMap, coordinate_map  # noqa: F401 (re-exported)
from runlab.biped.options import SimOptions
from runlab.biped.params import BipedParams
from runlab.biped.result import new_result, start_state
from runlab.errors import InvalidParameter
from runlab.hybrid.protocols import Controller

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
    ground_profile
        A ground of many steps instead (:func:`~runlab.biped.mjcf.mjcf_xml`).

    Attributes
    ----------
    model, data
        MuJoCo's ``MjModel`` and ``MjData``.
    map : MujocoMap
        runlab's state, feet and foot forces read from ``data``
        (:class:`~runlab.biped.mujoco_map.MujocoMap`).
    G : ndarray (11, 7)
        The coordinate map (:func:`~runlab.biped.mujoco_map.coordinate_map`).
    xml : str
        The MJCF it was built from.
    """

    def __init__(self, params: BipedParams | None = None, settings: MujocoParams | None = None,
                 *, friction: float = 1.0, ground_step: tuple[float, float] = (0.0, 0.0),
                 ground_profile: tuple[tuple[float, float], ...] = ()) -> None:  # fmt: skip
        self._mj = mj = _mujoco()
        self.params = params or BipedParams()
        self.settings = settings or MujocoParams()
        self.xml = mjcf_xml(self.params, self.settings, friction=friction,
                            ground_step=ground_step, ground_profile=ground_profile)  # fmt: skip
        self.model = mj.MjModel.from_xml_string(self.xml)
        self.data = mj.MjData(self.model)
        self.map = MujocoMap(self.model)
        self.G = self.map.G
        self._badqacc = int(mj.mjtWarning.mjWARN_BADQACC)
        self._pushing = True  # until step has cleared qfrc_applied once

    # ----------------------------------------------------------------- coordinates
    def to_mujoco(self, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo's ``qpos, qvel`` (11,) of runlab's state (the loop closed)."""
        return self.map.to_mujoco(q, v)

    def from_mujoco(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """runlab's ``q, v`` (7,): the root and the four hip joints (the knees follow)."""
        return self.map.from_mujoco(qpos, qvel)

    def set_state(self, q: np.ndarray, v: np.ndarray) -> None:
        """Put MuJoCo in runlab's state ``(q, v)`` and recompute its derived quantities."""
        q, v = check_state("q", q), check_state("v", v)
        self.data.qpos[:], self.data.qvel[:] = self.to_mujoco(q, v)
        self._mj.mj_forward(self.model, self.data)

    def state(self) -> tuple[np.ndarray, np.ndarray]:
        """runlab's ``q, v`` now."""
        return self.map.state(self.data)

    # ----------------------------------------------------------------- dynamics
    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """MuJoCo's mass matrix mapped to runlab's coordinates, ``G^T M_mj G`` (7, 7)."""
        mj = self._mj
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
        return self.map.loop_error(self.data)

    def feet(self) -> np.ndarray:
        """Foot positions (2, 2) in runlab's plane (x, height) [m]."""
        return self.map.feet(self.data)

    def contacts(self) -> tuple[np.ndarray, float]:
        """Each foot's ground force (2, 2) [N] in the plane (zero without contact), and the
        deepest penetration [m] of a loaded foot."""
        return self.map.foot_forces(self.data)

    def step(self, tau: np.ndarray, n: int, push_force: float = 0.0) -> None:
        """Hold the hip torques ``tau`` (4,) [N m] (and a horizontal force on the hip [N])
        for ``n`` MuJoCo steps."""
        d = self.data
        d.ctrl[:] = tau
        if push_force or self._pushing:  # qfrc_applied is otherwise zero: left alone
            d.qfrc_applied[:] = 0.0
            # The hip is the trunk body's origin, moved only by the x slide: J^T e_x = e_x.
            d.qfrc_applied[self.map.x_dof] = push_force
            self._pushing = bool(push_force)
        self._mj.mj_step(self.model, d, n)

    def unstable(self) -> bool:
        """Whether MuJoCo reported a bad acceleration (a diverging simulation)."""
        return bool(self.data.warning.number[self._badqacc] > 0)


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
    opt = options or SimOptions()
    settings = settings or MujocoParams()
    if opt.update_on_event:
        raise InvalidParameter("control", "ideal", "'strict' on the MuJoCo plant (contacts "
                               "are seen at ticks)")  # fmt: skip
    q, v = start_state(robot, q0, v0, t_end)
    _ticks(opt, settings)
    warned = WARNINGS.copy()
    plant = MujocoBiped(robot.params, settings, friction=opt.friction,
                        ground_profile=opt.ground_edges)  # fmt: skip
    plant.set_state(q, v)
    res = new_result(robot, t_end, opt.dt)
    res.engine, res.engine_reason = "mujoco", "plant='mujoco': MuJoCo steps the robot"
    loop = MujocoLoop(robot, plant, settings, opt.dt)
    drive(robot, controller, q, v, t_end, opt, loop, res, False, _no_program, stop, progress)
    for msg, k in (WARNINGS - warned).items():
        res.records["mujoco_warning"].append((msg, k))
    return res


def _no_program() -> None:
    """MuJoCo's segment never runs the controller's law: it has no program to read."""
    return None

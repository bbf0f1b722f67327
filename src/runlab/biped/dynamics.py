"""Hybrid dynamics of the biped on the model terms ``(M, h, J, Jdot v)``: one implementation.

The plant's side, on the equations of motion of :mod:`runlab.biped.equations` (flight,
stance on a pinned point foot, the plastic impact, Eqs. 6-10): the RK4 step under a held
torque, the event functions and the event locator are written once here and compiled. They
read the model through three functions, ``all_terms``, ``feet`` and ``com_velocity``, with a
model table ``tab``:

- the **compiled** backend (default) is the closed form of :mod:`runlab.biped.kernel`;
- the **Pinocchio** backend (the reference) runs the very same code objects as plain Python,
  with those three names bound to :class:`~runlab.biped.model.PlanarBiped` (see
  :func:`_python_twins`), so the two backends differ only in where ``M, h, J, Jdot v`` come
  from. Tests hold them equal to rounding.
"""

from __future__ import annotations

import math
import types

import numpy as np

from runlab._jit import jit
from runlab.biped import equations, kernel
from runlab.biped.equations import FLIGHT, impact, push, solve
from runlab.biped.equations import pin_all_terms as _pin_all_terms
from runlab.biped.kernel import all_terms, com_velocity, dynamics_terms, feet
from runlab.biped.model import PlanarBiped, Terms
from runlab.biped.options import BACKENDS, GROUND_EDGES, Backend  # noqa: F401 (re-exported)
from runlab.hybrid.events import bracket_update, trial_point

EVENTS = {FLIGHT: ("touchdown0", "touchdown1", "apex"), 0: ("liftoff", "strike1", ""),
          1: ("liftoff", "strike0", "")}  # fmt: skip
"""Names of the three event values of each mode (see :func:`events`)."""


@jit
def accel(q, v, tau, mode, tab):
    """``(qddot, lambda)`` at a state under torque ``tau`` (see :func:`solve`); the model
    terms from :func:`~runlab.biped.kernel.dynamics_terms` (``all_terms``' numbers, without
    the COM terms, and in flight without the feet)."""
    M, h, Jf, dJf = dynamics_terms(q, v, tab, mode >= 0)
    return solve(M, h, tau, mode, Jf, dJf)


@jit
def rk4(q, v, dt, tau, mode, tab):
    """One classical Runge-Kutta 4 step under a held torque."""
    return rk4_from(q, v, dt, tau, mode, tab, accel(q, v, tau, mode, tab)[0])


@jit
def rk4_from(q, v, dt, tau, mode, tab, a1):
    """:func:`rk4` with the first stage's acceleration ``a1`` already known (the same
    numbers: a loop that has ``accel(q, v, tau, mode)`` at hand skips one evaluation)."""
    q2, v2 = q + 0.5 * dt * v, v + 0.5 * dt * a1
    a2 = accel(q2, v2, tau, mode, tab)[0]
    q3, v3 = q + 0.5 * dt * v2, v + 0.5 * dt * a2
    a3 = accel(q3, v3, tau, mode, tab)[0]
    q4, v4 = q + dt * v3, v + dt * a3
    a4 = accel(q4, v4, tau, mode, tab)[0]
    return (q + dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4),
            v + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4))  # fmt: skip


#: Flat ground at height 0 (:func:`ground_height`).
FLAT = np.array([math.inf, 0.0])


@jit
def ground_height(x, ground):
    """Ground height at ``x`` [m] over a profile of steps.

    ``ground = [x_1, h_1, x_2, h_2, ...]``, its edges in increasing order: the height is 0
    before ``x_1``, and ``h_k`` from ``x_k`` up to the next edge (one step: ``[x_step,
    height]``; flat: :data:`FLAT`). Unused pairs have ``x = inf`` (:func:`ground_array`).
    """
    h = 0.0
    for k in range(ground.shape[0] // 2):
        if x < ground[2 * k]:
            break
        h = ground[2 * k + 1]
    return h


def ground_array(pairs, size: int = GROUND_EDGES) -> np.ndarray:
    """``[x_1, h_1, ...]`` of ``size`` edges (:func:`ground_height`) from ``(x, height)``
    pairs [m], padded with edges at ``x = inf``."""
    flat = np.asarray(pairs, dtype=float).reshape(-1)
    if flat.size > 2 * size:
        raise ValueError(f"a ground of {flat.size // 2} edges, at most {size}")
    out = np.tile(FLAT, size)
    out[:flat.size] = flat
    return out


@jit
def events(q, v, tau, mode, tab, ground):
    """Event values; each fires going from > 0 to <= 0 (names in :data:`EVENTS`).

    Flight: ``[foot0 gap, foot1 gap, vcom_y]`` (touchdowns, apex). Stance on leg ``m``:
    ``[lambda_y, swing foot gap, 1]`` (liftoff, swing strike, unused). A foot's gap is its
    height above the ground (:func:`ground_height`).
    """
    f = feet(q, tab)
    g0 = f[0, 1] - ground_height(f[0, 0], ground)
    g1 = f[1, 1] - ground_height(f[1, 0], ground)
    out = np.empty(3)
    if mode < 0:
        out[0], out[1], out[2] = g0, g1, com_velocity(q, v, tab)[1]
        return out
    _, lam = accel(q, v, tau, mode, tab)
    out[0], out[1], out[2] = lam[1], g1 if mode == 0 else g0, 1.0
    return out


@jit
def locate(q, v, dt, tau, mode, tab, ground, k, g0, g1):
    """Illinois search (:mod:`runlab.hybrid.events`) for the RK4 step length at which event
    ``k`` crosses zero, to 1e-10 s."""
    lo, hi, flo, fhi, side = 0.0, dt, g0, g1, 0
    for _ in range(60):
        hm = trial_point(lo, hi, flo, fhi)
        qm, vm = rk4(q, v, hm, tau, mode, tab)
        fm = events(qm, vm, tau, mode, tab, ground)[k]
        lo, hi, flo, fhi, side = bracket_update(lo, hi, flo, fhi, side, hm, fm)
        if hi - lo < 1e-10:
            break
    return hi


def _pin_com(q, v, robot: PlanarBiped):
    return robot.com(q)


def _pin_dynamics_terms(q, v, robot: PlanarBiped, with_feet):
    T = robot.terms(q, v)
    return T.M, T.h, T.Jfeet, T.dJfeet_v


def _pin_feet(q, robot: PlanarBiped):
    return robot.feet(q)


def _pin_com_velocity(q, v, robot: PlanarBiped):
    return robot.com_velocity(q, v)


def _python_twins() -> dict[str, types.FunctionType]:
    """The functions above and :mod:`~runlab.biped.equations`' ``impact`` and ``push`` as
    plain Python, with the model read from Pinocchio.

    Each twin is built from the compiled function's own code object, with the globals
    ``all_terms``, ``dynamics_terms``, ``feet`` and ``com_velocity`` bound to the Pinocchio
    model and the functions named here bound to their twins; the linear algebra stays
    compiled. The twins share one namespace, of this module and of the equations.
    """
    names = ("accel", "rk4", "rk4_from", "events", "locate", "impact", "ground_height",
             "push")  # fmt: skip
    env = {**vars(equations), **globals()}
    env.update(all_terms=_pin_all_terms, dynamics_terms=_pin_dynamics_terms, feet=_pin_feet,
               com_velocity=_pin_com_velocity)  # fmt: skip
    for name in names:
        py = globals()[name].py_func
        env[name] = types.FunctionType(py.__code__, env, name, py.__defaults__)
    return {name: env[name] for name in names}


class BipedDynamics:
    """The biped's hybrid dynamics on one backend, with the interface the simulator needs.

    Parameters
    ----------
    robot
        The model (its parameters feed the closed form; Pinocchio reads it directly).
    backend
        :class:`Backend` or its name.
    """

    _twins: dict | None = None

    def __init__(self, robot: PlanarBiped, backend: Backend | str = Backend.COMPILED,
                 ground: np.ndarray | None = None) -> None:  # fmt: skip
        self.robot = robot
        self.ground = FLAT if ground is None else np.asarray(ground, dtype=float)
        self.backend = Backend.parse(backend)
        if self.backend is Backend.COMPILED:
            self.tab = kernel.tables(robot.params)
            fns = {"accel": accel, "rk4": rk4, "events": events, "locate": locate,
                   "impact": impact, "push": push}  # fmt: skip
            self._terms, self._feet, self._com = all_terms, feet, kernel.com
        else:
            if BipedDynamics._twins is None:
                BipedDynamics._twins = _python_twins()
            self.tab = robot
            fns = BipedDynamics._twins
            self._terms, self._feet, self._com = _pin_all_terms, _pin_feet, _pin_com
        self._accel, self._rk4, self._events = fns["accel"], fns["rk4"], fns["events"]
        self._locate, self._impact, self._push = fns["locate"], fns["impact"], fns["push"]

    def terms(self, q: np.ndarray, v: np.ndarray) -> Terms:
        """All model terms at one state (not validated: hot path)."""
        return Terms(*self._terms(q, v, self.tab))

    def accel(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray,
              mode: int) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """``(qddot, lambda)`` in ``mode`` under torque ``tau``."""
        return self._accel(q, v, tau, mode, self.tab)

    def rk4(self, q, v, h: float, tau, mode: int):
        """One RK4 step of length ``h`` [s]: ``(q, v)``."""
        return self._rk4(q, v, h, tau, mode, self.tab)

    def events(self, q, v, tau, mode: int) -> np.ndarray:
        """The three event values of ``mode`` (:data:`EVENTS`)."""
        return self._events(q, v, tau, mode, self.tab, self.ground)

    def locate(self, q, v, h: float, tau, mode: int, k: int, g0: float, g1: float) -> float:
        """Step length in ``(0, h]`` at which event ``k`` fires."""
        return self._locate(q, v, h, tau, mode, self.tab, self.ground, k, g0, g1)

    def push(self, q, v, impulse: float, mode: int) -> np.ndarray:
        """Velocity after a horizontal impulse on the hip [N s] (:func:`push`)."""
        return self._push(q, v, impulse, mode, self.tab)

    def impact(self, q, v, leg: int) -> np.ndarray:
        """Velocity after the impact of foot ``leg``."""
        return self._impact(q, v, leg, self.tab)[0]

    def gaps(self, q) -> np.ndarray:
        """Heights of both feet above the ground [m], (2,)."""
        f = self.feet(q)
        return np.array([f[i, 1] - ground_height(f[i, 0], self.ground) for i in range(2)])

    def feet(self, q) -> np.ndarray:
        """Positions of both feet [m], (2, 2)."""
        return self._feet(q, self.tab)

    def com(self, q, v) -> np.ndarray:
        """Whole-body COM position [m], (2,)."""
        return self._com(q, v, self.tab)

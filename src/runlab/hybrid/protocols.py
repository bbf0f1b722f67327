"""The interfaces that connect runlab's layers (typed protocols, nothing to inherit).

- A :class:`StridePlan` is one planned stride of a template: the COM path in world
  coordinates, its event times and the foot position
  (:class:`runlab.biped.planners.SlipStride` wraps a :class:`runlab.slip.SlipStep`).
- A :class:`StepPlanner` makes the next plan from the measured state at a stride boundary
  (dead-beat SLIP with momentum-based foot placement, TSLIP-VPPC, ...).
- A :class:`Controller` decides actuator commands from the measured state and the contact
  mode; it never integrates the plant.
- A :class:`Plant` integrates the physics over one control period under held commands;
  a :class:`SampledPlant` is another engine stepped tick by tick (MuJoCo).

The same controller then runs on runlab's plant, on another engine or from a user's loop.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class StridePlan(Protocol):
    """One planned stride, apex to apex: ``t0`` is the world time of its starting apex [s],
    the event times are measured from it [s], ``foot_x`` is the foot target [m]."""

    t0: float
    t_touchdown: float
    t_liftoff: float
    t_apex: float
    foot_x: float

    def com_state_at(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """COM position [m], velocity [m/s] and acceleration [m/s^2] at stride time ``t``."""
        ...


@runtime_checkable
class StepPlanner(Protocol):
    """Makes the next stride plan from the measured apex state."""

    def plan(self, measured_state: Any) -> StridePlan:
        """The plan of the coming stride."""
        ...


@runtime_checkable
class Controller(Protocol):
    """A feedback controller stepped by a simulator (or a robot's loop).

    ``start`` is called once at the initial state, with a ``record(kind, value)`` callable
    through which the controller reports its decisions (the simulator stores them);
    ``control`` at every tick with the contact ``mode`` (-1 flight, else the stance leg);
    ``notify`` at contact events (``"touchdown"``, ``"liftoff"``) and at a located apex
    (``"apex"``, ``leg = -1``; a controller may take no action on it). The state a loop
    passes is what the robot measures (:mod:`runlab.biped.sensing`), never more.
    """

    def start(self, t: float, q: np.ndarray, v: np.ndarray,
              record: Callable[[str, Any], None] | None = None) -> None: ...  # fmt: skip

    def control(self, t: float, q: np.ndarray, v: np.ndarray, mode: int) -> np.ndarray: ...

    def notify(self, event: str, t: float, q: np.ndarray, v: np.ndarray, leg: int) -> None: ...


@runtime_checkable
class Plant(Protocol):
    """Mode-dependent dynamics of a hybrid system under a held input."""

    def accel(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray,
              mode: int) -> tuple[np.ndarray, np.ndarray]: ...  # fmt: skip

    def rk4(self, q: np.ndarray, v: np.ndarray, h: float, tau: np.ndarray,
            mode: int) -> tuple[np.ndarray, np.ndarray]: ...  # fmt: skip

    def events(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray, mode: int) -> np.ndarray: ...


@runtime_checkable
class SampledPlant(Protocol):
    """A plant stepped by another engine, tick by tick (MuJoCo:
    :class:`runlab.biped.mujoco_plant.MujocoBiped`): the state is read in runlab's
    coordinates, the commands are held for ``n`` of the engine's own steps."""

    def set_state(self, q: np.ndarray, v: np.ndarray) -> None: ...

    def state(self) -> tuple[np.ndarray, np.ndarray]: ...

    def step(self, tau: np.ndarray, n: int, push_force: float = 0.0) -> None: ...

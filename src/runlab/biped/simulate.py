"""Hybrid simulation of the planar biped: flight, stance, impacts, zero-order-hold control.

Modes: flight (both feet free, Eq. 9) or stance on one foot (pinned, Eqs. 7-8). Each control
tick holds the torque constant (zero-order hold) over ``dt``, integrated with classical
Runge-Kutta 4 in ``substeps`` steps. Events are located inside a step by an Illinois
search on the step length of a single RK4 step (to 1e-10 s), all in
:mod:`runlab.biped.dynamics`:

- touchdown: a foot in flight reaches ``y = 0`` moving down; the plastic impact map
  (Eq. 10) resets the velocity and that foot becomes the stance foot;
- liftoff: the normal force of the stance foot crosses zero (unilateral contact);
- apex: the COM vertical velocity crosses zero in flight (recorded, nothing changes);
- swing strike: the swing foot reaches the ground during stance (a failure);
- riser strike: a landing foot crosses a step's edge below its top (a failure: the ground is
  a height map, and nothing but the step's inside is under that foot).

Failures stop the run with the reason, the time and the state (a
:class:`~runlab.hybrid.Failure`): ``pitch_limit`` (``|th| > 45 deg``), ``hip_too_low``,
``foot_below_ground``, ``leg_singular`` (``a - b`` near 0 or pi), ``non_finite_state``,
``friction_exceeded``, ``swing_strike``, ``riser_strike`` and those of the controller.

The simulator records everything: the time series, the events, the COM and the COM
reference at every control call, and what the controller reports through ``record``.

On runlab's plant one loop runs every controller, sensing and disturbance
(:mod:`runlab.biped.compiled_loop`); the result's ``engine`` says which path ran and
``engine_reason`` why. ``plant="mujoco"`` steps MuJoCo instead
(:mod:`runlab.biped.mujoco_plant`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from runlab.biped.model import PlanarBiped
from runlab.biped.options import SimOptions
from runlab.biped.result import BipedResult
from runlab.hybrid.protocols import Controller


def simulate(
    robot: PlanarBiped,
    controller: Controller,
    q0: np.ndarray,
    v0: np.ndarray,
    t_end: float,
    *,
    options: SimOptions | None = None,
    stop: Callable[[BipedResult], bool] | None = None,
    progress: Callable[[float], None] | None = None,
) -> BipedResult:
    """Simulate the biped in closed loop from a flight state.

    Parameters
    ----------
    robot
        The plant.
    controller
        A :class:`~runlab.hybrid.Controller`: ``start(t, q, v, record)``,
        ``control(t, q, v, mode) -> tau (4,)`` and ``notify(event, t, q, v, leg)`` (events
        ``"touchdown"``, ``"liftoff"``, ``"apex"``); optionally ``reference(t, mode)``, the
        COM position it tracks, which is recorded at every call.
    q0, v0
        Initial state (both feet above the ground) [m, rad], [m/s, rad/s].
    t_end
        Simulated duration [s].
    options
        Control rate, integration and failure limits.
    stop
        Called with the result so far whenever it may have changed: after each event (a
        touchdown, a liftoff, an apex), each decision of the controller's and, for a
        controller called in Python, each control call; the run ends at the end of that
        tick when it returns True.
    progress
        Called with the simulated time after each event.

    Returns
    -------
    BipedResult
        Never raises on a fall: the failure, its time and state are in the result.
    """
    opt = options or SimOptions()
    if opt.plant == "mujoco":
        from runlab.biped.mujoco_plant import simulate_mujoco

        return simulate_mujoco(robot, controller, q0, v0, t_end, options=opt,
                               settings=opt.mujoco, stop=stop, progress=progress)  # fmt: skip
    from runlab.biped.compiled_loop import simulate_plant

    return simulate_plant(robot, controller, q0, v0, t_end, opt, stop, progress)

"""Joystick steering interface (Englsberger et al., Sec. III-G).

A joystick gives ``(xdot, ydot, yaw rate)`` [m/s, m/s, rad/s]. We read the two velocities
in the world frame (the paper's ``xdot_joystick``, ``ydot_joystick``); the yaw rate turns the
nominal heading ``phi``, the direction of the robot's virtual hip, which sets the left/right
direction of the lateral CoM sway. The inputs are integrated to the sway-free nominal CoM
position and heading; the planner extrapolates them at constant input to the previewed
touchdowns and adds the sway offset ``dx_com_TD`` (:func:`runlab.bid.planner.sway_target`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from runlab.errors import InvalidParameter

JoystickProfile = Callable[[float], Sequence[float]]


@dataclass(frozen=True)
class Piecewise:
    """Joystick held constant between switching times.

    Attributes
    ----------
    times : tuple of float
        Increasing start times of the segments [s]; the first segment also covers ``t < times[0]``.
    commands : tuple of (float, float, float)
        ``(xdot, ydot, yaw rate)`` of each segment [m/s, m/s, rad/s].
    """

    times: tuple[float, ...]
    commands: tuple[tuple[float, float, float], ...]

    def __post_init__(self) -> None:
        if len(self.times) != len(self.commands) or not self.times:
            raise InvalidParameter("Piecewise", self, "as many times as commands, at least one")
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise InvalidParameter("Piecewise.times", self.times, "strictly increasing")

    def __call__(self, t: float) -> tuple[float, float, float]:
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        return self.commands[max(i, 0)]

    def sample(self, t: np.ndarray) -> np.ndarray:
        """The commands ``(N, 3)`` at the times ``t`` (N,), vectorised: the same values as
        calling the profile at each time (a lookup, no arithmetic)."""
        i = np.maximum(np.searchsorted(self.times, t, side="right") - 1, 0)
        return np.asarray(self.commands, dtype=float)[i]


def constant(xdot: float = 0.0, ydot: float = 0.0, yaw_rate: float = 0.0) -> Piecewise:
    """A joystick held at ``(xdot, ydot, yaw_rate)``."""
    return Piecewise((0.0,), ((float(xdot), float(ydot), float(yaw_rate)),))


def sample_joystick(joystick: JoystickProfile | None, t: np.ndarray) -> np.ndarray:
    """Joystick commands ``(N, 3)`` at the control ticks ``t``; ``None`` means standing still.

    A profile with a ``sample(t)`` method (:class:`Piecewise`) is sampled in one vectorised
    call; any other callable once per tick.
    """
    if joystick is None:
        return np.zeros((t.size, 3))
    if hasattr(joystick, "sample"):
        cmd = np.asarray(joystick.sample(np.asarray(t, dtype=float)), dtype=float)
    else:
        cmd = np.array([tuple(joystick(float(ti))) for ti in t], dtype=float)
    if cmd.shape != (t.size, 3) or not np.all(np.isfinite(cmd)):
        raise InvalidParameter(
            "joystick", joystick, "a callable t -> finite (xdot, ydot, yaw rate)"
        )
    return cmd


def integrate_joystick(
    cmd: np.ndarray, dt: float, start_xy=(0.0, 0.0), heading0: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Nominal (sway-free) CoM positions ``(N, 2)`` [m] and headings ``(N,)`` [rad].

    The command of tick ``k`` is held over ``[t_k, t_k + dt)`` (zero-order hold), the same
    assumption as the planner's extrapolation at constant input.
    """
    n = cmd.shape[0]
    pos = np.empty((n, 2))
    phi = np.empty(n)
    pos[0] = start_xy
    phi[0] = heading0
    pos[1:] = pos[0] + np.cumsum(cmd[:-1, :2] * dt, axis=0)
    phi[1:] = heading0 + np.cumsum(cmd[:-1, 2] * dt)
    return pos, phi

"""The apex of a flight, from a loop that sees the robot only at ticks.

The apex is where the COM's vertical velocity changes sign from up to down in flight; seen
at ticks, it lies between the last tick that rose and the first that did not, and is
interpolated linearly between them (time, state). :func:`~runlab.biped.mujoco_plant.
simulate_mujoco` runs one; a loop of one's own feeds it the same way
(``examples/mujoco_user_loop.py``).
"""

from __future__ import annotations

import numpy as np


class ApexDetector:
    """The apexes of flights, from one sample per tick."""

    def __init__(self) -> None:
        self._prev: tuple[float, np.ndarray, np.ndarray, float] | None = None

    def update(self, t: float, q: np.ndarray, v: np.ndarray, vz: float,
               flying: bool) -> tuple[float, np.ndarray, np.ndarray] | None:  # fmt: skip
        """Take one tick's sample; the apex between the previous flight tick and this one,
        if there is one.

        Parameters
        ----------
        t
            The tick's time [s].
        q, v
            The state then (7,) [m, rad], [m/s, rad/s].
        vz
            The COM's vertical velocity then [m/s].
        flying
            Whether the robot is in flight after this tick's contact events (a touchdown
            at this tick ends the flight; a liftoff starts one).

        Returns
        -------
        (t, q, v) or None
            The apex's time [s] and state, interpolated.
        """
        apex = None
        prev = self._prev
        if prev is not None and prev[3] > 0.0 >= vz:
            t0, q0, v0, vz0 = prev
            s = vz0 / (vz0 - vz)
            apex = t0 + s * (t - t0), q0 + s * (q - q0), v0 + s * (v - v0)
        self._prev = (t, q.copy(), v.copy(), vz) if flying else None
        return apex

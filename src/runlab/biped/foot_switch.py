"""The debounced foot switch of a loop that sees the robot's contacts only at ticks.

A soft contact (MuJoCo's) lets a landing foot skip off the ground for a few milliseconds
and a loaded one chatter for a tick; a robot's contact estimate calls neither a liftoff.
:class:`FootSwitch` turns each tick's foot loads and positions into the stance leg and its
``"touchdown"`` and ``"liftoff"`` events:

- **touchdown**, in flight: at the first tick at which a foot is loaded (the more loaded
  one if both are); where that foot is then is its *anchor*;
- **liftoff**, in stance: at a tick at which the stance foot is unloaded and either is
  ``liftoff_clearance`` above its anchor, or, once ``landing_window`` of stance has passed,
  has been unloaded for ``liftoff_ticks`` ticks in a row after carrying ``liftoff_load``
  since that window (a hysteresis: a foot that landed and hovers while the leg loads has
  not lifted off).

The settings are :class:`~runlab.biped.mjcf.MujocoParams`' (by default 2 mm, 20 ms, 3
ticks, 100 N). :func:`~runlab.biped.mujoco_plant.simulate_mujoco` runs one; a loop of one's own
feeds it the same way (``examples/mujoco_user_loop.py``).
"""

from __future__ import annotations

import numpy as np

from runlab.biped.equations import FLIGHT
from runlab.biped.mjcf import MujocoParams


class FootSwitch:
    """The stance leg from each tick's foot loads, debounced.

    Parameters
    ----------
    settings
        ``landing_window`` [s], ``liftoff_ticks`` [-] and ``liftoff_clearance`` [m] (default
        :class:`~runlab.biped.mjcf.MujocoParams`' own).

    Attributes
    ----------
    mode : int
        ``FLIGHT`` (-1) or the stance leg (0, 1).
    anchor : ndarray (2,) or None
        Where the stance foot was at touchdown, ``(x, height)`` [m]; None in flight.
    t_landed : float
        The touchdown's time [s].
    unloaded : int
        Ticks in a row, up to now, at which the stance foot carried no load.
    """

    def __init__(self, settings: MujocoParams | None = None) -> None:
        s = settings or MujocoParams()
        self.landing_window = s.landing_window
        self.liftoff_ticks = s.liftoff_ticks
        self.liftoff_clearance = s.liftoff_clearance
        self.liftoff_load = s.liftoff_load
        self.mode, self.anchor, self.t_landed, self.unloaded = FLIGHT, None, 0.0, 0
        self.carried = 0.0  # the stance foot's largest load after the landing window [N]

    def update(self, t: float, load: np.ndarray, feet: np.ndarray) -> str | None:
        """Take one tick's reading; the event it makes, if any.

        Parameters
        ----------
        t
            The tick's time [s].
        load
            Each foot's vertical ground force (2,) [N]; a foot is loaded when it is > 0.
        feet
            Foot positions (2, 2), one row ``(x, height)`` per leg [m].

        Returns
        -------
        str or None
            ``"touchdown"`` (of the new :attr:`mode`), ``"liftoff"`` (of the leg that was
            :attr:`mode`; the mode is now ``FLIGHT``) or None.
        """
        if self.mode == FLIGHT:
            loaded = [leg for leg in (0, 1) if load[leg] > 0.0]
            if not loaded:
                return None
            self.mode = max(loaded, key=lambda k: load[k])
            self.anchor, self.t_landed, self.unloaded = feet[self.mode].copy(), t, 0
            self.carried = 0.0
            return "touchdown"
        self.unloaded = 0 if load[self.mode] > 0.0 else self.unloaded + 1
        settled = t >= self.t_landed + self.landing_window - 1e-12
        if settled:
            self.carried = max(self.carried, float(load[self.mode]))
        if not self.unloaded:
            return None
        lifted = feet[self.mode][1] > self.anchor[1] + self.liftoff_clearance
        loaded = self.carried >= self.liftoff_load
        if lifted or (settled and loaded and self.unloaded >= self.liftoff_ticks):
            self.mode, self.anchor = FLIGHT, None
            return "liftoff"
        return None

    def swing_loaded(self, load: np.ndarray) -> bool:
        """Whether, in stance, the swing foot carries a load (a swing-foot strike)."""
        return self.mode != FLIGHT and load[1 - self.mode] > 0.0

"""Test controllers for the biped simulator."""

from __future__ import annotations

import numpy as np


class ZeroTorque:
    """A controller that commands nothing (the simulator's passive plant); it keeps the last
    event it was told of in ``last``."""

    last: tuple | None = None

    def start(self, t, q, v, record=None):
        pass

    def control(self, t, q, v, mode):
        return np.zeros(4)

    def notify(self, event, t, q, v, leg):
        self.last = (event, t, q.copy(), v.copy(), leg)

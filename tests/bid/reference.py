"""Independent references of the BID tests: a polynomial toolkit (numpy only)."""

from __future__ import annotations

import numpy as np


def rows(t: float, deg: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time-mapping rows of Eq. (2): position, velocity, acceleration, for degree ``deg``."""
    k = np.arange(deg + 1, dtype=float)
    pos = t**k
    vel = np.where(k >= 1, k * t ** np.maximum(k - 1, 0), 0.0)
    acc = np.where(k >= 2, k * (k - 1) * t ** np.maximum(k - 2, 0), 0.0)
    return pos, vel, acc

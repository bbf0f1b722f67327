"""Unit conversions. runlab works in SI units and radians; degrees appear only at the CLI and
in plots, and are converted here."""

from __future__ import annotations

import math

DEG2RAD = math.pi / 180.0
RAD2DEG = 180.0 / math.pi


def deg(radians: float) -> float:
    """Radians to degrees."""
    return math.degrees(radians)


def rad(degrees: float) -> float:
    """Degrees to radians."""
    return math.radians(degrees)

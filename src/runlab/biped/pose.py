"""The biped's pose checks at the end of a tick, written once for every loop.

A run fails, in this order, when the trunk pitches past ``max_pitch`` (``pitch_limit``),
the hip drops below ``min_hip_height`` (``hip_too_low``), a foot other than the stance foot
is more than 1 um under the ground (``foot_below_ground``; a loop whose contacts keep the
feet up, MuJoCo's, leaves it out) or a leg's parallelogram comes within ``leg_margin`` of
full extension or folding (``leg_singular``, ``a - b`` near 0 or pi).
:func:`pose_check` is compiled, so runlab's compiled loop runs it inline and MuJoCo's loop
calls it from Python; :func:`pose_message` words the failure for both.
"""

from __future__ import annotations

import math

import numpy as np

from runlab._jit import jit
from runlab.biped.coordinates import LEG_JOINTS, TH, Y
from runlab.biped.dynamics import ground_height
from runlab.biped.equations import FLIGHT
from runlab.layout import codes
from runlab.units import deg

#: The outcomes of :func:`pose_check`.
POSE = codes("Pose", "ok", "pitch", "hip", "foot", "leg")

#: The failure reason of each outcome.
REASONS = ("", "pitch_limit", "hip_too_low", "foot_below_ground", "leg_singular")


@jit
def pose_check(q, feet, mode, ground, max_pitch, min_hip, leg_margin, check_feet):
    """``(outcome, value, leg)``: the first failed check (:data:`POSE`, ``ok`` when none)
    with its value (the pitch's magnitude [rad], the hip height [m], ``a - b`` [rad]) and
    the leg it concerns (-1 for none). ``feet`` (2, 2) [m] and ``ground`` (``[x_step,
    height]``) are read only with ``check_feet``; ``mode`` is the stance leg (-1 flight)."""
    if abs(q[TH]) > max_pitch:
        return POSE.pitch, abs(q[TH]), -1
    if q[Y] < min_hip:
        return POSE.hip, q[Y], -1
    if check_feet:
        for leg in range(2):
            if leg != mode and feet[leg, 1] - ground_height(feet[leg, 0], ground) < -1e-6:
                return POSE.foot, 0.0, leg
    for leg in range(2):
        d = q[LEG_JOINTS[leg][0]] - q[LEG_JOINTS[leg][1]]
        if d < leg_margin or d > math.pi - leg_margin:
            return POSE.leg, d, leg
    return POSE.ok, 0.0, -1


def pose_message(outcome: int, value: float, leg: int, opt) -> tuple[str, str]:
    """``(reason, message)`` of a failed :func:`pose_check` under the options ``opt``
    (:class:`~runlab.biped.options.SimOptions`)."""
    if outcome == POSE.pitch:
        return REASONS[outcome], (f"|pitch| = {deg(value):.1f} deg > "
                                  f"{deg(opt.max_pitch):.0f} deg")  # fmt: skip
    if outcome == POSE.hip:
        return REASONS[outcome], f"hip height {value:.3f} m < {opt.min_hip_height} m"
    if outcome == POSE.foot:
        return REASONS[outcome], "a free foot is below the ground"
    return REASONS[outcome], (f"leg {leg} {'extended' if value < 1 else 'folded'} "
                              f"(a - b = {value:.3f} rad)")  # fmt: skip


def pose_failure(q: np.ndarray, opt, feet: np.ndarray | None = None, mode: int = FLIGHT,
                 ground: np.ndarray | None = None) -> tuple[str, str] | None:  # fmt: skip
    """``(reason, message)`` of the first failed pose check, or None; the feet checked
    against ``ground`` only when ``feet`` are given."""
    check = feet is not None
    f = feet if check else _NO_FEET
    g = ground if ground is not None else _FLAT
    outcome, value, leg = pose_check(q, f, mode, g, opt.max_pitch, opt.min_hip_height,
                                     opt.leg_margin, check)  # fmt: skip
    return None if outcome == POSE.ok else pose_message(outcome, value, leg, opt)


_NO_FEET = np.zeros((2, 2))
_FLAT = np.array([math.inf, 0.0])

"""How a world run (:func:`runlab.bid.world.simulate_world`) fails, and the contact
tolerances its loop (:mod:`runlab.bid.world_loop`) judges contact by.

A landing foot touches down where it meets the ground (earlier than planned on higher
ground, later on lower); one that meets the face of a step, and any swing foot under the
ground at a tick, has stubbed it (``swing_foot_stubbed``); on a course a foot off its stone,
or over the pit, misses it (``missed_stone``); a CoM at the ground or a state no longer
finite ends the run too, as do the plausibility bounds of :mod:`runlab.bid.plausibility`.
"""

from __future__ import annotations

import numpy as np

from runlab.bid.planner import STATUS_MESSAGES, STATUS_REASONS
from runlab.bid.plausibility import STATUS_REASONS as PLAUSIBILITY_REASONS
from runlab.hybrid.failure import Failure

COM_BELOW_GROUND, NON_FINITE, MISSED_STONE, STUBBED = 4, 5, 6, 11
#: Failure reasons of the world loop beyond the planner's (``STATUS_REASONS``).
REASONS = {**STATUS_REASONS, COM_BELOW_GROUND: "com_below_floor", NON_FINITE: "non_finite_state",
           MISSED_STONE: "missed_stone", **PLAUSIBILITY_REASONS,
           STUBBED: "swing_foot_stubbed"}  # fmt: skip
MESSAGES = {**STATUS_MESSAGES, COM_BELOW_GROUND: "the CoM reached the ground",
            NON_FINITE: "the CoM state is no longer finite",
            MISSED_STONE: "the landing foot is not on its stone",
            STUBBED: "a swing foot hit the ground"}  # fmt: skip
#: How far [m] a foot may be from the ground and count as on it (touchdown, stubs).
CONTACT_TOL = 1e-6
#: A landing foot that is deeper than this [m] under the ground just after it met it came at
#: a step's face, not down onto its top: a stub.
RISER_DEPTH = 1e-3


def fail(status: int, t: float, s: np.ndarray, detail: str = "",
         what: str | None = None) -> Failure:  # fmt: skip
    """The :class:`~runlab.hybrid.failure.Failure` of status ``status`` at ``t`` [s] in the
    CoM state ``s`` (6,): its reason, and its message (``what`` or the status's own) with
    ``detail`` and the state appended."""
    x, y, z = s[:3]
    u, v, w = s[3:]
    return Failure(REASONS[status], f"{what or MESSAGES[status]}{detail}, at t = {t:.6g} s with "
                   f"the CoM at ({x:.4g}, {y:.4g}, {z:.4g}) m, velocity ({u:.4g}, {v:.4g}, "
                   f"{w:.4g}) m/s", float(t), s.copy())  # fmt: skip

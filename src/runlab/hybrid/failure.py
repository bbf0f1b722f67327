"""The one failure record of runlab's simulators (SLIP, biped, BID).

A simulation never raises on a fall and never lets a NaN travel: it stops and returns its
result with a :class:`Failure` that says why, when and in which state.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from runlab.errors import StepFailure


@dataclass(frozen=True)
class Failure:
    """Why, when and where a simulation stopped early.

    Attributes
    ----------
    reason : str
        Machine-readable reason, e.g. ``"pitch_limit"`` or ``"com_below_floor"``.
    message : str
        Human-readable explanation.
    time : float or None
        Simulated time of the failure [s], when known.
    state : Any
        State at the failure (the simulator's state vector), when known.
    """

    reason: str
    message: str
    time: float | None = None
    state: Any = None

    @classmethod
    def from_error(cls, err: StepFailure, time: float | None = None,
                   state: Any = None) -> Failure:  # fmt: skip
        """The record of a :class:`~runlab.errors.StepFailure`; ``time`` and ``state``
        default to the error's own."""
        return cls(err.reason, str(err), err.time if time is None else time,
                   err.state if state is None else state)  # fmt: skip


class HasFailure:
    """Mixin of the simulation results: ``failure`` and the derived ``fell``."""

    failure: Failure | None

    @property
    def fell(self) -> bool:
        """Whether the run stopped on a failure."""
        return self.failure is not None

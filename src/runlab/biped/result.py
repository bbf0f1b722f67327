"""The result of a biped simulation (:class:`BipedResult`), shared by runlab's plant
(:mod:`runlab.biped.simulate`) and MuJoCo's (:mod:`runlab.biped.mujoco_plant`), and the
checked controller call both loops make."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from runlab.biped.dynamics import FLIGHT
from runlab.errors import StepFailure
from runlab.hybrid.failure import Failure, HasFailure
from runlab.hybrid.protocols import Controller


@dataclass
class BipedResult(HasFailure):
    """Time series and events of a biped simulation.

    Attributes
    ----------
    t, q, v, tau, force, mode : ndarray
        One row per control tick: time [s], state, held torque [N m], ground force on the
        stance foot [N] (zero in flight), and the mode (-1 flight, else the stance leg).
    events : list of (t, name, leg)
        ``"touchdown"``, ``"liftoff"`` and ``"apex"`` events.
    apexes : list of dict
        State, COM and COM velocity at each located apex.
    control_t, control_mode, control_com, control_ref : ndarray
        One row per controller call (a tick, and again at a contact event inside a tick):
        time, mode, COM [m] and the controller's COM reference [m] (NaN if it has none).
    records : dict of list
        What the controller reported, by kind (``record(kind, value)``).
    failure : Failure or None
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    force: np.ndarray
    mode: np.ndarray
    events: list[tuple[float, str, int]] = field(default_factory=list)
    apexes: list[dict] = field(default_factory=list)
    control_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    control_mode: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    control_com: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    control_ref: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    records: dict[str, list] = field(default_factory=lambda: defaultdict(list))
    failure: Failure | None = None
    wall_time_s: float = 0.0
    max_constraint_drift: float = 0.0
    min_load: float = 0.0  # [N], below which the friction ratio is not evaluated
    event_count: dict[str, int] = field(default_factory=lambda: defaultdict(int))
    plant: str = "runlab"
    max_penetration: float = 0.0  # [m], MuJoCo's soft contact only
    max_loop_error: float = 0.0  # [m], MuJoCo's soft loop closure only

    @property
    def sim_time_s(self) -> float:
        """Simulated time [s]."""
        return float(self.t[-1]) if len(self.t) else 0.0

    @property
    def friction_ratio(self) -> np.ndarray:
        """``|lambda_x| / lambda_y`` per tick in stance; NaN in flight or under ``min_load``
        (1% of body weight, where the ratio of two near-zero forces means nothing)."""
        fy = self.force[:, 1]
        out = np.full(len(fy), np.nan)
        ok = (self.mode >= 0) & (fy > max(self.min_load, 1e-9))
        out[ok] = np.abs(self.force[ok, 0]) / fy[ok]
        return out

    def tracking_errors(self) -> np.ndarray:
        """``|r_COM - r_ref|`` at every controller call in stance [m]."""
        sel = self.control_mode != FLIGHT
        pairs = zip(self.control_com[sel], self.control_ref[sel], strict=True)
        return np.array([np.linalg.norm(c - r) for c, r in pairs])


def checked_torque(controller: Controller, t: float, q: np.ndarray, v: np.ndarray, mode: int,
                   fail: Callable[[str, str, float], None]) -> np.ndarray | None:  # fmt: skip
    """The controller's torques (4,) at ``t``, or None after calling ``fail`` on a controller
    failure or on torques that are not four finite numbers."""
    try:
        tq = np.asarray(controller.control(t, q, v, mode), dtype=float)
    except StepFailure as err:
        fail(err.reason, str(err), t)
        return None
    if tq.shape != (4,) or not math.isfinite(float(tq.sum())):
        fail("non_finite_state", f"controller returned torques {tq}", t)
        return None
    return tq

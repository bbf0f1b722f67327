"""BID Fig. 8: tracking of time-varying joystick inputs, yaw rate included."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from runlab.experiments.englsberger.common import (
    BIDConfig,
    ScenarioResult,
    base_summary,
    sway_targets,
)
from runlab.parameters import param


@dataclass(frozen=True)
class Waves:
    """Smooth joystick: ``xdot = a + b sin(w1 t)``, ``ydot = c sin(w2 t)``, yaw ``d cos(w3 t)``."""

    a: float = 1.0
    b: float = 1.0
    c: float = 0.8
    d: float = 0.4
    w1: float = 0.5
    w2: float = 0.3
    w3: float = 0.25

    def __call__(self, t: float) -> tuple[float, float, float]:
        return (self.a + self.b * math.sin(self.w1 * t), self.c * math.sin(self.w2 * t),
                self.d * math.cos(self.w3 * t))  # fmt: skip


@dataclass(frozen=True)
class Config(BIDConfig):
    joystick: Waves = field(default_factory=Waves)
    duration: float = param(15.0, unit="s", lo=0.0, lo_open=True, source="Fig. 8")


FULL = Config()
FAST = Config(duration=2.0)


def run(config: Config = FULL) -> ScenarioResult:
    """Simulate; ``tracking_rms_m`` is the RMS touchdown CoM error to the joystick target.

    The target is the joystick's nominal CoM at the touchdown time plus the sway offset
    (Sec. III-G), i.e. what the planner aims at; the first touchdown (not planned) is left out.
    ``tracking_rms_continuous_m`` is the RMS of ``|x_CoM - x_joystick|`` over all ticks
    (it includes the intended 6 cm sway).
    """
    c = config
    r = c.simulate(c.duration, joystick=c.joystick)
    s = base_summary(r, "joystick")
    err = r.stances["td_state"][1:, :2] - sway_targets(r)[1:]
    s["tracking_rms_m"] = float(np.sqrt(np.mean(np.sum(err**2, axis=1)))) if err.size else None
    s["tracking_max_m"] = float(np.linalg.norm(err, axis=1).max()) if err.size else None
    d = r.pos[:, :2] - r.ref_pos
    s["tracking_rms_continuous_m"] = float(np.sqrt(np.mean(np.sum(d**2, axis=1))))
    return ScenarioResult(c, r, s)


def plot(result: ScenarioResult):
    from runlab.viz.bid_plots import plot_tracking

    return plot_tracking(result.run, "BID: joystick tracking (Fig. 8)")

"""BID Sec. IV: a continuous 10 kN lateral force (200 times the weight); keep running."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab.bid.plant import WindowForce
from runlab.experiments.englsberger.common import BIDConfig, ScenarioResult, base_summary
from runlab.parameters import param


@dataclass(frozen=True)
class Config(BIDConfig):
    """Force ``force`` [N] along +y from ``t_on`` [s] to the end of ``duration`` [s]."""

    force: float = param(10_000.0, unit="N", source="Sec. IV: 200 times the weight")
    t_on: float = param(0.0, unit="s", lo=0.0)
    duration: float = param(10.0, unit="s", lo=0.0, lo_open=True)


FULL = Config()
FAST = Config(duration=2.0)


def run(config: Config = FULL) -> ScenarioResult:
    c = config
    r = c.simulate(c.duration, external_force=WindowForce((0.0, c.force, 0.0), c.t_on))
    s = base_summary(r, "lateral-10kN")
    ml = r.stances["max_leg_length"]
    s["max_leg_length_m"] = float(ml.max()) if ml.size else None
    half = r.stances["t_td"] > 0.5 * c.duration
    s["steady_max_leg_length_m"] = float(ml[half].max()) if half.any() else None
    s["max_lateral_speed_m_per_s"] = float(np.abs(r.vel[:, 1]).max())
    return ScenarioResult(c, r, s)


def plot(result: ScenarioResult):
    from runlab.viz.bid_plots import plot_lateral

    return plot_lateral(result.run, f"BID: {result.config.force:g} N lateral force")

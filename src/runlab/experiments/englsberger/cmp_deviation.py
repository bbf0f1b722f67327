"""BID Fig. 12: CMP deviation from the foot without the projection (29), 0 -> 2 m/s."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from runlab.bid import BIDParams
from runlab.bid.horizontal import cmp_limit
from runlab.bid.steering import constant
from runlab.experiments.englsberger.common import BIDConfig, ScenarioResult, base_summary
from runlab.parameters import int_param, param


@dataclass(frozen=True)
class Config(BIDConfig):
    """Start at rest at the apex; joystick ``speed`` from t = 0; projection off."""

    speed: float = param(2.0, unit="m/s", source="Fig. 12")
    duration: float = param(5.0, unit="s", lo=0.0, lo_open=True)
    samples: int = int_param(151, lo=2, doc="CMP samples per stance")
    params: BIDParams = field(default_factory=lambda: BIDParams(projection=False, T_s=0.15))


FULL = Config()
FAST = Config(duration=1.5)


@dataclass
class Result(ScenarioResult):
    """The run, its summary and the CMP deviation from the foot."""

    deviation: np.ndarray  # (S, samples, 2): CMP minus foot [m], per stance
    t_s: np.ndarray  # stance times of the samples [s]


def run(config: Config = FULL) -> Result:
    """Per stance, the range (max - min) of the CMP deviation from the foot, x and y.

    The CMP is that of the executed plan (without projection the applied force is the plan's),
    evaluated densely with the limit at TD and TO (:func:`runlab.bid.horizontal.cmp_limit`).
    ``cmp_range_initial_mm`` is the first stance's larger range of x and y;
    ``cmp_range_steady_mm`` the last stance's.
    """
    c = config
    p = c.params
    r = c.simulate(c.duration, joystick=constant(c.speed))
    st = r.stances
    t_s = np.linspace(0.0, p.T_s, c.samples)
    dev = np.zeros((st["t_td"].size, c.samples, 2))
    for j, plan in enumerate(st["plan"]):
        for a, sl in enumerate((slice(5, 11), slice(11, 17))):
            cm = np.array([cmp_limit(t, p.T_s, plan[sl], plan[0:5], p.z_floor) for t in t_s])
            dev[j, :, a] = cm - st["foot"][j, a]
    s = base_summary(r, "cmp-deviation")
    rng = (dev.max(axis=1) - dev.min(axis=1)) * 1e3 if dev.size else np.zeros((0, 2))
    s["cmp_range_mm"] = {"x": rng[:, 0].tolist(), "y": rng[:, 1].tolist()}
    s["cmp_range_initial_mm"] = float(rng[0].max()) if rng.size else None
    s["cmp_range_steady_mm"] = float(rng[-1].max()) if rng.size else None
    s["paper_mm"] = {"initial": 22.0, "steady": 6.0}
    return Result(c, r, s, deviation=dev, t_s=t_s)


def plot(result: Result):
    from runlab.viz.bid_plots import plot_cmp_deviation

    title = "BID: CMP deviation without projection, 0 -> 2 m/s (Fig. 12)"
    return plot_cmp_deviation(result.deviation, result.t_s, title)

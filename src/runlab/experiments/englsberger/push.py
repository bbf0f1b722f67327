"""BID Fig. 9: constant -50 N along x, y or z between two unperturbed windows."""

from __future__ import annotations

from dataclasses import dataclass

from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.experiments.englsberger.common import (
    BIDConfig,
    ScenarioResult,
    base_summary,
    joystick_frame_touchdowns,
    stride_periodicity,
)
from runlab.parameters import choice_param, param

AXES = {"x": 0, "y": 1, "z": 2}
WINDOWS = ("before", "during", "after")


@dataclass(frozen=True)
class Config(BIDConfig):
    """``window`` s unperturbed, ``window`` s of ``force`` [N] along ``axis``, ``window`` s off.

    The robot runs forward at ``speed`` [m/s] (the paper does not give the speed of Fig. 9).
    Periodicity is measured over the touchdowns in the second half of each window.
    """

    axis: str = choice_param("y", ("x", "y", "z"))
    force: float = param(-50.0, unit="N", source="Fig. 9")
    window: float = param(4.0, unit="s", lo=0.0, lo_open=True, source="Fig. 9")
    speed: float = param(1.0, unit="m/s", doc="not given in the paper")


def fast(axis: str) -> Config:
    """The short setting of the push along ``axis``."""
    return Config(axis=axis, window=1.5)


FULL = Config()
FAST = fast("y")


def run(config: Config = FULL) -> ScenarioResult:
    c = config
    f = [0.0, 0.0, 0.0]
    f[AXES[c.axis]] = c.force
    r = c.simulate(3 * c.window, joystick=constant(c.speed),
                 external_force=WindowForce(tuple(f), c.window, 2 * c.window))  # fmt: skip
    s = base_summary(r, f"push-{c.axis}")
    st = r.stances
    rel = joystick_frame_touchdowns(r)
    per = {}
    offs = {}
    for i, name in enumerate(WINDOWS):
        sel = (st["t_td"] >= (i + 0.5) * c.window) & (st["t_td"] < (i + 1) * c.window)
        per[name] = stride_periodicity(rel[sel])
        offs[name] = [float(v) for v in rel[sel, :3].mean(axis=0)] if sel.any() else None
    s["periodicity_error"] = per
    s["mean_td_offset_m"] = offs
    s["force_N"] = f
    return ScenarioResult(c, r, s)


def plot(result: ScenarioResult):
    from runlab.viz.bid_plots import plot_push

    c = result.config
    return plot_push(result.run, c.window, 2 * c.window,
                     f"BID: {c.force:g} N along {c.axis} (Fig. 9)")  # fmt: skip

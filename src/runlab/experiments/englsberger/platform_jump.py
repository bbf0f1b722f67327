"""BID beyond the paper (Secs. V, VI): jumping onto a platform, running on it, jumping off.

The same polynomial plans with the floor per step (:mod:`runlab.bid.world`, known map): the
stance before the platform plans its flight's apex ``dz_apex`` above the platform and the
touchdown ``dz_TD`` above it; the last stance on it plans the apex above the platform and a
landing on the floor below. ``apex_error_m`` is the largest apex height error over the
flights onto, along and off the platform. The swing feet clear the platform's edges (the map
is known, :mod:`runlab.bid.world_swing`). The baseline is plain BID, which believes the floor
is flat: it meets the platform as an unforeseen step, and its swing foot (0.1 m at
mid-swing) stubs the platform's face.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab.bid.steering import constant
from runlab.bid.terrain import platform
from runlab.bid.world import WorldOptions, simulate_world
from runlab.experiments.englsberger.common import BIDConfig, ScenarioResult, base_summary
from runlab.experiments.englsberger.world_common import max_foot_depth
from runlab.parameters import param


@dataclass(frozen=True)
class Config(BIDConfig):
    """A platform ``height`` [m] from ``x_on`` to ``x_on + length`` [m]."""

    height: float = param(0.2, unit="m", lo=0.0, hi=0.5, doc="0.1-0.3 m in the issue")
    x_on: float = param(2.0, unit="m", lo=0.5, hi=100.0)
    length: float = param(2.5, unit="m", lo=0.3, hi=100.0)
    speed: float = param(1.0, unit="m/s", lo=0.0, hi=10.0)
    duration: float = param(8.0, unit="s", lo=0.1, hi=600.0)

    def terrain(self):
        return platform(self.x_on, self.x_on + self.length, self.height)


FULL = Config()
FAST = Config(length=0.9, duration=4.0)


def apex_errors(run, ter, dz_apex: float) -> list[float]:
    """Apex height error [m] of each flight: against ``dz_apex`` above the higher floor of
    the stances before and after it."""
    st = run.stances
    out = []
    for k in range(1, st["t_td"].size):
        sel = (run.apexes["t"] > st["t_to"][k - 1]) & (run.apexes["t"] < st["t_td"][k])
        if sel.any():
            z = run.apexes["pos"][sel][0, 2]
            out.append(float(z - (max(st["floor"][k - 1], st["floor"][k]) + dz_apex)))
    return out


def run(config: Config = FULL) -> ScenarioResult:
    c = config
    joy = constant(c.speed)
    ter = c.terrain()
    r = simulate_world(c.params, c.duration, c.dt, joy, vel0=(c.speed, 0.0, 0.0),
                       options=WorldOptions(terrain=ter))  # fmt: skip
    plain = simulate_world(c.params, c.duration, c.dt, joy, vel0=(c.speed, 0.0, 0.0),
                           options=WorldOptions(terrain=ter, known=False))  # fmt: skip
    s = base_summary(r, "platform-jump")
    floors = r.stances["floor"]
    on = np.abs(floors - c.height) < 1e-9 if c.height > 0 else np.zeros(floors.size, bool)
    errs = apex_errors(r, ter, c.params.dz_apex)
    s.update({"platform_height_m": c.height, "landed": bool(on.any() and not r.fell),
              "stances_on_platform": int(on.sum()),
              "jumped_off": bool(on.any() and floors[-1] < c.height - 1e-9),
              "apex_error_m": max(map(abs, errs)) if errs else None,
              "apex_errors_m": errs,
              "max_foot_depth_m": max_foot_depth(r),
              "failure_message": r.failure.message if r.failure else None,
              "plain_bid": {"fell": plain.fell,
                            "failure_reason": plain.failure.reason if plain.failure else None,
                            "failure_message": plain.failure.message if plain.failure else None,
                            "max_foot_depth_m": max_foot_depth(plain),
                            "early_touchdowns": plain.events["early"],
                            "late_touchdowns": plain.events["late"]}})  # fmt: skip
    return ScenarioResult(c, (r, plain), s)


def plot(result: ScenarioResult) -> dict:
    """``{"3d": the CoM path over the platform, "side": heights, with plain BID}``."""
    from runlab.viz.bid_world import plot_side, plot_world_3d

    r, plain = result.run
    ter = result.config.terrain()
    return {"3d": plot_world_3d(r, ter, f"BID onto a {result.config.height:g} m platform"),
            "side": plot_side({"planned per step": r, "plain BID (flat belief)": plain}, ter,
                              "Platform jump: side view")}

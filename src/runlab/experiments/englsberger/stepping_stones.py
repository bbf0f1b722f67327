"""BID beyond the paper (Sec. VI): running over a course of stepping stones.

Stance ``k`` is planned onto stone ``k`` (:mod:`runlab.bid.world`): the CoM targets put the
foot target after next on its stone's centre, the speed and apex plan follow, and a mean
CMP that still leaves its stone is moved onto it. The course has stones 12 cm square, about
0.5 m apart with +-10 cm of spacing jitter, +-6 cm to the sides and +-6 cm in height.
Plain BID runs the same joystick on flat ground: where its feet fall against the stones is
the baseline.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab.bid.steering import constant
from runlab.bid.terrain import course
from runlab.bid.world import WorldOptions, simulate_world
from runlab.experiments.englsberger.common import BIDConfig, ScenarioResult, base_summary
from runlab.parameters import int_param, param


@dataclass(frozen=True)
class Config(BIDConfig):
    """The course (:func:`runlab.bid.terrain.course`) and the run."""

    stones: int = int_param(16, lo=2, hi=1000)
    step: float = param(0.5, unit="m", lo=0.05, hi=5.0, doc="mean spacing along x")
    half: float = param(0.06, unit="m", lo=0.005, hi=1.0, doc="half-width of a stone")
    speed: float = param(1.15, unit="m/s", lo=0.0, hi=10.0,
                         doc="joystick pace (the stones set the actual one)")  # fmt: skip

    @property
    def duration(self) -> float:
        """Until the last stone [s]: about one step time (0.44 s) per stone."""
        return 0.4356 * (self.stones - 0.5)

    def course(self):
        return course(self.stones, self.step, half=self.half)


FULL = Config()
FAST = Config(stones=5)


def _stone_stats(c: Config, feet: np.ndarray) -> tuple[list, list, int]:
    crs = c.course()
    err, margin, on = [], [], 0
    for k, f in enumerate(feet[: c.stones]):
        st = crs.stone(k)
        err.append(float(np.hypot(f[0] - st.x, f[1] - st.y)))
        margin.append(float(st.margin(f[0], f[1])))
        on += st.contains(f[0], f[1])
    return err, margin, on


def run(config: Config = FULL) -> ScenarioResult:
    c = config
    joy = constant(c.speed)
    r = simulate_world(c.params, c.duration, c.dt, joy, vel0=(c.speed, 0.0, 0.0),
                       options=WorldOptions(stones=c.course()))  # fmt: skip
    plain = simulate_world(c.params, c.duration, c.dt, joy, vel0=(c.speed, 0.0, 0.0))
    s = base_summary(r, "stepping-stones")
    err, margin, on = _stone_stats(c, r.stances["foot"])
    p_err, _, p_on = _stone_stats(c, plain.stances["foot"])
    s.update({
        "touchdowns": len(err), "touchdowns_on_stones": int(on),
        "min_edge_margin_m": min(margin) if margin else None,
        "max_touchdown_error_m": max(err) if err else None,
        "touchdown_errors_m": err, "edge_margins_m": margin,
        "projected_onto_stone": r.events["projected"],
        "plain_bid": {"touchdowns": len(p_err), "touchdowns_on_stones": int(p_on),
                      "max_touchdown_error_m": max(p_err) if p_err else None,
                      "fell": plain.fell},
        "stones": [[st.x, st.y, st.height, st.half] for st in c.course().stones],
    })  # fmt: skip
    return ScenarioResult(c, (r, plain), s)


def plot(result: ScenarioResult) -> dict:
    """``{"3d": CoM path and footholds over the stones, "top": the top view}``."""
    from runlab.viz.bid_world import plot_stones_top, plot_world_3d

    r, plain = result.run
    crs = result.config.course()
    return {"3d": plot_world_3d(r, crs, "BID on stepping stones (3D)"),
            "top": plot_stones_top(r, plain, crs, "BID on stepping stones: top view")}

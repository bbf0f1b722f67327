"""BID beyond the paper (Sec. V): the limits a real leg has.

The paper's legs reach 37-78 m and take any force. Here a leg is at most ``max_length`` long,
pushes at most ``max_force`` and swings at most ``max_swing_speed`` (:class:`LegLimits`):
the plant never exceeds them, a foothold out of reach is moved to the nearest reachable
point, and every such event is counted. Each test runs with and without the limits: steady
running at 1 m/s and at 3 m/s, the three -50 N pushes of Fig. 9, the 10 kN lateral force and
the largest downward force (bisection).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.bid.world import LegLimits, WorldOptions, simulate_world
from runlab.experiments.englsberger.common import BIDConfig, ScenarioResult, base_summary
from runlab.parameters import param


@dataclass(frozen=True)
class Config(BIDConfig):
    """The limits and the length of each test [s]."""

    limits: LegLimits = field(default_factory=LegLimits)
    duration: float = param(10.0, unit="s", lo=0.5, hi=600.0)
    tol: float = param(10.0, unit="N", lo=0.1, hi=1000.0, doc="bisection tolerance")


FULL = Config()
FAST = Config(duration=1.5, tol=200.0)


def _tests(c: Config) -> dict:
    d = c.duration
    push = lambda i: WindowForce(tuple(-50.0 if j == i else 0.0 for j in range(3)),  # noqa: E731
                                 0.4 * d, 0.8 * d)
    return {"run 1 m/s": (constant(1.0), None, (1.0, 0.0, 0.0)),
            "run 3 m/s": (constant(3.0), None, (3.0, 0.0, 0.0)),
            "push x": (constant(1.0), push(0), (1.0, 0.0, 0.0)),
            "push y": (constant(1.0), push(1), (1.0, 0.0, 0.0)),
            "push z": (constant(1.0), push(2), (1.0, 0.0, 0.0)),
            "lateral 10 kN": (None, WindowForce((0.0, 10_000.0, 0.0), 0.0), (0.0, 0.0, 0.0))}


def _stats(r) -> dict:
    loaded = np.linalg.norm(r.force_leg, axis=1) > 0.0
    legs = np.linalg.norm(r.pos - r.feet[np.arange(r.t.size), r.leg], axis=1)
    return {"fell": r.fell, "failure_reason": r.failure.reason if r.failure else None,
            "failure_time_s": r.failure.time if r.failure else None,
            "max_leg_force_N": float(np.linalg.norm(r.force_leg, axis=1).max()),
            "max_loaded_leg_length_m": float(legs[loaded & (r.phase == 1)].max())
            if (loaded & (r.phase == 1)).any() else 0.0,
            "events": dict(r.events)}  # fmt: skip


def _down(c: Config, limits) -> float:
    """Largest continuous downward force [N] run for ``duration`` (hop in place)."""
    lo, hi = 0.0, 3000.0
    while hi - lo > c.tol:
        mid = 0.5 * (lo + hi)
        r = simulate_world(c.params, c.duration, c.dt,
                           external_force=WindowForce((0.0, 0.0, -mid), 0.5),
                           options=WorldOptions(limits=limits))  # fmt: skip
        lo, hi = (mid, hi) if not r.fell else (lo, mid)
    return lo


def run(config: Config = FULL) -> ScenarioResult:
    c = config
    rows, runs = {}, {}
    for name, (joy, force, v0) in _tests(c).items():
        for lim in (None, c.limits):
            r = simulate_world(c.params, c.duration, c.dt, joy, force, vel0=v0,
                               options=WorldOptions(limits=lim))  # fmt: skip
            runs[(name, lim is not None)] = r
        rows[name] = {"limits": _stats(runs[(name, True)]),
                      "no_limits": _stats(runs[(name, False)])}  # fmt: skip
    down = {"limits_N": _down(c, c.limits), "no_limits_N": _down(c, None)}
    main = runs[("run 1 m/s", True)]
    s = base_summary(main, "limits")
    with_lim = [v["limits"] for v in rows.values()]
    s.update({
        "max_leg_length_m": max(v["max_loaded_leg_length_m"] for v in with_lim),
        "max_leg_force_N": max(v["max_leg_force_N"] for v in with_lim),
        "limit_leg_length_m": c.limits.max_length, "limit_leg_force_N": c.limits.max_force,
        "limit_swing_speed_m_per_s": c.limits.max_swing_speed,
        "tests": rows, "max_down_force": down,
        "survived_with_limits": [k for k, v in rows.items() if not v["limits"]["fell"]],
    })  # fmt: skip
    return ScenarioResult(c, runs, s)


def plot(result: ScenarioResult):
    from runlab.viz.bid_world import plot_limits

    return plot_limits(result.summary, "BID with leg limits "
                       f"({result.config.limits.max_length:g} m, "
                       f"{result.config.limits.max_force:g} N)")

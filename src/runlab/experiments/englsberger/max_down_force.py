"""BID Sec. IV: the largest continuous downward force under which running goes on for 10 s."""

from __future__ import annotations

import time
from dataclasses import dataclass

from runlab.bid.plant import WindowForce
from runlab.experiments.englsberger.common import BIDConfig
from runlab.parameters import param


@dataclass(frozen=True)
class Config(BIDConfig):
    """Hop in place; the force acts from ``t_on`` [s] for ``hold`` [s]. Bisection on [lo, hi] N.

    Running "continues" when the run does not fail (the CoM stays above the floor and a
    touchdown height above the floor exists) for the whole ``hold``.
    """

    lo: float = param(0.0, unit="N", lo=0.0, doc="bracket start")
    hi: float = param(3000.0, unit="N", lo=0.0, doc="bracket end")
    tol: float = param(1.0, unit="N", lo=0.0, lo_open=True)
    t_on: float = param(0.5, unit="s", lo=0.0)
    hold: float = param(10.0, unit="s", lo=0.0, lo_open=True, source="Sec. IV: 10 s")


FULL = Config()
FAST = Config(hold=2.0, tol=25.0)


@dataclass
class Result:
    config: Config
    trials: list  # (force, survived, failure_reason, last apex height)
    summary: dict


def survives(c: Config, force: float):
    push = WindowForce((0.0, 0.0, -force), c.t_on)
    r = c.simulate(c.t_on + c.hold, external_force=push)
    ap = r.apexes["pos"]
    reason = r.failure.reason if r.failure else None
    return (not r.fell), reason, (float(ap[-1, 2]) if ap.size else None), r


def run(config: Config = FULL, progress=None) -> Result:
    c = config
    t0 = time.perf_counter()
    lo, hi = c.lo, c.hi
    trials, steps = [], 0
    ok, reason, apex, r = survives(c, hi)
    steps += r.control_steps
    trials.append((hi, ok, reason, apex))
    if ok:
        lo = hi
    i = 0
    while hi - lo > c.tol and not ok:
        mid = 0.5 * (lo + hi)
        ok_m, reason, apex, r = survives(c, mid)
        steps += r.control_steps
        trials.append((mid, ok_m, reason, apex))
        lo, hi = (mid, hi) if ok_m else (lo, mid)
        i += 1
        if progress:
            progress(i)
    _, _, apex_lo, _ = survives(c, lo)
    summary = {
        "max_down_force_N": lo,
        "bracket_N": [lo, hi],
        "max_down_force_body_weights": lo / c.params.weight,
        "apex_height_at_limit_m": apex_lo,
        "first_failure_reason": next((t[2] for t in trials if not t[1]), None),
        "paper_N": 750.0,
        "hold_s": c.hold,
        "trials": [
            {"force_N": f, "survived": s, "failure_reason": fr, "last_apex_m": a}
            for f, s, fr, a in trials
        ],
        "control_steps": steps,
        "wall_time_s": time.perf_counter() - t0,
    }
    return Result(c, trials, summary)


def plot(result: Result):
    from runlab.viz.bid_plots import plot_bisection

    return plot_bisection(result.trials, "BID: continuous downward force, bisection")

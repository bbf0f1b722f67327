"""BID beyond the paper: a disturbance observer under Fig. 9's -50 N pushes.

Without an estimate of the push, BID's limit cycle under a constant force settles with an
offset (about 0.1 m in x, 0.09 m in y). The observer (:mod:`runlab.bid.world`) estimates the
force from the CoM's velocity change against the applied leg force and gravity through a
first-order filter, and the planner treats the estimate as a known force. Each axis is run
with and without it, and with the optional stance feedback instead (a PD on the spline's
tracking error, ``stance_gains``). The steady offset is the largest ``|mean|`` touchdown
error to the planner's CoM target over the second half of the push window, in x or y.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab.bid.plant import WindowForce
from runlab.bid.steering import constant
from runlab.bid.world import WorldOptions, simulate_world
from runlab.experiments.englsberger.common import BIDConfig, ScenarioResult, base_summary
from runlab.experiments.englsberger.world_common import touchdown_errors
from runlab.parameters import param, tuple_param

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class Config(BIDConfig):
    """Fig. 9's protocol on each axis: ``window`` s off, on, off; observer ``tau`` [s]."""

    force: float = param(-50.0, unit="N", lo=-1e5, hi=1e5, source="Fig. 9")
    window: float = param(4.0, unit="s", lo=0.5, hi=100.0, source="Fig. 9")
    speed: float = param(1.0, unit="m/s", lo=0.0, hi=10.0)
    tau: float = param(0.1, unit="s", lo=1e-3, hi=10.0, doc="observer time constant")
    stance_gains: tuple[float, ...] = tuple_param(
        (400.0, 40.0), unit="1/s^2, 1/s", length=2, lo=0.0, hi=1e6,
        doc="the optional stance feedback (kp, kd), run as a third variant")  # fmt: skip


FULL = Config()
FAST = Config(window=1.5)


def _offsets(c: Config, run) -> dict:
    err = touchdown_errors(run)
    t = run.stances["t_td"]
    steady = (t >= 1.5 * c.window) & (t < 2 * c.window)
    during = (t >= c.window) & (t < 2 * c.window)
    mean = err[steady].mean(axis=0) if steady.any() else np.full(2, np.nan)
    return {"steady_offset_m": float(np.abs(mean).max()),
            "transient_max_error_m": float(np.abs(err[during]).max()) if during.any() else None}


def run(config: Config = FULL) -> ScenarioResult:
    c = config
    runs, per_axis = {}, {}
    for i, axis in enumerate(AXES):
        f = [0.0, 0.0, 0.0]
        f[i] = c.force
        push = WindowForce(tuple(f), c.window, 2 * c.window)
        for key, opts in ((False, WorldOptions()), (True, WorldOptions(observer_tau=c.tau)),
                          ("feedback", WorldOptions(stance_gains=c.stance_gains))):  # fmt: skip
            runs[(axis, key)] = simulate_world(c.params, 3 * c.window, c.dt, constant(c.speed),
                                               push, vel0=(c.speed, 0.0, 0.0), options=opts)
        on, off, fb = runs[(axis, True)], runs[(axis, False)], runs[(axis, "feedback")]
        k = min(np.searchsorted(on.t, 2 * c.window) - 1, on.t.size - 1)
        per_axis[axis] = {"with": _offsets(c, on), "without": _offsets(c, off),
                          "stance_feedback": _offsets(c, fb),
                          "estimate_N": [float(v) for v in on.force_estimate[k]],
                          "applied_N": f, "fell": on.fell or off.fell,
                          "stance_feedback_fell": fb.fell}  # fmt: skip
    main = runs[("x", True)]
    s = base_summary(main, "push-observer")
    s["fell"] = any(a["fell"] for a in per_axis.values())
    s["steady_offset_m"] = max(a["with"]["steady_offset_m"] for a in per_axis.values())
    s["steady_offset_no_observer_m"] = max(a["without"]["steady_offset_m"]
                                           for a in per_axis.values())  # fmt: skip
    s["steady_offset_stance_feedback_m"] = max(a["stance_feedback"]["steady_offset_m"]
                                               for a in per_axis.values())  # fmt: skip
    s["axes"] = per_axis
    return ScenarioResult(c, runs, s)


def plot(result: ScenarioResult):
    from runlab.viz.bid_world import plot_observer

    return plot_observer(result.run, result.config, "BID with a disturbance observer (-50 N)")

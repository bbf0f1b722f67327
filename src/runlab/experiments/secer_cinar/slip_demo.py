"""SLIP demo: dead-beat control of the robot-scale SLIP through the Fig. 5 schedule.

This is the template-level version of Secer & Cinar's 50-step transient (Fig. 5): the
extended SLIP of the biped (``SlipParams.robot()``) hops in place, accelerates to
4 m/s, holds, decelerates and hops again, with one dead-beat command per step.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from runlab.experiments.result import Result
from runlab.parameters import int_param, validate
from runlab.slip import ApexState, SlipParams
from runlab.slip.closed_loop import run_deadbeat
from runlab.slip.schedule import transient_fig5


@dataclass(frozen=True)
class DemoConfig:
    """Configuration of the SLIP demo.

    Attributes
    ----------
    params : SlipParams
        SLIP model (default: the robot-scale SLIP).
    start : ApexState
        Initial apex (default: hopping in place at 0.9 m).
    steps_per_phase : int
        Steps in each of the five phases of the schedule (10 in the paper; the tests use 2).
    """

    params: SlipParams = field(default_factory=SlipParams.robot)
    start: ApexState = field(default_factory=lambda: ApexState(0.9, 0.0))
    steps_per_phase: int = int_param(10, lo=1, hi=10_000, source="Fig. 5")

    def __post_init__(self) -> None:
        validate(self)


FULL = DemoConfig()
FAST = DemoConfig(steps_per_phase=2)


def run(config: DemoConfig = FULL, progress: Callable[[int], None] | None = None) -> Result:
    """Run the demo."""
    targets = transient_fig5(steps_per_phase=config.steps_per_phase)
    t0 = time.perf_counter()
    result = run_deadbeat(config.params, config.start, targets, progress=progress)
    summary = result.summary()
    summary["wall_time_s"] = time.perf_counter() - t0
    summary["schedule"] = "fig5-transient"
    return Result(config, result, summary)


def plot(result: Result, title: str = "Extended SLIP, shifted-damping dead-beat control"):
    """COM path with the stance legs, the leg force, and apex states against targets."""
    from runlab.viz.slip_plots import plot_run

    return plot_run(result.run, title)

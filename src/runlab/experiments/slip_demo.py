"""SLIP demo: dead-beat control of the robot-scale SLIP through the Fig. 5 schedule.

This is the template-level version of Secer & Cinar's 50-step transient (Fig. 5): the
extended SLIP of the biped (``SlipParams.robot()``) hops in place, accelerates to
4 m/s, holds, decelerates and hops again, with one dead-beat command per step.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from runlab.experiments.outputs import write_outputs
from runlab.slip.closed_loop import SlipRun, run_deadbeat
from runlab.slip.params import ApexState, SlipParams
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
    steps_per_phase: int = 10


def run(
    config: DemoConfig = DemoConfig(), progress: Callable[[int], None] | None = None
) -> tuple[SlipRun, dict]:
    """Run the demo; returns the run and its summary (with the wall time)."""
    targets = transient_fig5(steps_per_phase=config.steps_per_phase)
    t0 = time.perf_counter()
    result = run_deadbeat(config.params, config.start, targets, progress=progress)
    summary = result.summary()
    summary["wall_time_s"] = time.perf_counter() - t0
    summary["schedule"] = "fig5-transient"
    return result, summary


def write(result: SlipRun, summary: dict, out_dir: str | Path, stem: str = "slip_demo") -> dict:
    """Write ``<stem>.png`` and ``<stem>.json`` to ``out_dir``; returns their paths."""
    from runlab.viz.slip_plots import plot_run

    fig = plot_run(result, "Extended SLIP, shifted-damping dead-beat control")
    return write_outputs(fig, summary, out_dir, stem)

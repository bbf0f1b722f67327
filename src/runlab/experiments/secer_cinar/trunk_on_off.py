"""The momentum-based foot placement on and off at constant speed (Secer & Cinar, Sec. IV-B).

Without the foot-placement offset the COM still tracks the SLIP, but nothing holds the trunk:
the summary counts the strides before ``|pitch| > 30 deg``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from runlab.experiments.result import Result as StudyResult
from runlab.experiments.secer_cinar.biped_run import BipedRunConfig, BipedRunResult
from runlab.experiments.secer_cinar.biped_run import run as run_biped

_KEYS = ("steps_completed", "fell", "failure_reason", "apex_pitch_deg", "com_tracking_rms_m",
         "apex_height_error_max_m", "apex_speed_error_max_m_per_s",
         "steps_before_pitch_30deg", "time_to_pitch_30deg_s")  # fmt: skip


@dataclass(frozen=True)
class Config:
    """One constant-speed run (``base``, with trunk control), run again without it.

    Attributes
    ----------
    base : BipedRunConfig
        The run with trunk control (speed, apex height, strides, robot, gains).
    """

    base: BipedRunConfig = field(default_factory=lambda: BipedRunConfig(steps=40))


FULL = Config()
FAST = Config(BipedRunConfig(steps=3))


class Result(StudyResult):
    """Both runs (``run = (on, off)``) and the comparison summary."""

    @property
    def on(self) -> BipedRunResult:
        """The run with trunk control."""
        return self.run[0]

    @property
    def off(self) -> BipedRunResult:
        """The run without it."""
        return self.run[1]


def run(config: Config = FULL) -> Result:
    """The run with trunk control, the run without, and the summary of both."""
    c = config.base
    on = run_biped(c)
    off = run_biped(replace(c, controller=replace(c.controller, trunk_control=False)))
    summary = {
        "speed_m_per_s": c.speed, "apex_height_m": c.apex_height, "steps": c.steps,
        "link_mass_kg": c.robot.link_mass,
        "trunk_control_on": {k: on.summary[k] for k in _KEYS},
        "trunk_control_off": {k: off.summary[k] for k in _KEYS},
    }  # fmt: skip
    return Result(config, (on, off), summary)


def plot(result: Result):
    """Apex pitch and pitch over time, on and off."""
    from runlab.viz.biped_plots import plot_trunk_comparison

    return plot_trunk_comparison(result.on, result.off)

"""The momentum-based foot placement on and off at constant speed (Secer & Cinar, Sec. IV-B).

Without the foot-placement offset the COM still tracks the SLIP, but nothing holds the trunk:
the summary counts the strides before ``|pitch| > 30 deg``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from runlab.biped import BipedParams, ControllerParams
from runlab.experiments.secer_cinar.biped_run import BipedRunConfig, BipedRunResult
from runlab.experiments.secer_cinar.biped_run import run as run_biped
from runlab.parameters import int_param, param, validate

_KEYS = ("steps_completed", "fell", "failure_reason", "apex_pitch_deg", "com_tracking_rms_m",
         "apex_height_error_max_m", "apex_speed_error_max_m_per_s",
         "steps_before_pitch_30deg", "time_to_pitch_30deg_s")  # fmt: skip


@dataclass(frozen=True)
class Config:
    """One constant-speed run, twice.

    Attributes
    ----------
    speed, apex_height : float
        Apex target [m/s], [m].
    steps : int
        Strides per run.
    robot : BipedParams
    """

    speed: float = param(2.0, unit="m/s")
    apex_height: float = param(0.8, unit="m", lo=0.0, lo_open=True)
    steps: int = int_param(40, lo=1)
    robot: BipedParams = field(default_factory=BipedParams)

    def __post_init__(self) -> None:
        validate(self)


FULL = Config()
FAST = Config(steps=3)


@dataclass
class Result:
    """Both runs and the comparison summary."""

    config: Config
    on: BipedRunResult
    off: BipedRunResult
    summary: dict


def run(config: Config = FULL) -> Result:
    """The run with trunk control, the run without, and the summary of both."""
    c = config
    base = BipedRunConfig(speed=c.speed, apex_height=c.apex_height, steps=c.steps, robot=c.robot)
    on = run_biped(base)
    off = run_biped(replace(base, controller=ControllerParams(trunk_control=False)))
    summary = {
        "speed_m_per_s": c.speed, "apex_height_m": c.apex_height, "steps": c.steps,
        "link_mass_kg": c.robot.link_mass,
        "trunk_control_on": {k: on.summary[k] for k in _KEYS},
        "trunk_control_off": {k: off.summary[k] for k in _KEYS},
    }  # fmt: skip
    return Result(c, on, off, summary)


def plot(result: Result):
    """Apex pitch and pitch over time, on and off."""
    from runlab.viz.biped_plots import plot_trunk_comparison

    return plot_trunk_comparison(result.on, result.off)

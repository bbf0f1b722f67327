"""Steady-state running over speeds and link masses (Secer & Cinar, Fig. 4; the proposed
controller's half).

Each cell runs :mod:`runlab.experiments.secer_cinar.biped_run` at a constant apex target
(through :func:`runlab.sweep.sweep`) and reports
the postural deviation: the largest ``|th|`` at the apexes from stride ``settle`` on. The
paper's claim for its controller is zero steady-state deviation everywhere (integral action).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from runlab.biped import BipedParams, ControllerParams
from runlab.errors import InvalidParameter
from runlab.experiments.secer_cinar import biped_run
from runlab.parameters import bool_param, int_param, param, tuple_param, validate
from runlab.sweep import sweep


@dataclass(frozen=True)
class SweepConfig:
    """The grid of Fig. 4.

    Attributes
    ----------
    speeds : tuple of float
        Apex speed targets [m/s] (Fig. 4: 0 to 4).
    link_masses : tuple of float
        ``m_l`` [kg] (Fig. 4: 0.25 to 2.5).
    apex_height : float
        [m] (Fig. 4: 0.8).
    steps : int
        Strides per cell.
    settle : int
        First stride counted in the deviation.
    trunk_control : bool
    """

    speeds: tuple[float, ...] = tuple_param((0.0, 1.0, 2.0, 3.0, 4.0), unit="m/s",
                                            source="Fig. 4")  # fmt: skip
    link_masses: tuple[float, ...] = tuple_param((0.25, 0.5, 1.0, 1.5, 2.0, 2.5), unit="kg",
                                                 lo=0.0, lo_open=True, hi=100.0,
                                                 source="Fig. 4")  # fmt: skip
    apex_height: float = param(0.8, unit="m", lo=0.0, lo_open=True, source="Fig. 4")
    steps: int = int_param(50, lo=1)
    settle: int = int_param(15, lo=0)
    trunk_control: bool = bool_param(True)
    jobs: int = int_param(1, lo=1, hi=256, doc="worker processes")

    def __post_init__(self) -> None:
        validate(self)
        if self.settle >= self.steps:
            raise InvalidParameter(
                "SweepConfig.settle", self.settle, f"an integer in [0, {self.steps})"
            )
        self.cells()  # validates every cell here, not in the worker processes

    def cells(self) -> list[biped_run.BipedRunConfig]:
        """One run config per (link mass, speed), link masses outermost."""
        ctrl = ControllerParams(trunk_control=self.trunk_control)
        return [biped_run.BipedRunConfig(speed=v, apex_height=self.apex_height,
                                         steps=self.steps, robot=BipedParams(link_mass=m),
                                         controller=ctrl)
                for m in self.link_masses for v in self.speeds]  # fmt: skip


FULL = SweepConfig()
FAST = SweepConfig(speeds=(0.0, 2.0), link_masses=(0.5,), steps=4, settle=1)


@dataclass
class Result:
    """The grid's summary (``cells`` in grid order)."""

    config: SweepConfig
    summary: dict


def _cell(cfg: SweepConfig, rc: biped_run.BipedRunConfig, s: dict) -> dict:
    pitch = np.abs(s["apex_pitch_deg"][cfg.settle:])
    return {
        "speed_m_per_s": rc.speed, "link_mass_kg": rc.robot.link_mass,
        "steps_completed": s["steps_completed"], "fell": s["fell"],
        "failure_reason": s["failure_reason"],
        "pitch_deviation_deg": float(pitch.max()) if pitch.size else None,
        "apex_height_error_max_m": s["apex_height_error_max_m"],
        "apex_speed_error_max_m_per_s": s["apex_speed_error_max_m_per_s"],
        "com_tracking_rms_m": s["com_tracking_rms_m"],
        "max_friction_ratio": s["max_friction_ratio"],
    }  # fmt: skip


def run(config: SweepConfig = FULL, progress: Callable[[int], None] | None = None) -> Result:
    """Run every (link mass, speed) cell; ``config.jobs > 1`` runs cells in worker processes."""
    cells = config.cells()
    summaries = sweep(biped_run, cells, jobs=config.jobs, progress=progress)
    rows = [_cell(config, rc, s) for rc, s in zip(cells, summaries, strict=True)]
    summary = {
        "config": {"speeds_m_per_s": list(config.speeds),
                   "link_masses_kg": list(config.link_masses),
                   "apex_height_m": config.apex_height, "steps": config.steps,
                   "settle": config.settle, "trunk_control": config.trunk_control},
        "cells": rows,
        "all_completed": all(not c["fell"] for c in rows),
    }  # fmt: skip
    return Result(config, summary)


def plot(result: Result):
    """Postural deviation against speed, one line per link mass (as Fig. 4)."""
    import matplotlib.pyplot as plt

    summary = result.summary
    cfg = summary["config"]
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    for m in cfg["link_masses_kg"]:
        cells = [c for c in summary["cells"] if c["link_mass_kg"] == m]
        dev = [c["pitch_deviation_deg"] if not c["fell"] else np.nan for c in cells]
        ax.plot([c["speed_m_per_s"] for c in cells], dev, "o-", label=f"m_l = {m:g} kg")
        for c in cells:
            if c["fell"]:
                ax.plot(c["speed_m_per_s"], 0.0, "kx")
    ax.set_xlabel("apex speed [m/s]")
    ax.set_ylabel(f"max |pitch| at apex from stride {cfg['settle']} [deg]")
    ctrl = "trunk control on" if cfg["trunk_control"] else "trunk control off"
    ax.set_title(f"Postural deviation, apex {cfg['apex_height_m']:g} m, {ctrl} (x: fell)")
    ax.legend(fontsize=8, ncol=2)
    return fig

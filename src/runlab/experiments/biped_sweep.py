"""Steady-state running over speeds and link masses (Secer & Cinar, Fig. 4; the proposed
controller's half).

Each cell runs :func:`runlab.experiments.biped_run.run` at a constant apex target and reports
the postural deviation: the largest ``|th|`` at the apexes from stride ``settle`` on. The
paper's claim for its controller is zero steady-state deviation everywhere (integral action).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from runlab.biped.params import BipedParams
from runlab.errors import InvalidParameter
from runlab.experiments.biped_run import BipedRunConfig, run
from runlab.experiments.outputs import write_outputs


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

    speeds: tuple[float, ...] = (0.0, 1.0, 2.0, 3.0, 4.0)
    link_masses: tuple[float, ...] = (0.25, 0.5, 1.0, 1.5, 2.0, 2.5)
    apex_height: float = 0.8
    steps: int = 50
    settle: int = 15
    trunk_control: bool = True

    def __post_init__(self) -> None:
        for name in ("speeds", "link_masses"):
            vals = getattr(self, name)
            if not isinstance(vals, Sequence) or len(vals) == 0:
                raise InvalidParameter(f"SweepConfig.{name}", vals, "a non-empty list of numbers")
            object.__setattr__(self, name, tuple(float(v) for v in vals))
        if not (isinstance(self.settle, int) and 0 <= self.settle < self.steps):
            raise InvalidParameter(
                "SweepConfig.settle", self.settle, f"an integer in [0, {self.steps})"
            )
        # Validate every cell here, not in the worker processes.
        for v in self.speeds:
            BipedRunConfig(speed=v, apex_height=self.apex_height, steps=self.steps)
        for m in self.link_masses:
            BipedParams(link_mass=m)


def _cell(args: tuple) -> dict:
    speed, link_mass, cfg = args
    rc = BipedRunConfig(speed=speed, apex_height=cfg.apex_height, steps=cfg.steps,
                        link_mass=link_mass, trunk_control=cfg.trunk_control)  # fmt: skip
    s = run(rc).summary
    pitch = np.abs(s["apex_pitch_deg"][cfg.settle:])
    return {
        "speed_m_per_s": speed, "link_mass_kg": link_mass,
        "steps_completed": s["steps_completed"], "fell": s["fell"],
        "failure_reason": s["failure_reason"],
        "pitch_deviation_deg": float(pitch.max()) if pitch.size else None,
        "apex_height_error_max_m": s["apex_height_error_max_m"],
        "apex_speed_error_max_m_per_s": s["apex_speed_error_max_m_per_s"],
        "com_tracking_rms_m": s["com_tracking_rms_m"],
        "max_friction_ratio": s["max_friction_ratio"],
    }  # fmt: skip


def sweep(config: SweepConfig = SweepConfig(), jobs: int = 1,
          progress: Callable[[int], None] | None = None) -> dict:  # fmt: skip
    """Run every (link mass, speed) cell; ``jobs > 1`` runs cells in worker processes.

    Returns a JSON-ready dict with ``cells`` (one per cell, in grid order) and the grid.
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InvalidParameter("jobs", jobs, "an integer >= 1")
    work = [(v, m, config) for m in config.link_masses for v in config.speeds]
    cells = []
    if jobs == 1:
        for item in work:
            cells.append(_cell(item))
            if progress is not None:
                progress(len(cells))
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            for cell in pool.map(_cell, work):
                cells.append(cell)
                if progress is not None:
                    progress(len(cells))
    return {
        "config": {"speeds_m_per_s": list(config.speeds),
                   "link_masses_kg": list(config.link_masses),
                   "apex_height_m": config.apex_height, "steps": config.steps,
                   "settle": config.settle, "trunk_control": config.trunk_control},
        "cells": cells,
        "all_completed": all(not c["fell"] for c in cells),
    }  # fmt: skip


def plot(result: dict):
    """Postural deviation against speed, one line per link mass (as Fig. 4)."""
    import matplotlib.pyplot as plt

    cfg = result["config"]
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    for m in cfg["link_masses_kg"]:
        cells = [c for c in result["cells"] if c["link_mass_kg"] == m]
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


def write(result: dict, out_dir: str | Path, stem: str = "biped_sweep") -> dict:
    """Write ``<stem>.png`` and ``<stem>.json``."""
    return write_outputs(plot(result), result, out_dir, stem)

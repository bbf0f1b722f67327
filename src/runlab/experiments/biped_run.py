"""Closed-loop running of the full-order planar biped (Secer & Cinar, Secs. III-IV, Fig. 5).

``run(config)`` simulates the biped under the task-space SLIP embedding, with or without
the momentum-based foot placement, toward a constant apex target or the 50-step transient
schedule of Fig. 5, and returns the result with a JSON-ready summary.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from runlab.biped.controller import ControllerParams, SlipEmbeddingController, initial_state
from runlab.biped.model import TH, PlanarBiped
from runlab.biped.params import BipedParams
from runlab.biped.simulate import BipedResult, SimOptions, simulate
from runlab.errors import InvalidParameter
from runlab.experiments.outputs import write_outputs
from runlab.slip.params import ApexState
from runlab.slip.schedule import transient_fig5


@dataclass(frozen=True)
class BipedRunConfig:
    """A biped running experiment.

    Attributes
    ----------
    speed, apex_height : float
        Constant apex target [m/s], [m] (also the initial apex), unless ``schedule`` is
        ``"transient"`` (Fig. 5: starts hopping in place at 0.9 m).
    steps : int
        Number of strides (apex to apex).
    link_mass : float
        ``m_l`` [kg].
    trunk_control : bool
        Momentum-based foot placement on (the paper's controller) or off.
    schedule : str
        ``"constant"`` or ``"transient"``.
    controller : ControllerParams
    sim : SimOptions
    """

    speed: float = 2.0
    apex_height: float = 0.8
    steps: int = 50
    link_mass: float = 0.5
    trunk_control: bool = True
    schedule: str = "constant"
    controller: ControllerParams = field(default_factory=ControllerParams)
    sim: SimOptions = field(default_factory=SimOptions)

    def __post_init__(self) -> None:
        if self.schedule not in ("constant", "transient"):
            raise InvalidParameter("schedule", self.schedule, "'constant' or 'transient'")
        if isinstance(self.steps, bool) or not isinstance(self.steps, int) or self.steps < 1:
            raise InvalidParameter("steps", self.steps, "an integer >= 1")
        ApexState(self.apex_height, self.speed)  # validates the numbers


@dataclass
class BipedRun:
    """Result of :func:`run`."""

    config: BipedRunConfig
    robot: PlanarBiped
    controller: SlipEmbeddingController
    sim: BipedResult
    targets: list[ApexState]
    summary: dict


def targets_for(config: BipedRunConfig) -> tuple[ApexState, list[ApexState]]:
    """Initial apex and one target per stride."""
    if config.schedule == "transient":
        tg = transient_fig5()
        if config.steps < len(tg):
            tg = tg[: config.steps]
        else:
            tg = tg + [tg[-1]] * (config.steps - len(tg))
        return ApexState(0.9, 0.0), tg
    target = ApexState(config.apex_height, config.speed)
    return target, [target] * config.steps


def run(config: BipedRunConfig = BipedRunConfig(),
        progress: Callable[[int], None] | None = None) -> BipedRun:  # fmt: skip
    """Simulate ``config.steps`` strides; a fall ends the run early (see the summary)."""
    robot = PlanarBiped(BipedParams(link_mass=config.link_mass))
    start, targets = targets_for(config)
    params = ControllerParams(**{**config.controller.__dict__,
                                 "trunk_control": config.trunk_control})  # fmt: skip
    ctrl = SlipEmbeddingController(robot, targets, params=params)
    q0, v0 = initial_state(robot, start)
    t_end = 2.0 + 1.5 * config.steps

    def stop() -> bool:
        if progress is not None:
            progress(min(ctrl.k, config.steps))
        return ctrl.k >= config.steps and len(ctrl.strides) > config.steps

    wall0 = time.perf_counter()
    res = simulate(robot, ctrl, q0, v0, t_end, options=config.sim, stop=stop)
    wall = time.perf_counter() - wall0
    return BipedRun(config, robot, ctrl, res, targets, _summary(config, ctrl, res, targets, wall))


def _summary(cfg, ctrl: SlipEmbeddingController, res: BipedResult, targets, wall) -> dict:
    # The start (an apex) and the apexes located by the simulator.
    q0, v0 = res.q[0], res.v[0]
    start = {"t": 0.0, "q": q0, "com": ctrl.robot.com(q0), "vcom": ctrl.robot.com_velocity(q0, v0)}
    apexes = ([start] + [a for a in res.apexes if a["t"] > 1e-9])[: cfg.steps + 1]
    pitch = [math.degrees(a["q"][TH]) for a in apexes]
    height = [float(a["com"][1]) for a in apexes]
    speed = [float(a["vcom"][0]) for a in apexes]
    n = len(apexes) - 1
    h_err = [height[k] - targets[k - 1].height for k in range(1, n + 1)]
    v_err = [speed[k] - targets[k - 1].speed for k in range(1, n + 1)]
    # Strides completed (apexes reached) before |th| first exceeds 30 deg, from the time series.
    beyond = np.flatnonzero(np.abs(res.q[:, TH]) > math.radians(30.0))
    t30 = float(res.t[beyond[0]]) if beyond.size else None
    over30 = None if t30 is None else sum(1 for a in apexes[1:] if a["t"] < t30)
    fr = res.friction_ratio
    from_15 = slice(15, None)
    stance = np.asarray(ctrl.stance_errors)
    return {
        "config": {
            "speed_m_per_s": cfg.speed, "apex_height_m": cfg.apex_height, "steps": cfg.steps,
            "link_mass_kg": cfg.link_mass, "trunk_control": cfg.trunk_control,
            "schedule": cfg.schedule, "control_rate_hz": 1.0 / cfg.sim.dt,
            "eigenvalues": list(cfg.controller.eigenvalues),
        },
        "steps_completed": n,
        "fell": res.failure is not None,
        "failure_reason": res.failure,
        "failure_message": res.failure_message,
        "failure_time_s": res.failure_time,
        "apex_pitch_deg": pitch,
        "apex_height": height,
        "apex_speed": speed,
        "target_height": [t.height for t in targets[:n]],
        "target_speed": [t.speed for t in targets[:n]],
        "apex_height_error_max_m": max(map(abs, h_err), default=0.0),
        "apex_speed_error_max_m_per_s": max(map(abs, v_err), default=0.0),
        "apex_pitch_max_deg_from_step_15": max(map(abs, pitch[from_15]), default=None),
        "steps_before_pitch_30deg": over30,
        "time_to_pitch_30deg_s": t30,
        "dx_u_m": [s.dx_u for s in ctrl.strides[: cfg.steps]],
        "com_tracking_rms_m": float(np.sqrt(np.mean(stance**2))) if stance.size else None,
        "max_friction_ratio": float(np.nanmax(fr)) if np.any(np.isfinite(fr)) else 0.0,
        "max_constraint_drift_m": res.max_constraint_drift,
        "max_touchdown_foot_error_m": max(map(abs, ctrl.foot_errors), default=0.0),
        "sim_time_s": res.sim_time_s,
        "wall_time_s": wall,
        "real_time_factor": res.sim_time_s / wall if wall > 0 else None,
    }


def write(result: BipedRun, out_dir: str | Path, stem: str = "biped_run",
          animate: str | Path | None = None) -> dict:  # fmt: skip
    """Write the figures (``<stem>_apex.png``, ``<stem>_forces.png``), the summary
    (``<stem>.json``) and optionally an animation; returns the paths."""
    from runlab.viz.biped_plots import plot_apex, plot_forces
    from runlab.viz.style import save

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {
        "apex_figure": str(save(plot_apex(result), out / f"{stem}_apex.png")),
        "forces_figure": str(save(plot_forces(result), out / f"{stem}_forces.png")),
    }
    js = out / f"{stem}.json"
    js.write_text(json.dumps(result.summary, indent=2))
    paths["summary"] = str(js)
    if animate is not None:
        from runlab.viz.animate import animate_biped

        paths["animation"] = str(animate_biped(result, animate))
    return paths


def compare_trunk_control(speed: float = 2.0, apex_height: float = 0.8, steps: int = 40,
                          link_mass: float = 0.5) -> tuple[BipedRun, BipedRun, dict]:  # fmt: skip
    """The same constant-speed run with and without the momentum-based foot placement.

    Returns ``(on, off, summary)``; the summary holds both runs' apex pitch and COM tracking,
    and the strides the uncontrolled trunk lasts before ``|th| > 30 deg``.
    """
    on = run(BipedRunConfig(speed=speed, apex_height=apex_height, steps=steps,
                            link_mass=link_mass))  # fmt: skip
    off = run(BipedRunConfig(speed=speed, apex_height=apex_height, steps=steps,
                             link_mass=link_mass, trunk_control=False))  # fmt: skip
    keys = ("steps_completed", "fell", "failure_reason", "apex_pitch_deg", "com_tracking_rms_m",
            "apex_height_error_max_m", "apex_speed_error_max_m_per_s",
            "steps_before_pitch_30deg", "time_to_pitch_30deg_s")  # fmt: skip
    summary = {
        "speed_m_per_s": speed, "apex_height_m": apex_height, "steps": steps,
        "link_mass_kg": link_mass,
        "trunk_control_on": {k: on.summary[k] for k in keys},
        "trunk_control_off": {k: off.summary[k] for k in keys},
    }  # fmt: skip
    return on, off, summary


def write_comparison(on: BipedRun, off: BipedRun, summary: dict, out_dir: str | Path,
                     stem: str = "biped_trunk_on_off") -> dict:  # fmt: skip
    """Write ``<stem>.png`` (apex pitch and pitch over time, on and off) and ``<stem>.json``."""
    from runlab.viz.biped_plots import plot_trunk_comparison

    return write_outputs(plot_trunk_comparison(on, off), summary, out_dir, stem)

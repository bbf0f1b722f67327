"""Closed-loop running of the full-order planar biped (Secer & Cinar, Secs. III-IV, Fig. 5).

The biped runs under the task-space SLIP embedding, with or without the momentum-based foot
placement, toward a constant apex target or the 50-step transient schedule of Fig. 5
(:func:`runlab.biped.run`); this module adds the summary and the figures.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from runlab.biped.controller_params import ControllerParams
from runlab.biped.coordinates import TH
from runlab.biped.gait import GAITS, Gait, run_gait, start_apex
from runlab.biped.options import SimOptions
from runlab.biped.params import BipedParams
from runlab.errors import InvalidParameter
from runlab.experiments.outputs import write_outputs
from runlab.experiments.result import Result
from runlab.parameters import bool_param, choice_param, int_param, param, validate
from runlab.slip.params import ApexState
from runlab.slip.schedule import transient_fig5
from runlab.units import deg, rad

if TYPE_CHECKING:
    from runlab.biped import BipedRun, PlanarBiped

#: The two controllers that Figs. 4 and 5 compare.
STRATEGIES = ("momentum", "tslip-vppc")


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
    schedule : str
        ``"constant"`` or ``"transient"``.
    robot : BipedParams
        The robot (Fig. 4 sweeps ``link_mass``).
    controller : ControllerParams
        Gains and contact shaping (shared by both strategies); ``trunk_control`` turns the
        momentum-based foot placement on or off.
    strategy : str
        ``"momentum"`` (Secer & Cinar's dead-beat SLIP with momentum-based foot placement) or
        ``"tslip-vppc"`` (the baseline, :mod:`runlab.biped.tslip_vppc`).
    sim : SimOptions
    vpp_above : bool
        TSLIP-VPPC only: keep the virtual pivot above the COM (the paper's "pendulum
        suspended from a pivot"; runlab's default lets it go below).
    apex_replan : bool
        TSLIP-VPPC only: plan the stride again at the apex from the measured pitch (runlab's
        default), or keep the stride planned at liftoff. The paper states neither choice.
    """

    speed: float = param(2.0, unit="m/s", source="Fig. 4 grid")
    apex_height: float = param(0.8, unit="m", lo=0.0, lo_open=True, hi=2.0, source="Fig. 4")
    steps: int = int_param(50, lo=1, hi=1000, source="Fig. 4-5: 50 strides",
                           doc="at most 1000 (the time series take about 0.3 MB a stride)")
    schedule: str = choice_param("constant", ("constant", "transient"))
    robot: BipedParams = field(default_factory=BipedParams)
    controller: ControllerParams = field(default_factory=ControllerParams)
    strategy: str = choice_param("momentum", STRATEGIES, source="Secs. IV-A, IV-B")
    sim: SimOptions = field(default_factory=SimOptions)
    vpp_above: bool = bool_param(False, source="not stated in the paper")
    apex_replan: bool = bool_param(True, source="not stated in the paper")
    gait: str = choice_param("paper", GAITS, source="issue 23",
                             doc="paper: runlab's reading of the paper's gait (k = 25 kN/m, "
                             "l0 = 0.65 m, apex_height); atrias: the gait designed within the "
                             "actuators' envelope (runlab.biped.gait), whose own apex height "
                             "replaces apex_height")  # fmt: skip

    def __post_init__(self) -> None:
        validate(self)
        if self.strategy != "tslip-vppc":
            for name, default in (("vpp_above", False), ("apex_replan", True)):
                if getattr(self, name) != default:
                    raise InvalidParameter(f"BipedRunConfig.{name}", getattr(self, name),
                                           f"{default} unless strategy is 'tslip-vppc'")


FULL = BipedRunConfig()
FAST = BipedRunConfig(steps=4)


class BipedRunResult(Result):
    """Result of :func:`run`: the config, the library :class:`~runlab.biped.BipedRun` and
    its summary."""
    @property
    def sim(self):
        """The simulation's time series (:class:`~runlab.biped.BipedResult`)."""
        return self.run.sim

    @property
    def robot(self) -> PlanarBiped:
        return self.run.robot


def gait_for(config: BipedRunConfig) -> Gait:
    """The gait ``config`` runs (:func:`runlab.biped.gait.run_gait`): for the transient, the
    designed gait carries the schedule's own strides."""
    strides = None
    if config.gait != "paper" and config.schedule == "transient":
        start, tg = _transient(config.steps)
        strides = list(zip([start, *tg[:-1]], tg, strict=True))
    return run_gait(config.gait, config.robot, config.speed, config.apex_height, strides,
                    config.sim.actuators)  # fmt: skip


def _transient(steps: int) -> tuple[ApexState, list[ApexState]]:
    tg = transient_fig5()
    tg = tg[:steps] if steps < len(tg) else tg + [tg[-1]] * (steps - len(tg))
    return ApexState(0.9, 0.0), tg


def targets_for(config: BipedRunConfig,
                gait: Gait | None = None) -> tuple[ApexState, list[ApexState]]:  # fmt: skip
    """Initial apex and one target per stride (a constant target at ``gait``'s apex height,
    default ``config.apex_height``)."""
    if config.schedule == "transient":
        return _transient(config.steps)
    target = ApexState(config.apex_height if gait is None else gait.apex_height, config.speed)
    start = target if gait is None else start_apex(gait, target)
    return start, [target] * config.steps


def run(config: BipedRunConfig = FULL,
        progress: Callable[[int], None] | None = None) -> BipedRunResult:  # fmt: skip
    """Simulate ``config.steps`` strides; a fall ends the run early (see the summary)."""
    import time

    from runlab import biped
    from runlab.biped import PlanarBiped
    from runlab.biped.gait import gait_controller, start_legs
    from runlab.biped.sensors import controller_params

    gait = gait_for(config)
    start, targets = targets_for(config, gait)
    robot = PlanarBiped(config.robot)
    wall0 = time.perf_counter()
    params = controller_params(config.controller, config.sim.sensors)  # acting on an estimate
    ctrl = gait_controller(robot, targets, gait, config.strategy, params,
                           config.sim.dynamics, config.vpp_above, config.apex_replan)
    r = biped.run(robot, targets, controller=ctrl, options=config.sim, start=start,
                  progress=progress, leg_length=start_legs(robot, gait))  # fmt: skip
    wall = time.perf_counter() - wall0
    return BipedRunResult(config, r, {**summarize(config, r, wall), "gait": gait.as_dict()})


def summarize(cfg: BipedRunConfig, r: BipedRun, wall: float) -> dict:
    """The JSON-ready summary of a run (apex states, errors, tracking, failure, joint loads)."""
    from runlab.biped.actuators import actuation

    res = r.sim
    apexes = r.apexes()
    pitch = [deg(a["q"][TH]) for a in apexes]
    height = [float(a["com"][1]) for a in apexes]
    speed = [float(a["vcom"][0]) for a in apexes]
    targets = r.targets
    n = len(apexes) - 1
    h_err = [height[k] - targets[k - 1].height for k in range(1, n + 1)]
    v_err = [speed[k] - targets[k - 1].speed for k in range(1, n + 1)]
    # Strides completed (apexes reached) before |th| first exceeds 30 deg, from the time series.
    beyond = np.flatnonzero(np.abs(res.q[:, TH]) > rad(30.0))
    t30 = float(res.t[beyond[0]]) if beyond.size else None
    over30 = None if t30 is None else sum(1 for a in apexes[1:] if a["t"] < t30)
    fr = res.friction_ratio
    from_15 = slice(15, None)
    stance = res.tracking_errors()
    f = res.failure
    return {
        "config": {
            # The transient sets its own targets (Fig. 5): no constant speed or height.
            "speed_m_per_s": cfg.speed if cfg.schedule == "constant" else None,
            "apex_height_m": cfg.apex_height if cfg.schedule == "constant" else None,
            "steps": cfg.steps,
            "link_mass_kg": cfg.robot.link_mass, "trunk_control": cfg.controller.trunk_control,
            "schedule": cfg.schedule, "control_rate_hz": 1.0 / cfg.sim.dt,
            "eigenvalues": list(cfg.controller.eigenvalues), "controller": cfg.strategy,
            "vpp_above": cfg.vpp_above, "apex_replan": cfg.apex_replan,
        },
        "steps_completed": n,
        "fell": r.fell,
        "failure_reason": f.reason if f else None,
        "failure_message": f.message if f else None,
        "failure_time_s": f.time if f else None,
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
        "dx_u_m": [s.dx_u for s in r.strides[: cfg.steps]],
        "vpp_distance_m": [None if s.vpp is None else s.vpp[1] for s in r.strides[: cfg.steps]],
        "vpp_angle_rad": [None if s.vpp is None else s.vpp[0] for s in r.strides[: cfg.steps]],
        "deadbeat_exact": [bool(s.exact) for s in r.strides[: cfg.steps]],
        "rms_pitch_deg": float(deg(np.sqrt(np.mean(res.q[:, TH] ** 2)))),
        "com_tracking_rms_m": float(np.sqrt(np.mean(stance**2))) if stance.size else None,
        "max_friction_ratio": float(np.nanmax(fr)) if np.any(np.isfinite(fr)) else 0.0,
        "max_constraint_drift_m": res.max_constraint_drift,
        "control": cfg.sim.control,
        "plant": cfg.sim.plant,
        "sensors": cfg.sim.sensors.as_dict() if cfg.sim.sensors.enabled else None,
        "estimation_error": res.estimation,
        "engine": res.engine,
        "engine_reason": res.engine_reason,
        "max_penetration_m": res.max_penetration,
        "max_loop_error_m": res.max_loop_error,
        **actuation(res.tau, res.v, cfg.sim.actuators),
        "max_touchdown_foot_error_m": max(map(abs, r.foot_errors), default=0.0),
        "sim_time_s": res.sim_time_s,
        "wall_time_s": wall,
        "real_time_factor": res.sim_time_s / wall if wall > 0 else None,
    }  # fmt: skip


def plot(result: BipedRunResult) -> dict:
    """``{"apex": apex states per stride (Fig. 5), "forces": torques, ground force, pitch}``."""
    from runlab.viz.biped_plots import plot_apex, plot_forces

    return {"apex": plot_apex(result), "forces": plot_forces(result)}


def write(result: BipedRunResult, out_dir: str | Path, stem: str = "biped_run",
          animate: str | Path | None = None) -> dict:  # fmt: skip
    """Write the figures (``<stem>_apex.png``, ``<stem>_forces.png``), the summary
    (``<stem>.json``) and optionally an animation; returns the paths."""
    paths = write_outputs(plot(result), result.summary, out_dir, stem)
    if animate is not None:
        from runlab.viz.animate import animate_biped

        paths["animation"] = str(animate_biped(result.run, animate))
    return paths

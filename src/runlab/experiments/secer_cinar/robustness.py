"""Robustness study of the biped controllers: N seeded 50-stride runs under a disturbance.

The disturbances:

- ``model-error``: the controller's model of the robot off from the plant's. Each seed
  draws, for the trunk mass, the trunk inertia and the leg links' mass, a sign; the
  controller's value is the plant's times ``1 + sign * magnitude`` (``magnitude`` 0.1 is
  +-10%). The plant is the nominal robot. Both controllers (momentum, TSLIP-VPPC) plan with
  the erroneous model (its total mass, its trunk inertia), and their task-space law uses its
  mass matrix and bias forces.
- ``ground-step``: the plant's ground steps by ``+-magnitude`` [m] (a random sign) at a
  random stride ``k`` in ``[5, steps - 5]``: the edge is at the COM's ``x`` of the nominal
  run's ``k``-th apex, so the next touchdown lands on the new level. The controller is not
  told: it planned for flat ground, and learns of the step when a foot lands on it
  (``ControllerParams.replan``).
- ``push``: a horizontal push on the hip of ``+-magnitude`` [N s] (a random sign), an
  impulse at a random phase of a random stride ``k`` in ``[5, steps - 5]`` (between the
  nominal run's ``k``-th and ``k+1``-th apexes).
- ``noise``: Gaussian sensor noise of standard deviation ``magnitude`` [rad] on the four
  joint angles and the trunk pitch, and ``100 magnitude`` [rad/s] on their rates (a
  difference over 10 ms), drawn with the seed.
- ``delay``: the controller sees the state ``magnitude`` ticks old (an integer; the runs do
  not depend on the seed).
- ``sensors``: the controller sees only the state estimate from the robot's sensors
  (:mod:`runlab.biped.sensors`: an MTi-1 class IMU, 14-bit motor encoders, contact detected
  two ticks late) at ``magnitude`` times the data-sheet noise, bias and quantum, drawn with
  the seed.

- ``hardware``: the hardware scenario (issue 23), everything a built robot meets at once:
  the designed gait (``gait="atrias"``), ATRIAS's actuator limits (the 600 N m clamp and
  the motor line, :class:`~runlab.biped.actuators.ActuatorParams`), the sensor model and
  its estimator at the data sheet (``sensors="mti1"``), one tick of delay on top, a +-10%
  model error drawn as for ``model-error``, and unforeseen ground: a step of ``+-magnitude``
  [m] (a random sign; the level a random walk kept within +-0.3 m) every 2 to 4 strides
  from stride 3 to 8 on, each edge at a nominal apex's COM ``x`` (at most
  :data:`~runlab.biped.options.GROUND_EDGES` edges; level after them). 100 strides, the
  swing clearance 0.25 m, the swing foot's forward motion ended 7 cm above the believed
  ground (:data:`HARDWARE`).

``sensors="mti1"`` puts the sensor model and its estimator under any other disturbance too
(not with ``noise``, the raw noise it replaces).

A run survives when it completes every stride. ``plant="mujoco"`` runs every case in
MuJoCo (:mod:`runlab.biped.mujoco_plant`), where a push is a one-tick force pulse.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from runlab.biped.coordinates import TH
from runlab.biped.gait import GAITS, run_gait
from runlab.biped.options import PLANTS
from runlab.biped.params import BipedParams
from runlab.biped.sensors import PRESETS
from runlab.errors import InvalidParameter
from runlab.experiments.result import Result
from runlab.parameters import choice_param, int_param, is_number, param, validate
from runlab.units import deg

DISTURBANCES = ("model-error", "ground-step", "push", "noise", "delay", "sensors", "hardware")
# Largest magnitude per disturbance (the unit is the disturbance's own).
MAGNITUDE_LIMITS = {"model-error": 0.9, "ground-step": 0.3, "push": 500.0, "noise": 0.1,
                    "delay": 10.0, "sensors": 100.0, "hardware": 0.3}  # fmt: skip
#: The hardware scenario's model error [-] and delay on top of the sensors [ticks].
HARDWARE_MODEL_ERROR, HARDWARE_DELAY = 0.1, 1
#: Its strides between ground steps (inclusive), and the stride of the first.
HARDWARE_GAPS, HARDWARE_FIRST = (2, 4), (3, 8)
CONTROLLERS = ("momentum", "tslip-vppc")


@dataclass(frozen=True)
class RobustnessConfig:
    """One robustness case.

    Attributes
    ----------
    disturbance : str
        One of :data:`DISTURBANCES` (the module's list).
    magnitude : float
        ``model-error``: relative error of the controller's masses and inertia [-] (0.1:
        +-10%); ``ground-step``: the step's height [m]; ``push``: the impulse [N s];
        ``noise``: the angle noise's standard deviation [rad]; ``delay``: ticks (an
        integer); ``sensors``: the multiple of the data sheet's noise [-]; ``hardware``:
        the height of its ground steps [m].
    seeds : int
        Runs, with seeds ``0 .. seeds - 1``.
    steps : int
        Strides per run.
    controller : str
        ``"momentum"`` or ``"tslip-vppc"``.
    speed, apex_height : float
        Constant apex target [m/s], [m].
    robot : BipedParams
        The plant.
    plant : str
        ``"runlab"`` or ``"mujoco"`` (:class:`~runlab.biped.options.SimOptions`).
    sensors : str
        ``"none"`` or ``"mti1"``: the sensor model and estimator under the disturbance.
    clearance : float or None
        The swing foot's clearance [m] (``ControllerParams.clearance``); None: the default,
        0.08 m. A foot lifted higher steps over an unseen step up.
    settle_height : float or None
        Height above the believed ground at which the swing foot ends its forward motion
        and descends vertically [m] (``ControllerParams.settle_height``); None: the
        default, 0 (off). A foot still moving forward as it meets an unseen step up strikes
        its riser.
    gait : str
        ``"paper"`` or ``"atrias"`` (:func:`runlab.biped.gait.run_gait`).
    """

    disturbance: str = choice_param("model-error", DISTURBANCES)
    magnitude: float = param(0.1, unit="-", lo=0.0, hi=500.0)
    seeds: int = int_param(10, lo=1, hi=1000)
    steps: int = int_param(50, lo=1, hi=1000)
    controller: str = choice_param("momentum", CONTROLLERS)
    speed: float = param(2.0, unit="m/s", lo=0.0, hi=6.0)
    apex_height: float = param(0.8, unit="m", lo=0.3, hi=2.0)
    robot: BipedParams = field(default_factory=BipedParams)
    plant: str = choice_param("runlab", PLANTS)
    sensors: str = choice_param("none", PRESETS, source="issue 23",
                                doc="none: the controller sees the state; mti1: the "
                                "state estimate from the sensor model "
                                "(runlab.biped.sensors)")  # fmt: skip
    clearance: float | None = None
    settle_height: float | None = None
    gait: str = choice_param("paper", GAITS, source="issue 23",
                             doc="paper: the paper's gait at apex_height; atrias: the gait "
                             "designed for the speed within ATRIAS's envelope "
                             "(runlab.biped.gait), at its own apex height")  # fmt: skip

    def __post_init__(self) -> None:
        validate(self)
        top = MAGNITUDE_LIMITS[self.disturbance]
        if not self.magnitude <= top or (self.disturbance == "delay"
                                         and self.magnitude != int(self.magnitude)):  # fmt: skip
            kind = "an integer" if self.disturbance == "delay" else "a number"
            raise InvalidParameter("magnitude", self.magnitude,
                                   f"{kind} in [0, {top:g}] for {self.disturbance}")  # fmt: skip
        for name, what in (("clearance", "a swing-foot clearance"),
                           ("settle_height", "a settle height")):
            value = getattr(self, name)
            if value is not None and not (is_number(value) and 0.0 <= value <= 0.5):
                raise InvalidParameter(name, value, f"None or {what} in [0, 0.5] [m]")
        if self.sensors != "none" and self.disturbance == "noise":
            raise InvalidParameter("sensors", self.sensors, "'none' with the raw 'noise' "
                                   "disturbance (the sensor model replaces it)")  # fmt: skip
        if self.disturbance == "hardware":
            for name, want in (("gait", "atrias"), ("sensors", "mti1")):
                if getattr(self, name) != want:
                    raise InvalidParameter(name, getattr(self, name),
                                           f"'{want}' in the hardware scenario")


FULL = RobustnessConfig()
#: The hardware scenario: +-5 cm steps, 100 strides, the designed gait, the sensor model,
#: the swing foot lifted 0.25 m (the 0.08 m default trips on unseen steps up; 30 seeds on
#: runlab's plant: 8, 21, 25, 28 and 27 survive at 0.12, 0.15, 0.2, 0.25 and 0.3 m, in
#: MuJoCo 22, 24 and 24 at 0.2, 0.25 and 0.3 m) and settled 7 cm up (the 5 cm steps and
#: 2 cm for the foot's tracking lag: a foot moving forward as it meets an unseen step's
#: top strikes its riser).
HARDWARE = RobustnessConfig(disturbance="hardware", magnitude=0.05, steps=100, gait="atrias",
                            sensors="mti1", clearance=0.25, settle_height=0.07)  # fmt: skip
FAST = RobustnessConfig(disturbance="ground-step", magnitude=0.05, seeds=2, steps=12)


def model_error(robot: BipedParams, magnitude: float, seed: int) -> BipedParams:
    """The controller's model for ``seed``: trunk mass, trunk inertia and link mass each
    scaled by ``1 + s magnitude`` with a random sign ``s``."""
    s = np.random.default_rng(seed).choice([-1.0, 1.0], size=3)
    return dataclasses.replace(
        robot,
        trunk_mass=robot.trunk_mass * (1.0 + s[0] * magnitude),
        trunk_inertia=robot.trunk_inertia * (1.0 + s[1] * magnitude),
        link_mass=robot.link_mass * (1.0 + s[2] * magnitude),
    )


def _run(cfg: RobustnessConfig, model: BipedParams, options=None, seed: int = 0):
    """One run of ``cfg``'s controller, built on ``model``, on the nominal plant (with
    ``cfg.sensors``, their noise drawn with ``seed``)."""
    from runlab import biped
    from runlab.biped import ControllerParams, PlanarBiped, SimOptions
    from runlab.biped.gait import gait_controller, start_apex, start_legs
    from runlab.biped.sensors import controller_params, preset
    from runlab.slip.params import ApexState

    options = dataclasses.replace(options or SimOptions(), plant=cfg.plant)
    if cfg.sensors != "none" and not options.sensors.enabled:
        options = dataclasses.replace(options, sensors=preset(cfg.sensors), sensor_seed=seed)
    # The gait is designed once, offline, on the nominal robot.
    gait = run_gait(cfg.gait, cfg.robot, cfg.speed, cfg.apex_height)
    targets = [ApexState(gait.apex_height, cfg.speed)] * cfg.steps
    given = {"clearance": cfg.clearance, "settle_height": cfg.settle_height}
    params = ControllerParams(**{k: v for k, v in given.items() if v is not None})
    params = controller_params(params, options.sensors)  # acting on an estimate
    ctrl = gait_controller(PlanarBiped(model), targets, gait, cfg.controller, params)
    plant = PlanarBiped(cfg.robot)
    return biped.run(plant, targets, controller=ctrl, options=options,
                     start=start_apex(gait, targets[0]), leg_length=start_legs(plant, gait))


def run_one(cfg: RobustnessConfig, seed: int) -> dict:
    """One seeded run: ``{"seed", "magnitude", "steps_completed", "fell", "max_pitch_deg",
    "failure_reason"}`` (and, for a ground step, its stride, height and edge)."""
    from runlab.biped import SimOptions

    if cfg.disturbance == "model-error":
        r, extra = _run(cfg, model_error(cfg.robot, cfg.magnitude, seed), seed=seed), {}
    elif cfg.disturbance == "sensors":
        from runlab.biped.sensors import SensorModel

        model = SensorModel(enabled=True, scale=cfg.magnitude)
        r = _run(cfg, cfg.robot, SimOptions(sensors=model, sensor_seed=seed), seed)
        extra = {}
    elif cfg.disturbance == "noise":
        m = cfg.magnitude
        r = _run(cfg, cfg.robot, SimOptions(encoder_noise=m, imu_noise=m, sensor_seed=seed,
                                            encoder_rate_noise=100 * m,
                                            imu_rate_noise=100 * m))  # fmt: skip
        extra = {}
    elif cfg.disturbance == "push":
        k, impulse, phase = push(cfg.steps, cfg.magnitude, seed)
        apexes = _nominal_apexes(cfg.controller, cfg.speed, cfg.apex_height, cfg.steps,
                                 cfg.robot, cfg.plant, cfg.gait, cfg.clearance,
                                 cfg.settle_height)  # fmt: skip
        t = apexes[k][0] + phase * (apexes[k + 1][0] - apexes[k][0])
        r = _run(cfg, cfg.robot, SimOptions(push_time=t, push_impulse=impulse), seed)
        extra = {"push_stride": k, "push_impulse_Ns": impulse, "push_time_s": t}
    elif cfg.disturbance == "hardware":
        from runlab.biped.actuators import ActuatorParams

        edges = hardware_ground(cfg, seed)
        options = SimOptions(actuators=ActuatorParams(), sensor_delay=HARDWARE_DELAY,
                             ground_profile=edges)  # fmt: skip
        r = _run(cfg, model_error(cfg.robot, HARDWARE_MODEL_ERROR, seed), options, seed)
        extra = {"ground_edges": [list(e) for e in edges],
                 "peak_torque_Nm": float(np.max(np.abs(r.sim.tau))) if len(r.sim.tau) else 0.0}
    elif cfg.disturbance == "delay":
        r, extra = _run(cfg, cfg.robot, SimOptions(sensor_delay=int(cfg.magnitude)), seed), {}
    else:
        k, height = ground_step(cfg.steps, cfg.magnitude, seed)
        x = _nominal_apexes(cfg.controller, cfg.speed, cfg.apex_height, cfg.steps,
                            cfg.robot, cfg.plant, cfg.gait, cfg.clearance,
                                 cfg.settle_height)[k][1]  # fmt: skip
        r = _run(cfg, cfg.robot, SimOptions(ground_step_x=x, ground_step_height=height), seed)
        extra = {"step_stride": k, "step_height_m": height, "step_x_m": x}
    return {
        "seed": seed, "magnitude": cfg.magnitude,
        # A run that did not fall ran all its strides (biped.run may stop at the last
        # stride's planned apex, a hair before the robot's own).
        "steps_completed": max(len(r.apexes()) - 1, 0) if r.fell else cfg.steps,
        "fell": r.fell, "max_pitch_deg": float(deg(np.max(np.abs(r.sim.q[:, TH])))),
        "failure_reason": r.failure.reason if r.failure else None, **extra,
        "estimation_error": r.sim.estimation,
    }  # fmt: skip


def ground_step(steps: int, magnitude: float, seed: int) -> tuple[int, float]:
    """The stride (``5 .. steps - 5``, or the middle of a short run) and the signed height
    [m] of the seed's ground step."""
    rng = np.random.default_rng(seed)
    k = int(rng.integers(5, steps - 4)) if steps >= 10 else steps // 2
    return k, float(rng.choice([-1.0, 1.0]) * magnitude)


def hardware_ground(cfg: RobustnessConfig, seed: int) -> tuple[tuple[float, float], ...]:
    """The seed's ground in the hardware scenario: ``(x, height)`` edges [m]
    (:attr:`~runlab.biped.options.SimOptions.ground_profile`) at the nominal run's apexes."""
    from runlab.biped.options import GROUND_EDGES

    rng = np.random.default_rng([int(seed), 0x6A7D])
    apexes = _nominal_apexes(cfg.controller, cfg.speed, cfg.apex_height, cfg.steps, cfg.robot,
                             cfg.plant, cfg.gait, cfg.clearance, cfg.settle_height)  # fmt: skip
    k = int(rng.integers(HARDWARE_FIRST[0], HARDWARE_FIRST[1] + 1))
    edges, level = [], 0.0
    while k < len(apexes) - 1 and len(edges) < GROUND_EDGES:
        sign = float(rng.choice([-1.0, 1.0]))
        if abs(level + sign * cfg.magnitude) > MAGNITUDE_LIMITS["hardware"] + 1e-12:
            sign = -sign  # the walk turns back at +-0.3 m
        level += sign * cfg.magnitude
        edges.append((apexes[k][1], level))
        k += int(rng.integers(HARDWARE_GAPS[0], HARDWARE_GAPS[1] + 1))
    return tuple(edges)


def push(steps: int, magnitude: float, seed: int) -> tuple[int, float, float]:
    """The stride, the signed impulse [N s] and the phase in [0, 1) of the seed's push."""
    k, signed = ground_step(steps, magnitude, seed)
    return k, signed, float(np.random.default_rng(seed + 1_000_003).uniform())


@functools.lru_cache(maxsize=8)
def _nominal_apexes(controller: str, speed: float, apex_height: float, steps: int,
                    robot: BipedParams, plant: str = "runlab", gait: str = "paper",
                    clearance: float | None = None, settle_height: float | None = None,
                    ) -> tuple[tuple[float, float], ...]:  # fmt: skip
    """Time [s] and COM ``x`` [m] at each apex of the undisturbed run."""
    cfg = RobustnessConfig(controller=controller, speed=speed, apex_height=apex_height,
                           steps=steps, robot=robot, plant=plant, gait=gait,
                           clearance=clearance, settle_height=settle_height)  # fmt: skip
    return tuple((float(a["t"]), float(a["com"][0])) for a in _run(cfg, robot).apexes())


def run(cfg: RobustnessConfig, progress: Callable[[int], None] | None = None) -> Result:
    """All seeds of ``cfg``; the summary has ``runs``, ``survived`` and ``seeds``."""
    runs = []
    for seed in range(cfg.seeds):
        runs.append(run_one(cfg, seed))
        if progress is not None:
            progress(seed + 1)
    summary = {
        "disturbance": cfg.disturbance, "magnitude": cfg.magnitude,
        "controller": cfg.controller, "speed_m_per_s": cfg.speed, "steps": cfg.steps,
        "plant": cfg.plant, "gait": cfg.gait, "sensors": cfg.sensors,
        "clearance_m": cfg.clearance, "settle_height_m": cfg.settle_height, "runs": runs,
        "survived": sum(1 for x in runs if not x["fell"]),
        "seeds": cfg.seeds,
    }  # fmt: skip
    return Result(cfg, runs, summary)


def plot(result: Result) -> dict:
    """``{"seeds": strides completed and largest pitch per seed}``."""
    import matplotlib.pyplot as plt

    runs, cfg = result.summary["runs"], result.config
    seeds = [x["seed"] for x in runs]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    colors = ["tab:red" if x["fell"] else "tab:green" for x in runs]
    ax1.bar(seeds, [x["steps_completed"] for x in runs], color=colors)
    ax1.axhline(cfg.steps, color="k", lw=0.8, ls="--", label="all strides")
    ax1.set_ylabel("strides completed")
    ax1.legend(loc="lower right")
    ax2.bar(seeds, [x["max_pitch_deg"] for x in runs], color=colors)
    ax2.set_ylabel("largest |pitch| [deg]")
    ax2.set_xlabel("seed (red: fell)")
    fig.suptitle(f"{cfg.controller}, {cfg.disturbance} {cfg.magnitude:g}: "
                 f"{result.summary['survived']}/{cfg.seeds} survived")  # fmt: skip
    fig.tight_layout()
    return {"seeds": fig}


#: The unit of each disturbance's magnitude, for labels.
UNITS = {"model-error": "", "ground-step": " m", "push": " N s", "noise": " rad",
         "delay": " ticks", "sensors": "x data sheet", "hardware": " m steps"}  # fmt: skip


def survival_figure(summaries: list[dict]):
    """Survivors per case, one bar per controller, from :func:`run` summaries (any order).

    Over each bar: the largest |pitch| of the survivors [deg]."""
    import matplotlib.pyplot as plt

    from runlab.viz.biped_plots import CONTROLLER_STYLE

    cases = sorted({(s["disturbance"], s["magnitude"]) for s in summaries},
                   key=lambda c: (DISTURBANCES.index(c[0]), c[1]))  # fmt: skip
    names = [n for n in CONTROLLERS if any(s["controller"] == n for s in summaries)]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(cases) + 2), 3.8),
                           layout="constrained")  # fmt: skip
    width = 0.8 / max(len(names), 1)
    for j, name in enumerate(names):
        color, _, label = CONTROLLER_STYLE[name]
        for i, case in enumerate(cases):
            s = next((s for s in summaries if s["controller"] == name
                      and (s["disturbance"], s["magnitude"]) == case), None)  # fmt: skip
            if s is None:
                continue
            x = i + (j - (len(names) - 1) / 2) * width
            ax.bar(x, s["survived"], width, color=color, label=label if i == 0 else None)
            ok = [r["max_pitch_deg"] for r in s["runs"] if not r["fell"]]
            if ok:
                ax.text(x, s["survived"] + 0.1, f"{max(ok):.0f}", ha="center", fontsize=7)
    ax.set_xticks(range(len(cases)),
                  [f"{d}\n{m:g}{UNITS[d]}" for d, m in cases], fontsize=8)  # fmt: skip
    seeds = max(s["seeds"] for s in summaries)
    ax.set_ylim(0, 1.3 * seeds + 0.5)
    ax.set_ylabel(f"survived (of {seeds} seeds)")
    ax.legend(fontsize=8, loc="upper center", ncol=2)
    ax.set_title("Robustness, 50 strides at 2 m/s (over a bar: largest pitch of the "
                 "survivors [deg])", fontsize=10)
    return fig

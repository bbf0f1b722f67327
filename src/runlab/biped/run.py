"""Closed-loop running of the planar biped: the library's one entry point.

:func:`run` puts the pieces together: the momentum-based foot placement over dead-beat SLIP
strides (:mod:`runlab.biped.planners`), the task-space embedding
(:class:`~runlab.biped.controller.SlipEmbeddingController`) and the hybrid simulator
(:func:`~runlab.biped.simulate.simulate`), from an apex state
(:func:`~runlab.biped.initial.initial_state`, re-exported here), for one stride per target.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from runlab.biped.actuators import ActuatorParams
from runlab.biped.controller import ControllerParams, SlipEmbeddingController
from runlab.biped.initial import initial_state
from runlab.biped.model import PlanarBiped
from runlab.biped.planners import (
    MomentumFootPlacement,
    SlipStridePlanner,
    StrideLog,
    biped_slip_params,
)
from runlab.biped.simulate import BipedResult, SimOptions, simulate
from runlab.errors import InvalidParameter
from runlab.hybrid.failure import Failure
from runlab.hybrid.protocols import Controller
from runlab.slip.params import ApexState, SlipParams

#: Time allowed per stride before a run is cut [s]; a stride lasts well under it.
STRIDE_TIME_BOUND = 1.5
#: Time allowed on top, for the first descent [s].
START_TIME_BOUND = 2.0
#: Most strides of one run (its time series take about 0.3 MB a stride).
MAX_STRIDES = 1000


@dataclass
class BipedRun:
    """Result of :func:`run`.

    Attributes
    ----------
    robot : PlanarBiped
    targets : list of ApexState
        The apex target of each stride.
    start : ApexState
        The initial apex.
    sim : BipedResult
        Time series, events, controller calls and records.
    """

    robot: PlanarBiped
    targets: list[ApexState]
    start: ApexState
    sim: BipedResult

    @property
    def failure(self) -> Failure | None:
        """Why the run stopped early, if it did."""
        return self.sim.failure

    @property
    def fell(self) -> bool:
        """Whether the run stopped on a failure."""
        return self.sim.fell

    @property
    def strides(self) -> list[StrideLog]:
        """The planner's decision at each apex."""
        return self.sim.records["stride"]

    @property
    def foot_errors(self) -> list[float]:
        """Touchdown foot position minus its target, per touchdown [m]."""
        return self.sim.records["foot_error"]

    def apexes(self) -> list[dict]:
        """The start and every located apex after it, at most one per stride plus one:
        dicts with ``t``, ``q``, ``com`` and ``vcom``."""
        q0, v0 = self.sim.q[0], self.sim.v[0]
        first = {"t": 0.0, "q": q0, "com": self.robot.com(q0),
                 "vcom": self.robot.com_velocity(q0, v0)}  # fmt: skip
        later = [a for a in self.sim.apexes if a["t"] > 1e-9]
        return [first, *later][: len(self.targets) + 1]


def default_controller(robot: PlanarBiped, targets: Sequence[ApexState],
                       params: ControllerParams | None = None, slip: SlipParams | None = None,
                       dynamics: str = "compiled",
                       actuators: ActuatorParams | None = None,
                       ) -> SlipEmbeddingController:  # fmt: skip
    """Secer & Cinar's controller: the SLIP embedding with momentum-based foot placement
    (``actuators``: torque limits it plans within, :mod:`runlab.biped.priority`; default
    none, the plant clips)."""
    p = params or ControllerParams()
    slip = slip or biped_slip_params(robot.total_mass, robot.params.gravity)
    planner = MomentumFootPlacement(SlipStridePlanner(slip, targets),
                                    robot.params.trunk_inertia, p.eigenvalues, p.dx_limit,
                                    enabled=p.trunk_control)  # fmt: skip
    return SlipEmbeddingController(robot, planner, p, dynamics=dynamics, actuators=actuators)


def run(
    robot: PlanarBiped,
    targets: Sequence[ApexState],
    *,
    controller: Controller | ControllerParams | None = None,
    options: SimOptions | None = None,
    start: ApexState | None = None,
    progress: Callable[[int], None] | None = None,
    leg_length: float = 0.5,
) -> BipedRun:
    """Run the biped for one stride per target, from an apex; a fall ends the run early.

    Parameters
    ----------
    robot
        The plant (and, by default, the controller's model).
    targets
        Desired apex (height [m], speed [m/s]) after each stride.
    controller
        A controller, or the :class:`ControllerParams` of the default one
        (:func:`default_controller`: SLIP embedding with momentum-based foot placement).
    options
        Simulation options (control rate, backend, failure limits).
    start
        Initial apex; default ``targets[0]``.
    progress
        Called with the number of completed strides.
    leg_length
        Hip-to-foot length of both legs, straight down, at the start [m]
        (:func:`~runlab.biped.initial.initial_state`); a long-legged gait starts near its
        touchdown length (:func:`runlab.biped.gait.start_leg_length`).

    Returns
    -------
    BipedRun
        Never raises on a fall: see ``run.failure``.
    """
    if not isinstance(robot, PlanarBiped):
        raise TypeError(f"robot must be a PlanarBiped, got {type(robot).__name__}")
    if isinstance(targets, str | bytes) or not hasattr(targets, "__iter__"):
        raise TypeError(f"targets must be a sequence of ApexState, got {type(targets).__name__}")
    targets = list(targets)
    if not targets:
        raise InvalidParameter("targets", "[]", "a non-empty list of ApexState")
    if len(targets) > MAX_STRIDES:
        raise InvalidParameter("targets", f"{len(targets)} targets", f"at most {MAX_STRIDES}")
    for k, tg in enumerate(targets):
        if not isinstance(tg, ApexState):
            raise TypeError(f"targets[{k}] must be an ApexState, got {type(tg).__name__}")
    if start is not None and not isinstance(start, ApexState):
        raise TypeError(f"start must be an ApexState or None, got {type(start).__name__}")
    if options is not None and not isinstance(options, SimOptions):
        raise TypeError(f"options must be a SimOptions or None, got {type(options).__name__}")
    opt = options or SimOptions()
    if controller is None or isinstance(controller, ControllerParams):
        from runlab.biped.sensors import controller_params

        params = controller_params(controller or ControllerParams(), opt.sensors)
        controller = default_controller(robot, targets, params, dynamics=opt.dynamics)
    start = start or targets[0]
    q0, v0 = initial_state(robot, start, leg_length)
    steps = len(targets)

    def stop(res: BipedResult) -> bool:
        lifted = res.event_count["liftoff"]
        if progress is not None:
            progress(min(lifted, steps))
        return lifted >= steps and len(res.records["stride"]) > steps

    t_end = START_TIME_BOUND + STRIDE_TIME_BOUND * steps
    sim = simulate(robot, controller, q0, v0, t_end, options=opt, stop=stop)
    return BipedRun(robot, targets, start, sim)

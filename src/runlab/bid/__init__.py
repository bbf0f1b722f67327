"""3D running of a point-mass biped with the Biologically Inspired Dead-beat (BID) controller.

Englsberger, Kozlowski & Ott, *Biologically Inspired Dead-beat controller for bipedal running
in 3D*. Stance CoM motion is a quartic in z and quintics in x, y (Eq. 2); the planner solves
the dead-beat boundary conditions (Eqs. 8-20), focuses the leg forces on a point foot
(Eqs. 21-27), previews two stances and re-plans at every flight tick.

- :mod:`runlab.bid.controller`: :class:`BIDController`, the state machine (Sec. III-A) for
  any simulator;
- :mod:`runlab.bid.plant`: the point mass with point-foot legs (Eq. 29) and disturbances;
- :mod:`runlab.bid.simulate`: :func:`simulate`, the closed loop of the two; a run that leaves
  the physical fails (:class:`~runlab.bid.plausibility.Plausibility`);
- beyond the paper: :mod:`runlab.bid.terrain` (height maps, stepping stones) and
  :mod:`runlab.bid.world` (:func:`simulate_world`: known and unforeseen terrain, stepping
  stones, a disturbance observer, leg limits), with feet that swing to their footholds
  (:mod:`runlab.bid.world_swing`) and an observer of what a robot measures
  (:mod:`runlab.bid.observer`).
"""


from runlab._lazy import lazy_exports

_EXPORTS = {
    "BIDCommand": "runlab.bid.controller",
    "BIDController": "runlab.bid.controller",
    "plan_horizontal": "runlab.bid.horizontal",
    "BIDParams": "runlab.bid.params",
    "Plausibility": "runlab.bid.plausibility",
    "Preview": "runlab.bid.planner",
    "plan_preview": "runlab.bid.planner",
    "BIDRun": "runlab.bid.simulate",
    "simulate": "runlab.bid.simulate",
    "InfeasiblePlan": "runlab.bid.vertical",
    "plan_vertical": "runlab.bid.vertical",
    "LegLimits": "runlab.bid.world",
    "WorldOptions": "runlab.bid.world",
    "WorldRun": "runlab.bid.world",
    "simulate_world": "runlab.bid.world",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)

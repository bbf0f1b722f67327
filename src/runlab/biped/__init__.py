"""Full-order planar biped with point feet and ATRIAS-like parallelogram legs (Secer & Cinar).

Layers, bottom up: :mod:`~runlab.biped.params` and :mod:`~runlab.biped.model` (Pinocchio) with
its compiled twin :mod:`~runlab.biped.kernel`; :mod:`~runlab.biped.dynamics` (contact,
impact, RK4, events on either backend); the planners (:mod:`~runlab.biped.planners`,
:mod:`~runlab.biped.trunk`) and the task-space controller
(:mod:`~runlab.biped.controller`); the simulator (:mod:`~runlab.biped.simulate`); and
:func:`run`, the closed loop.
"""

from runlab.biped.controller import ControllerParams, SlipEmbeddingController
from runlab.biped.dynamics import Backend, BipedDynamics
from runlab.biped.model import PlanarBiped, standing_configuration
from runlab.biped.params import BipedParams, cylinder_link_inertia
from runlab.biped.planners import MomentumFootPlacement, SlipStridePlanner
from runlab.biped.run import BipedRun, default_controller, initial_state, run
from runlab.biped.simulate import BipedResult, SimOptions, simulate

__all__ = [
    "Backend",
    "BipedDynamics",
    "BipedParams",
    "BipedResult",
    "BipedRun",
    "ControllerParams",
    "MomentumFootPlacement",
    "PlanarBiped",
    "SimOptions",
    "SlipEmbeddingController",
    "SlipStridePlanner",
    "cylinder_link_inertia",
    "default_controller",
    "initial_state",
    "run",
    "simulate",
    "standing_configuration",
]

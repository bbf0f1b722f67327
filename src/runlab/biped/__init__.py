"""Full-order planar biped with point feet and ATRIAS-like parallelogram legs (Secer & Cinar).

Layers, bottom up: :mod:`~runlab.biped.params` and :mod:`~runlab.biped.model` (Pinocchio) with
its compiled twin :mod:`~runlab.biped.kernel`, the equations of motion
:mod:`~runlab.biped.equations` (contact, impact, on either backend) and the apex posture
:mod:`~runlab.biped.initial`; the planners (:mod:`~runlab.biped.planners`,
:mod:`~runlab.biped.trunk`) and the task-space controller
(:mod:`~runlab.biped.controller`), which import none of what follows; the plant
:mod:`~runlab.biped.dynamics` (RK4, events); the simulator (:mod:`~runlab.biped.simulate`);
and :func:`run`, the closed loop. The MuJoCo plant (:mod:`~runlab.biped.mujoco_plant`) is
built from what a MuJoCo loop of one's own needs besides the physics: the model
(:mod:`~runlab.biped.mjcf`), the map of its data to runlab's state, feet and foot forces
(:mod:`~runlab.biped.mujoco_map`), the debounced foot switch
(:mod:`~runlab.biped.foot_switch`), the apex seen at ticks
(:mod:`~runlab.biped.apex_detector`) and the contact-aided stance velocity
(:mod:`~runlab.biped.contact_aided`).
"""


from runlab._lazy import lazy_exports

_EXPORTS = {
    "ControllerParams": "runlab.biped.controller_params",
    "SlipEmbeddingController": "runlab.biped.controller",
    "Backend": "runlab.biped.options",
    "BipedDynamics": "runlab.biped.dynamics",
    "PlanarBiped": "runlab.biped.model",
    "standing_configuration": "runlab.biped.model",
    "BipedParams": "runlab.biped.params",
    "cylinder_link_inertia": "runlab.biped.params",
    "initial_state": "runlab.biped.initial",
    "MomentumFootPlacement": "runlab.biped.planners",
    "SlipStridePlanner": "runlab.biped.planners",
    "BipedRun": "runlab.biped.run",
    "default_controller": "runlab.biped.run",
    "run": "runlab.biped.run",
    "BipedResult": "runlab.biped.result",
    "SimOptions": "runlab.biped.options",
    "simulate": "runlab.biped.simulate",
    "MujocoParams": "runlab.biped.mjcf",
    "mjcf_xml": "runlab.biped.mjcf",
    "MujocoBiped": "runlab.biped.mujoco_plant",
    "MujocoMap": "runlab.biped.mujoco_map",
    "coordinate_map": "runlab.biped.mujoco_map",
    "knee_angles": "runlab.biped.mujoco_map",
    "FootSwitch": "runlab.biped.foot_switch",
    "FLIGHT": "runlab.biped.equations",
    "ApexDetector": "runlab.biped.apex_detector",
    "ContactAidedVelocity": "runlab.biped.contact_aided",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)

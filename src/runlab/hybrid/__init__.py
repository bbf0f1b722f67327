"""Hybrid-system pieces shared by the SLIP, biped and BID simulators.

- :mod:`runlab.hybrid.events`: event location (Illinois regula falsi, compiled and Python);
- :mod:`runlab.hybrid.failure`: the one :class:`Failure` record;
- :mod:`runlab.hybrid.protocols`: the ``Controller``, ``StepPlanner``, ``StridePlan`` and
  ``Plant`` interfaces.
"""


from runlab._lazy import lazy_exports

_EXPORTS = {
    "bracket_update": "runlab.hybrid.events",
    "illinois": "runlab.hybrid.events",
    "trial_point": "runlab.hybrid.events",
    "Failure": "runlab.hybrid.failure",
    "HasFailure": "runlab.hybrid.failure",
    "Controller": "runlab.hybrid.protocols",
    "Plant": "runlab.hybrid.protocols",
    "SampledPlant": "runlab.hybrid.protocols",
    "StepPlanner": "runlab.hybrid.protocols",
    "StridePlan": "runlab.hybrid.protocols",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)

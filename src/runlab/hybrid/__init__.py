"""Hybrid-system pieces shared by the SLIP, biped and BID simulators.

- :mod:`runlab.hybrid.events`: event location (Illinois regula falsi, compiled and Python);
- :mod:`runlab.hybrid.failure`: the one :class:`Failure` record;
- :mod:`runlab.hybrid.protocols`: the ``Controller``, ``StepPlanner``, ``StridePlan`` and
  ``Plant`` interfaces.
"""

from runlab.hybrid.events import bracket_update, illinois, trial_point
from runlab.hybrid.failure import Failure, HasFailure
from runlab.hybrid.protocols import Controller, Plant, StepPlanner, StridePlan

__all__ = ["Controller", "Failure", "HasFailure", "Plant", "StepPlanner", "StridePlan",
           "bracket_update", "illinois", "trial_point"]  # fmt: skip

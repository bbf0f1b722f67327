"""runlab: model-based control of robotic running.

Subpackages
-----------
runlab.slip
    Extended spring-loaded inverted pendulum (SLIP) template with shifted-damping
    dead-beat control (Secer & Cinar, Sec. II).
"""

from runlab.errors import InvalidParameter, RunlabError, StepFailure, UnreachableTarget

__version__ = "0.1.0"

__all__ = ["InvalidParameter", "RunlabError", "StepFailure", "UnreachableTarget", "__version__"]

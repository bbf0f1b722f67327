"""runlab: model-based control of robotic running.

Subpackages
-----------
runlab.slip
    Extended spring-loaded inverted pendulum (SLIP) template with shifted-damping
    dead-beat control (Secer & Cinar, Sec. II).
runlab.biped
    Full-order planar biped, its task-space SLIP embedding, momentum-based foot placement
    and closed loop ``runlab.biped.run`` (Secer & Cinar, Secs. III-V).
runlab.bid
    3D point-mass running with the BID dead-beat controller (Englsberger et al.).
runlab.hybrid
    Event location, the one failure record and the layer interfaces.
runlab.experiments, runlab.sweep
    The papers' studies, one registry, and a grid runner.
"""

from runlab.errors import InvalidParameter, RunlabError, StepFailure, UnreachableTarget

__version__ = "0.1.0"

__all__ = ["InvalidParameter", "RunlabError", "StepFailure", "UnreachableTarget", "__version__"]

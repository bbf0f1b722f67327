"""Extended SLIP template with shifted-damping dead-beat control (Secer & Cinar, Sec. II)."""

from runlab.errors import StepFailure, UnreachableTarget
from runlab.slip.model import paper_alpha, touchdown_angle_from_paper
from runlab.slip.options import StanceOptions
from runlab.slip.params import ApexState, SlipParams
from runlab.slip.return_map import SlipStep, return_map, simulate_step

__all__ = [
    "ApexState",
    "SlipParams",
    "SlipStep",
    "StanceOptions",
    "StepFailure",
    "UnreachableTarget",
    "paper_alpha",
    "return_map",
    "simulate_step",
    "touchdown_angle_from_paper",
]

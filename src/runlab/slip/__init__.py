"""Extended SLIP template with shifted-damping dead-beat control (Secer & Cinar, Sec. II)."""

from runlab.errors import StepFailure, UnreachableTarget
from runlab.slip.closed_loop import SlipRun, run_deadbeat
from runlab.slip.deadbeat import DeadbeatCommand, deadbeat_step
from runlab.slip.model import paper_alpha, touchdown_angle_from_paper
from runlab.slip.options import StanceOptions
from runlab.slip.params import ApexState, SlipParams
from runlab.slip.return_map import SlipStep, return_map, simulate_step

__all__ = [
    "ApexState",
    "DeadbeatCommand",
    "SlipParams",
    "SlipRun",
    "SlipStep",
    "StanceOptions",
    "StepFailure",
    "UnreachableTarget",
    "deadbeat_step",
    "paper_alpha",
    "return_map",
    "run_deadbeat",
    "simulate_step",
    "touchdown_angle_from_paper",
]

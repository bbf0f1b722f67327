"""TSLIP-VPPC: the trunk-SLIP template with virtual-pivot posture control (Secer & Cinar,
Sec. IV-A), the baseline that the momentum-based foot placement is compared against.

Conventions (pitch counter-clockwise positive, the paper's clockwise) are in
:mod:`runlab.tslip.params`; the formulas and the derivation of the hip torque in
:mod:`runlab.tslip.model`.
"""

from runlab.errors import StepFailure
from runlab.tslip.deadbeat import TslipDeadbeat, deadbeat_step
from runlab.tslip.params import TslipApex, TslipParams, VppCommand, from_paper, to_paper
from runlab.tslip.step import TslipStep, return_map, simulate_step

__all__ = [
    "StepFailure",
    "TslipApex",
    "TslipDeadbeat",
    "TslipParams",
    "TslipStep",
    "VppCommand",
    "deadbeat_step",
    "from_paper",
    "return_map",
    "simulate_step",
    "to_paper",
]

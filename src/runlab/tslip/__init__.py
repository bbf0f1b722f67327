"""TSLIP-VPPC: the trunk-SLIP template with virtual-pivot posture control (Secer & Cinar,
Sec. IV-A), the baseline that the momentum-based foot placement is compared against.

Conventions (pitch counter-clockwise positive, the paper's clockwise) are in
:mod:`runlab.tslip.params`; the formulas and the derivation of the hip torque in
:mod:`runlab.tslip.model`.
"""


from runlab._lazy import lazy_exports

_EXPORTS = {
    "StepFailure": "runlab.errors",
    "TslipDeadbeat": "runlab.tslip.deadbeat",
    "deadbeat_step": "runlab.tslip.deadbeat",
    "TslipApex": "runlab.tslip.params",
    "TslipParams": "runlab.tslip.params",
    "VppCommand": "runlab.tslip.params",
    "from_paper": "runlab.tslip.params",
    "to_paper": "runlab.tslip.params",
    "TslipStep": "runlab.tslip.step",
    "return_map": "runlab.tslip.step",
    "simulate_step": "runlab.tslip.step",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)

"""Extended SLIP template with shifted-damping dead-beat control (Secer & Cinar, Sec. II)."""


from runlab._lazy import lazy_exports

_EXPORTS = {
    "StepFailure": "runlab.errors",
    "UnreachableTarget": "runlab.errors",
    "SlipRun": "runlab.slip.closed_loop",
    "run_deadbeat": "runlab.slip.closed_loop",
    "DeadbeatCommand": "runlab.slip.deadbeat",
    "deadbeat_step": "runlab.slip.deadbeat",
    "paper_alpha": "runlab.slip.model",
    "touchdown_angle_from_paper": "runlab.slip.model",
    "StanceOptions": "runlab.slip.options",
    "ApexState": "runlab.slip.params",
    "SlipParams": "runlab.slip.params",
    "SlipStep": "runlab.slip.return_map",
    "return_map": "runlab.slip.return_map",
    "simulate_step": "runlab.slip.return_map",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)

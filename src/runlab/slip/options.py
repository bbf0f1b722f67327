"""Numerical options of the SLIP stance integrator."""

from __future__ import annotations

from dataclasses import dataclass

from runlab.parameters import bool_param, param, validate


@dataclass(frozen=True)
class StanceOptions:
    """Tolerances and bounds of the adaptive stance integrator.

    The defaults locate liftoff to better than 1e-9 s and make the return map independent
    of the tolerances to about 1e-10 relative (tested).

    Attributes
    ----------
    rtol, atol : float
        Relative and absolute local error tolerances [-], [m or m/s].
    max_step_scale : float
        Largest step as a fraction of the spring time scale ``sqrt(m/k)`` [-].
    max_stance_scale : float
        Stance phases longer than this many ``sqrt(m/k)`` fail with ``no_liftoff`` [-].
    allow_reversal : bool
        Whether the forward speed may change sign over a step (else ``speed_reversal``).
    """

    rtol: float = param(1e-11, unit="-", lo=1e-14, hi=1e-3)
    atol: float = param(1e-12, unit="-", lo=1e-16, hi=1e-3)
    max_step_scale: float = param(0.05, unit="-", lo=0.0, hi=1.0, lo_open=True)
    max_stance_scale: float = param(50.0, unit="-", lo=1.0)
    allow_reversal: bool = bool_param(
        False, doc="let the forward speed change sign over a step (else speed_reversal)"
    )

    def __post_init__(self) -> None:
        validate(self)


DEFAULT_OPTIONS = StanceOptions()

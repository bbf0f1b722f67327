"""``runlab slip run``: N dead-beat steps of the extended SLIP toward a target schedule."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from runlab.errors import InvalidParameter
from runlab.experiments.result import Result
from runlab.parameters import bool_param, validate
from runlab.slip import ApexState, SlipParams
from runlab.slip.closed_loop import run_deadbeat
from runlab.slip.schedule import constant, load_toml, transient_fig5

#: Default start apex of each model preset: (height [m], speed [m/s]).
PRESET_START = {"human": (1.0, 5.0), "robot": (0.9, 0.0)}


@dataclass(frozen=True)
class SlipRunConfig:
    """A SLIP run: the model, the start apex and the targets.

    Attributes
    ----------
    params : SlipParams
    start : ApexState
        Initial apex (a schedule file's ``[start]`` table replaces it).
    targets : tuple of ApexState
        One target per step; empty when ``schedule`` gives them.
    schedule : str or None
        ``"transient"`` (the 50-step Fig. 5 schedule), a TOML file, or None.
    strict : bool
        Stop at the first unreachable target instead of applying the closest command.
    """

    params: SlipParams = field(default_factory=SlipParams.human)
    start: ApexState = field(default_factory=ApexState)
    targets: tuple[ApexState, ...] = ()
    schedule: str | None = None
    strict: bool = bool_param(False)

    def __post_init__(self) -> None:
        validate(self)
        if not self.targets and self.schedule is None:
            raise InvalidParameter("targets", "()", "non-empty, or a schedule")
        if self.schedule == "transient":
            # Fig. 5 hops in place at its apexes (0.72-0.9 m): a vertical leg must touch
            # down below them, or the stride tips forward and the speed reverses.
            low = min(t.height for t in transient_fig5())
            if self.params.rest_length >= low:
                raise InvalidParameter("schedule", "transient", f"used with a leg shorter than "
                                       f"its lowest apex, {low:g} m (l0 = "
                                       f"{self.params.rest_length:g} m; the robot model has "
                                       "0.65 m: --model robot)")  # fmt: skip

    def resolve(self) -> tuple[ApexState, list[ApexState]]:
        """The start apex and the targets, with a schedule read."""
        if self.schedule == "transient":
            return self.start, transient_fig5()
        if self.schedule is not None:
            return load_toml(self.schedule, self.start)
        return self.start, list(self.targets)


FULL = SlipRunConfig(targets=tuple(constant(ApexState(), 10)))
FAST = SlipRunConfig(targets=tuple(constant(ApexState(), 2)))


def run(config: SlipRunConfig = FULL, progress: Callable[[int], None] | None = None) -> Result:
    """Run the steps; the summary adds the wall time."""
    start, targets = config.resolve()
    t0 = time.perf_counter()
    result = run_deadbeat(config.params, start, targets, strict=config.strict, progress=progress)
    summary = result.summary()
    summary["wall_time_s"] = time.perf_counter() - t0
    return Result(config, result, summary)

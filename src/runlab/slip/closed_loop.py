"""Closed-loop SLIP running: the dead-beat policy (Eq. 5) applied step after step."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from runlab.errors import InvalidParameter, StepFailure
from runlab.hybrid.failure import Failure, HasFailure
from runlab.slip.deadbeat import DeadbeatCommand, deadbeat_step
from runlab.slip.model import flight
from runlab.slip.options import DEFAULT_OPTIONS, StanceOptions
from runlab.slip.params import ApexState, SlipParams
from runlab.slip.return_map import SlipStep, simulate_step


@dataclass
class SlipRun(HasFailure):
    """Result of :func:`run_deadbeat`.

    Attributes
    ----------
    params : SlipParams
    targets : list of ApexState
        Requested apex after each step.
    apexes : list of ApexState
        Start apex followed by the apex reached after each completed step.
    commands : list of DeadbeatCommand
        Command applied at each step.
    steps : list of SlipStep
        Dense trajectories of the completed steps (world frame, continuous in x and t).
    step_start_times : list of float
        Time of each completed step's starting apex, from the run start [s].
    failure : Failure or None
        Why the run ended early, if it did (``fell`` is then True): the
        :class:`~runlab.errors.StepFailure`'s reason and message (``str(err)``), its time
        measured from the run start [s] (for an unreachable target, the time of the apex
        where no command was found), and its state (for a failed stance, ``[x, y, vx, vy]``
        relative to the foot [m, m/s]; else None).
    """

    params: SlipParams
    targets: list[ApexState]
    apexes: list[ApexState] = field(default_factory=list)
    commands: list[DeadbeatCommand] = field(default_factory=list)
    steps: list[SlipStep] = field(default_factory=list)
    step_start_times: list[float] = field(default_factory=list)
    failure: Failure | None = None

    @property
    def steps_completed(self) -> int:
        """Number of steps that reached their next apex."""
        return len(self.steps)

    def apex_errors(self) -> list[tuple[float, float]]:
        """``(height error [m], speed error [m/s])`` of each reached apex vs. its target."""
        return [
            (a.height - t.height, a.speed - t.speed)
            for a, t in zip(self.apexes[1:], self.targets, strict=False)
        ]

    def summary(self) -> dict:
        """JSON-serialisable summary of the run."""
        errs = self.apex_errors()
        return {
            "model": {
                "mass_kg": self.params.mass,
                "stiffness_N_per_m": self.params.stiffness,
                "rest_length_m": self.params.rest_length,
                "gravity_m_per_s2": self.params.gravity,
            },
            "steps_requested": len(self.targets),
            "steps_completed": self.steps_completed,
            "failure_reason": None if self.failure is None else self.failure.reason,
            "failure_message": None if self.failure is None else self.failure.message,
            "apex_height_m": [a.height for a in self.apexes],
            "apex_speed_m_per_s": [a.speed for a in self.apexes],
            "target_height_m": [t.height for t in self.targets],
            "target_speed_m_per_s": [t.speed for t in self.targets],
            "damping_N_s_per_m": [c.damping for c in self.commands],
            "touchdown_angle_rad": [c.touchdown_angle for c in self.commands],
            "exact": [c.exact for c in self.commands],
            "max_abs_height_error_m": max((abs(e[0]) for e in errs), default=0.0),
            "max_abs_speed_error_m_per_s": max((abs(e[1]) for e in errs), default=0.0),
            "stance_durations_s": [s.stance_duration for s in self.steps],
            "sim_time_s": (self.step_start_times[-1] + self.steps[-1].t_apex)
            if self.steps
            else 0.0,
        }


def run_deadbeat(
    p: SlipParams,
    start: ApexState,
    targets: Sequence[ApexState],
    *,
    strict: bool = False,
    options: StanceOptions = DEFAULT_OPTIONS,
    progress: Callable[[int], None] | None = None,
) -> SlipRun:
    """Run ``len(targets)`` steps of dead-beat control toward a schedule of apex targets.

    Parameters
    ----------
    p
        SLIP parameters.
    start
        Initial apex state (at ``x = 0``, ``t = 0``).
    targets
        Desired apex after each step.
    strict
        If True, an unreachable target stops the run with reason ``unreachable_target``.
        If False (default), the closest command is applied and the run goes on; the
        step's ``exact`` flag in the summary is then False.
    options
        Integrator options.
    progress
        Called with the number of completed steps after each step.

    Returns
    -------
    SlipRun
        A failure ends the run early with its :class:`~runlab.hybrid.failure.Failure`
        record; it never raises ``StepFailure``.
    """
    if len(targets) == 0:
        raise InvalidParameter("targets", "[]", "a non-empty sequence of ApexState")
    run = SlipRun(params=p, targets=list(targets), apexes=[start])
    apex, x, t = start, 0.0, 0.0
    guess = None
    for target in targets:
        try:
            cmd = deadbeat_step(p, apex, target, strict=strict, guess=guess, options=options)
            step = simulate_step(p, apex, cmd.damping, cmd.touchdown_angle, x0=x, options=options)
        except StepFailure as err:
            # The error's time is from the step's apex (none for an unreachable target).
            run.failure = Failure.from_error(err, time=t + (0.0 if err.time is None else err.time))
            break
        run.commands.append(cmd)
        run.steps.append(step)
        run.step_start_times.append(t)
        apex = step.next_apex
        run.apexes.append(apex)
        x = flight(*step.liftoff_state, p.gravity, step.t_apex - step.t_liftoff)[0]
        t += step.t_apex
        guess = (cmd.damping, cmd.touchdown_angle)
        if progress is not None:
            progress(len(run.steps))
    return run

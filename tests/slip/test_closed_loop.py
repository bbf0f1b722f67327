"""Closed-loop dead-beat runs (Eq. 5 applied step after step) and their failure record."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.errors import InvalidParameter, StepFailure
from runlab.hybrid import Failure
from runlab.slip import (
    ApexState,
    SlipParams,
    StanceOptions,
    deadbeat_step,
    return_map,
    run_deadbeat,
    simulate_step,
)
from runlab.slip.schedule import constant, from_segments, transient_fig5


def test_run_follows_schedule_one_step_each():
    p = SlipParams.human()
    start = ApexState(1.0, 5.0)
    targets = from_segments(
        start,
        [{"steps": 3, "height": 1.1, "speed": 4.0, "ramp": True},
         {"steps": 2, "height": 1.0, "speed": 5.5}],
    )  # fmt: skip
    run = run_deadbeat(p, start, targets)
    assert run.failure is None
    assert run.steps_completed == 5
    for reached, target in zip(run.apexes[1:], targets, strict=True):
        assert reached.height == pytest.approx(target.height, rel=1e-9)
        assert reached.speed == pytest.approx(target.speed, rel=1e-9)
    # Each step re-simulated independently from its start apex gives the same next apex.
    for k, cmd in enumerate(run.commands):
        nxt = return_map(p, run.apexes[k], cmd.damping, cmd.touchdown_angle)
        assert nxt.height == run.apexes[k + 1].height
    # The world trajectory is continuous from step to step.
    for a, b, tb in zip(run.steps[:-1], run.steps[1:], run.step_start_times[1:], strict=True):
        end_pos, _, _ = a.com_state(a.t_apex)
        assert b.x0 == pytest.approx(end_pos[0], abs=1e-12)
        assert tb == pytest.approx(run.step_start_times[run.steps.index(a)] + a.t_apex)


def test_fig5_schedule_on_robot_slip():
    targets = transient_fig5()
    run = run_deadbeat(SlipParams.robot(), ApexState(0.9, 0.0), targets)
    assert run.failure is None and not run.fell
    s = run.summary()
    assert all(s["exact"])
    assert s["max_abs_height_error_m"] < 1e-9
    assert s["max_abs_speed_error_m_per_s"] < 1e-9
    # Hopping in place needs a vertical leg.
    assert run.commands[5].touchdown_angle == pytest.approx(math.pi / 2, abs=1e-6)


def test_unreachable_target_is_flagged_not_hidden():
    p = SlipParams.human()
    run = run_deadbeat(p, ApexState(1.0, 5.0), [ApexState(0.1, 5.0)])
    assert run.failure is None
    assert run.commands[0].exact is False
    assert run.summary()["exact"] == [False]
    strict = run_deadbeat(p, ApexState(1.0, 5.0), [ApexState(0.1, 5.0)], strict=True)
    assert strict.fell and strict.failure.reason == "unreachable_target"
    assert strict.steps_completed == 0


def test_failure_record_times_from_the_run_start():
    """An unreachable second target fails at the second apex, t_apex of the first step."""
    p = SlipParams.human()
    start, ok, bad = ApexState(1.0, 5.0), ApexState(1.02, 4.8), ApexState(0.1, 5.0)
    run = run_deadbeat(p, start, [ok, bad], strict=True)
    assert run.steps_completed == 1
    f = run.failure
    assert isinstance(f, Failure) and run.fell
    assert f.time == run.steps[0].t_apex
    with pytest.raises(StepFailure) as info:
        deadbeat_step(p, run.apexes[1], bad, guess=(run.commands[0].damping,
                                                   run.commands[0].touchdown_angle))  # fmt: skip
    assert f.reason == info.value.reason and f.message == str(info.value)
    assert f.state is None
    s = run.summary()
    assert (s["failure_reason"], s["failure_message"]) == (f.reason, str(info.value))


def test_failure_record_of_a_failed_stance_carries_its_time_and_state():
    """With a stance time bound shorter than any stance, the first step fails in stance."""
    p = SlipParams.human()
    opts = StanceOptions(max_stance_scale=1.0)  # stance ~ 3 sqrt(m/k) for this model
    start, target = ApexState(1.0, 5.0), ApexState(1.0, 5.0)
    run = run_deadbeat(p, start, [target], options=opts)
    f = run.failure
    assert run.fell and f.reason == "no_liftoff" and run.steps_completed == 0
    # The same step, simulated directly: the run starts at its apex (t = 0).
    cmd = deadbeat_step(p, start, target, strict=False, options=opts)
    with pytest.raises(StepFailure) as info:
        simulate_step(p, start, cmd.damping, cmd.touchdown_angle, options=opts)
    err = info.value
    assert f.message == str(err) and f.time == err.time
    assert np.array_equal(f.state, err.state)
    t_td = math.sqrt(2 * (start.height - math.sin(cmd.touchdown_angle)) / p.gravity)
    assert f.time == pytest.approx(t_td + 1.0 * p.time_scale, rel=0.05)
    assert run.summary()["failure_reason"] == "no_liftoff"


def test_progress_callback_and_empty_schedule():
    seen = []
    run_deadbeat(SlipParams.human(), ApexState(1.0, 5.0), constant(ApexState(1.0, 5.0), 3),
                 progress=seen.append)  # fmt: skip
    assert seen == [1, 2, 3]
    with pytest.raises(InvalidParameter, match="targets"):
        run_deadbeat(SlipParams.human(), ApexState(1.0, 5.0), [])

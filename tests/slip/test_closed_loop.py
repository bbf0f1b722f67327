"""Closed-loop dead-beat runs and schedules."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.errors import InvalidParameter
from runlab.slip import ApexState, SlipParams, return_map
from runlab.slip.closed_loop import run_deadbeat
from runlab.slip.schedule import constant, from_segments, load_toml, transient_fig5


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
    assert len(targets) == 50
    assert targets[9] == ApexState(0.9, 0.0)
    assert targets[10].speed == pytest.approx(0.4) and targets[10].height == pytest.approx(0.882)
    assert targets[19] == ApexState(0.72, 4.0)
    assert targets[30].speed == pytest.approx(3.6) and targets[30].height == pytest.approx(0.738)
    run = run_deadbeat(SlipParams.robot(), ApexState(0.9, 0.0), targets)
    assert run.failure is None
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
    assert strict.failure == "unreachable_target"
    assert strict.steps_completed == 0


def test_progress_callback_and_empty_schedule():
    seen = []
    run_deadbeat(SlipParams.human(), ApexState(1.0, 5.0), constant(ApexState(1.0, 5.0), 3),
                 progress=seen.append)  # fmt: skip
    assert seen == [1, 2, 3]
    with pytest.raises(InvalidParameter, match="targets"):
        run_deadbeat(SlipParams.human(), ApexState(1.0, 5.0), [])


def test_toml_schedule(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(
        "[start]\nheight = 1.0\nspeed = 5.0\n"
        "[[segment]]\nsteps = 4\nheight = 1.1\nspeed = 4.0\nramp = true\n"
    )
    start, targets = load_toml(f, ApexState(0.9, 0.0))
    assert start == ApexState(1.0, 5.0)
    np.testing.assert_allclose([t.speed for t in targets], [4.75, 4.5, 4.25, 4.0])
    bad = tmp_path / "bad.toml"
    bad.write_text("[[segment]]\nsteps = 0\nheight = 1.0\nspeed = 1.0\n")
    with pytest.raises(InvalidParameter, match=r"segment\[0\]\.steps"):
        load_toml(bad, start)
    bad.write_text("[[segment]]\nsteps = 2\nheight = 'x'\nspeed = 1.0\n")
    with pytest.raises(InvalidParameter, match=r"segment\[0\]\.height"):
        load_toml(bad, start)
    with pytest.raises(InvalidParameter, match="schedule"):
        load_toml(tmp_path / "missing.toml", start)

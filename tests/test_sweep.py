"""runlab.sweep: any experiment over a grid, same results whatever the worker count."""

from __future__ import annotations

import pytest

from runlab.errors import InvalidParameter
from runlab.experiments.secer_cinar import slip_demo
from runlab.sweep import sweep


def test_the_same_summaries_in_one_and_in_two_processes():
    grid = [slip_demo.DemoConfig(steps_per_phase=n) for n in (1, 2, 1)]
    one = sweep(slip_demo, grid)
    two = sweep("runlab.experiments.secer_cinar.slip_demo", grid, jobs=2)
    drop = lambda s: {k: v for k, v in s.items() if k != "wall_time_s"}  # noqa: E731
    assert [drop(s) for s in one] == [drop(s) for s in two]
    assert [s["steps_completed"] for s in one] == [5, 10, 5]
    assert one[0]["apex_height_m"] == one[2]["apex_height_m"]  # deterministic


def test_bad_worker_count():
    with pytest.raises(InvalidParameter, match="jobs"):
        sweep(slip_demo, [slip_demo.FAST], jobs=0)

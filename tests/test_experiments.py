"""Smoke tests of the experiments at their fast settings."""

from __future__ import annotations

import json

from runlab.experiments import slip_demo


def test_slip_demo_fast(tmp_path):
    result, summary = slip_demo.run(slip_demo.DemoConfig(steps_per_phase=2))
    assert summary["steps_completed"] == 10
    assert summary["failure_reason"] is None
    assert summary["max_abs_height_error_m"] < 1e-9
    paths = slip_demo.write(result, summary, tmp_path)
    assert json.loads(open(paths["summary"]).read())["steps_completed"] == 10
    assert (tmp_path / "slip_demo.png").stat().st_size > 10_000

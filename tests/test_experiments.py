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


def test_biped_trunk_comparison_writes_figure_and_summary(tmp_path):
    import json

    from runlab.experiments import biped_run

    on, off, summary = biped_run.compare_trunk_control(steps=6)
    paths = biped_run.write_comparison(on, off, summary, tmp_path)
    assert json.loads((tmp_path / "biped_trunk_on_off.json").read_text()) == json.loads(
        json.dumps(summary))
    assert (tmp_path / "biped_trunk_on_off.png").stat().st_size > 10_000
    assert paths["figure"].endswith(".png")
    p_on = summary["trunk_control_on"]["apex_pitch_deg"]
    p_off = summary["trunk_control_off"]["apex_pitch_deg"]
    assert len(p_on) == len(p_off) == 7
    assert abs(p_off[-1]) > 10 * abs(p_on[-1]) and abs(p_off[-1]) > 1.0

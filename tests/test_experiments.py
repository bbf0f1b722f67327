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


def test_biped_sweep_small_grid_in_two_processes(tmp_path):
    from runlab.experiments import biped_sweep

    cfg = biped_sweep.SweepConfig(speeds=(1.0, 3.0), link_masses=(0.5, 2.0), steps=8, settle=4)
    seen = []
    result = biped_sweep.sweep(cfg, jobs=2, progress=seen.append)
    assert seen == [1, 2, 3, 4]
    assert result["all_completed"]
    cells = result["cells"]
    assert [(c["link_mass_kg"], c["speed_m_per_s"]) for c in cells] == [
        (0.5, 1.0), (0.5, 3.0), (2.0, 1.0), (2.0, 3.0)]  # fmt: skip
    for c in cells:
        assert c["steps_completed"] == 8
        assert c["apex_height_error_max_m"] < 0.01 and c["apex_speed_error_max_m_per_s"] < 0.05
        assert 0.0 <= c["pitch_deviation_deg"] < 2.0  # still settling after 4 strides
    # Deterministic: the same cell in this process gives the same numbers.
    again = biped_sweep.sweep(biped_sweep.SweepConfig(speeds=(3.0,), link_masses=(2.0,),
                                                      steps=8, settle=4))  # fmt: skip
    assert again["cells"][0] == cells[3]
    paths = biped_sweep.write(result, tmp_path)
    assert (tmp_path / "biped_sweep.png").stat().st_size > 10_000
    assert paths["summary"].endswith("biped_sweep.json")


def test_biped_sweep_rejects_bad_grids():
    import pytest

    from runlab.errors import InvalidParameter
    from runlab.experiments import biped_sweep

    with pytest.raises(InvalidParameter, match="link_mass"):
        biped_sweep.SweepConfig(link_masses=(0.5, -1.0))
    with pytest.raises(InvalidParameter, match="speeds"):
        biped_sweep.SweepConfig(speeds=())
    with pytest.raises(InvalidParameter, match="settle"):
        biped_sweep.SweepConfig(steps=10, settle=10)
    with pytest.raises(InvalidParameter, match="jobs"):
        biped_sweep.sweep(biped_sweep.SweepConfig(speeds=(1.0,), link_masses=(0.5,)), jobs=0)

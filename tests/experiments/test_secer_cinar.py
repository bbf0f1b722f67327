"""Smoke and contract tests of the Secer & Cinar studies at their fast settings."""

from __future__ import annotations

import json

import pytest

from runlab.errors import InvalidParameter
from runlab.experiments.outputs import write_outputs
from runlab.experiments.secer_cinar import fig4_sweep, slip_demo, trunk_on_off
from runlab.experiments.secer_cinar.biped_run import BipedRunConfig


def test_slip_demo_fast(tmp_path):
    result = slip_demo.run(slip_demo.FAST)
    summary = result.summary
    assert summary["steps_completed"] == 10
    assert summary["failure_reason"] is None
    assert summary["max_abs_height_error_m"] < 1e-9
    paths = write_outputs(slip_demo.plot(result), summary, tmp_path, "slip_demo")
    assert json.loads(open(paths["summary"]).read())["steps_completed"] == 10
    assert (tmp_path / "slip_demo.png").stat().st_size > 10_000


def test_biped_trunk_comparison_writes_figure_and_summary(tmp_path):
    result = trunk_on_off.run(trunk_on_off.Config(BipedRunConfig(steps=6)))
    summary = result.summary
    paths = write_outputs(trunk_on_off.plot(result), summary, tmp_path, "biped_trunk_on_off")
    assert json.loads((tmp_path / "biped_trunk_on_off.json").read_text()) == json.loads(
        json.dumps(summary))
    assert (tmp_path / "biped_trunk_on_off.png").stat().st_size > 10_000
    assert paths["figure"].endswith(".png")
    p_on = summary["trunk_control_on"]["apex_pitch_deg"]
    p_off = summary["trunk_control_off"]["apex_pitch_deg"]
    assert len(p_on) == len(p_off) == 7
    assert abs(p_off[-1]) > 10 * abs(p_on[-1]) and abs(p_off[-1]) > 1.0


def test_biped_sweep_small_grid_in_two_processes(tmp_path):
    cfg = fig4_sweep.SweepConfig(speeds=(1.0, 3.0), link_masses=(0.5, 2.0), steps=8, settle=4,
                                 jobs=2)  # fmt: skip
    seen = []
    result = fig4_sweep.run(cfg, progress=seen.append)
    summary = result.summary
    assert seen == [1, 2, 3, 4]
    assert summary["all_completed"]
    cells = summary["cells"]
    assert [(c["link_mass_kg"], c["speed_m_per_s"]) for c in cells] == [
        (0.5, 1.0), (0.5, 3.0), (2.0, 1.0), (2.0, 3.0)]  # fmt: skip
    for c in cells:
        assert c["steps_completed"] == 8
        assert c["apex_height_error_max_m"] < 0.01 and c["apex_speed_error_max_m_per_s"] < 0.05
        assert 0.0 <= c["pitch_deviation_deg"] < 2.0  # still settling after 4 strides
    # Deterministic: the same cell in this process gives the same numbers.
    again = fig4_sweep.run(fig4_sweep.SweepConfig(speeds=(3.0,), link_masses=(2.0,),
                                                  steps=8, settle=4))  # fmt: skip
    assert again.summary["cells"][0] == cells[3]
    paths = write_outputs(fig4_sweep.plot(result), summary, tmp_path, "biped_sweep")
    assert (tmp_path / "biped_sweep.png").stat().st_size > 10_000
    assert paths["summary"].endswith("biped_sweep.json")


def test_biped_sweep_rejects_bad_grids():
    with pytest.raises(InvalidParameter, match="link_mass"):
        fig4_sweep.SweepConfig(link_masses=(0.5, -1.0))
    with pytest.raises(InvalidParameter, match="speeds"):
        fig4_sweep.SweepConfig(speeds=())
    with pytest.raises(InvalidParameter, match="settle"):
        fig4_sweep.SweepConfig(steps=10, settle=10)
    with pytest.raises(InvalidParameter, match="jobs"):
        fig4_sweep.SweepConfig(speeds=(1.0,), link_masses=(0.5,), jobs=0)

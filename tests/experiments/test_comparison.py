"""Both controllers of Secer & Cinar's Figs. 4 and 5 on the same robot (issue: TSLIP-VPPC).

The fast tests check the comparison's bookkeeping; the slow ones run the paper's grid and
transient for both controllers and check that every run completes and tracks its targets.
They do not assert the paper's claims: those are measured and reported (README).
"""

from __future__ import annotations

import numpy as np
import pytest

from runlab.experiments.secer_cinar import fig4_sweep, fig5_compare
from runlab.experiments.secer_cinar.biped_run import BipedRunConfig


def test_fig5_comparison_fast_table_and_claims():
    r = fig5_compare.run(fig5_compare.FAST)
    s = r.summary
    assert set(s["controllers"]) == {"momentum", "tslip-vppc"}
    assert len(s["pitch_table"]) == 5
    for name, c in s["claims"].items():
        pitch = np.abs(s["controllers"][name]["apex_pitch_deg"][1:])
        assert c["max_abs_pitch_deg"] == pytest.approx(pitch.max())
    assert set(fig5_compare.plot(r)) == {"apex"}


def test_fig5_correlation_is_pearsons():
    assert fig5_compare._corr([1, 2, 3], [2, 4, 6]) == pytest.approx(1.0)
    assert fig5_compare._corr([1, 2, 3], [3, 2, 1]) == pytest.approx(-1.0)
    assert fig5_compare._corr([1, 1, 1], [1, 2, 3]) is None


def test_sweep_table_has_a_column_per_controller():
    r = fig4_sweep.run(fig4_sweep.COMPARE_FAST)
    text = fig4_sweep.table(r.summary)
    assert "momentum max / rms" in text and "tslip-vppc max / rms" in text
    assert len(text.splitlines()) == 2 + 2  # header, rule, one row per (mass, speed)


@pytest.mark.slow
def test_fig5_transient_both_controllers_complete():
    s = fig5_compare.run(BipedRunConfig(schedule="transient", steps=50)).summary
    for name, c in s["controllers"].items():
        assert not c["fell"], (name, c["failure_message"])
        assert c["steps_completed"] == 50
        np.testing.assert_allclose(c["apex_height"][1:], c["target_height"], atol=0.01)
        np.testing.assert_allclose(c["apex_speed"][1:], c["target_speed"], atol=0.05)


@pytest.mark.slow
def test_fig4_grid_both_controllers_complete():
    cfg = fig4_sweep.SweepConfig(controller="both", jobs=2)
    s = fig4_sweep.run(cfg).summary
    assert len(s["cells"]) == 2 * 5 * 6
    for c in s["cells"]:
        assert not c["fell"], c
        assert c["steps_completed"] == 50
        assert c["apex_height_error_max_m"] < 0.01

"""Apex target schedules: Fig. 5 transient, segments and TOML files."""

from __future__ import annotations

import numpy as np
import pytest

from runlab.errors import InvalidParameter
from runlab.slip import ApexState
from runlab.slip.schedule import constant, from_segments, load_toml, transient_fig5


def test_fig5_transient_increments():
    """Fig. 5 (READING-NOTES item 9): 0.4 m/s and 1.8 cm per step between 0.9 m and 0.72 m."""
    targets = transient_fig5()
    assert len(targets) == 50
    assert targets[9] == ApexState(0.9, 0.0)
    assert targets[10].speed == pytest.approx(0.4) and targets[10].height == pytest.approx(0.882)
    assert targets[19] == ApexState(0.72, 4.0)
    assert targets[30].speed == pytest.approx(3.6) and targets[30].height == pytest.approx(0.738)
    assert targets[39] == ApexState(0.9, 0.0) and targets[-1] == ApexState(0.9, 0.0)


def test_segments_hold_and_ramp():
    start = ApexState(1.0, 5.0)
    targets = from_segments(start, [{"steps": 4, "height": 1.2, "speed": 3.0, "ramp": True},
                                    {"steps": 2, "height": 1.0, "speed": 5.5}])  # fmt: skip
    np.testing.assert_allclose([t.height for t in targets], [1.05, 1.1, 1.15, 1.2, 1.0, 1.0])
    np.testing.assert_allclose([t.speed for t in targets], [4.5, 4.0, 3.5, 3.0, 5.5, 5.5])
    assert constant(start, 3) == [start] * 3
    for bad in (0, 2.0, True):
        with pytest.raises(InvalidParameter, match="steps"):
            constant(start, bad)
    with pytest.raises(InvalidParameter, match="keys"):
        from_segments(start, [{"steps": 1, "height": 1.0, "speed": 1.0, "rampp": True}])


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

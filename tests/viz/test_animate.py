"""The animation: its closed-form geometry against the model, and a whole run in frames."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from runlab.biped import BipedParams, PlanarBiped
from runlab.errors import InvalidParameter
from runlab.experiments.secer_cinar import biped_run
from runlab.viz.animate import animate_biped, frame_geometry


@settings(max_examples=50, derandomize=True, deadline=None)
@given(q=st.lists(st.floats(-3.0, 3.0), min_size=7, max_size=7))
def test_frame_geometry_is_the_models_legs(q):
    robot = PlanarBiped(BipedParams(link_length=0.45, trunk_com_offset=0.2))
    q = np.array(q)
    geo = frame_geometry(robot.params, q[None, :])
    for leg, pts in enumerate(robot.leg_points(q)):
        np.testing.assert_allclose(geo["legs"][leg][0], pts, atol=1e-12)


def test_the_animation_covers_the_whole_run_at_a_fixed_rate(tmp_path):
    run = biped_run.run(biped_run.BipedRunConfig(steps=3)).run
    path = animate_biped(run, tmp_path / "a.gif", fps=10)
    im = Image.open(path)
    duration = run.sim.t[-1] - run.sim.t[0]
    assert im.n_frames == int(np.floor(duration * 10 + 1e-9)) + 1
    assert im.info["duration"] == 100
    half = animate_biped(run, tmp_path / "b.gif", fps=10, speed=2.0)
    assert Image.open(half).n_frames == int(np.floor(duration * 5 + 1e-9)) + 1


def test_the_animation_refuses_unknown_formats(tmp_path):
    run = biped_run.run(biped_run.BipedRunConfig(steps=1)).run
    with pytest.raises(InvalidParameter, match="path"):
        animate_biped(run, tmp_path / "a.avi")
    with pytest.raises(InvalidParameter, match="fps"):
        animate_biped(run, tmp_path / "a.gif", fps=0)

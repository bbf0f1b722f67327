"""BID Fig. 6: the closed-form free parameter (Eq. 27) against a brute-force minimiser."""

from __future__ import annotations

import numpy as np
import pytest

from runlab.bid.horizontal import horizontal_boundary_matrix
from runlab.experiments.englsberger import fig6_free_parameter as f6


@pytest.mark.parametrize("speed", [0.0, 1.0, 3.0])
def test_the_optimum_is_the_brute_force_minimum(speed):
    s = f6.run(f6.Config(speed=speed, samples=15, grid=801)).summary
    opt, brute = s["free_parameter_optimum"], s["free_parameter_brute_force"]
    assert brute == pytest.approx(opt, rel=1e-5, abs=1e-3)
    assert s["cmp_rms_deviation_optimum_mm"] <= s["brute_force_rms_mm"] + 1e-9
    # The lines drawn: symmetric about the optimum, the outermost at the chosen 30 mm.
    rms = s["cmp_rms_deviation_mm"]
    mid = len(rms) // 2
    assert rms[mid] == min(rms)
    assert rms[0] == pytest.approx(30.0, rel=0.02) and rms[-1] == pytest.approx(30.0, rel=0.02)


def test_every_drawn_plan_meets_the_boundary_conditions():
    r = f6.run(f6.FAST)
    _, t_f, b = f6._stance(r.config)
    B = horizontal_boundary_matrix(r.config.params.T_s, t_f)
    for s in r.free:
        np.testing.assert_allclose(B @ f6.solution(B, b, s), b, atol=1e-9)

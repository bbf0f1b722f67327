"""The debounced foot switch (:class:`runlab.biped.foot_switch.FootSwitch`), tick by tick."""

from __future__ import annotations

import numpy as np

from runlab.biped.equations import FLIGHT
from runlab.biped.foot_switch import FootSwitch
from runlab.biped.mjcf import MujocoParams

DT = 1e-3
S = MujocoParams()  # 20 ms window, 3 ticks, 2 mm, 100 N


def _feet(h0: float = 0.0, h1: float = 0.2) -> np.ndarray:
    return np.array([[0.0, h0], [0.5, h1]])


def _land(sw: FootSwitch) -> float:
    assert sw.update(0.0, np.array([800.0, 0.0]), _feet()) == "touchdown"
    assert sw.mode == 0
    return 0.0


def test_a_landed_foot_that_hovers_unloaded_has_not_lifted_off():
    """A SLIP stance starts at no leg force: the foot may carry nothing for a while after
    the landing window, a fraction of a millimetre up. No liftoff until it has carried
    ``liftoff_load`` (then three unloaded ticks end the stance)."""
    sw = FootSwitch(S)
    t = _land(sw)
    for _ in range(60):  # 60 ms unloaded, 0.5 mm up: the leg not loaded yet
        t += DT
        assert sw.update(t, np.array([0.0, 0.0]), _feet(0.0005)) is None
    for load in (50.0, 99.0):  # loads below the threshold do not arm it
        t += DT
        assert sw.update(t, np.array([load, 0.0]), _feet()) is None
    for _ in range(5):
        t += DT
        assert sw.update(t, np.array([0.0, 0.0]), _feet()) is None
    t += DT
    assert sw.update(t, np.array([300.0, 0.0]), _feet()) is None  # the leg loads
    events = []
    for _ in range(3):
        t += DT
        events.append(sw.update(t, np.array([0.0, 0.0]), _feet()))
    assert events == [None, None, "liftoff"] and sw.mode == FLIGHT


def test_the_impact_does_not_arm_the_liftoff():
    """The landing's impact spike falls in the landing window: it is not the leg's load."""
    sw = FootSwitch(S)
    t = _land(sw)
    for _ in range(10):
        t += DT
        assert sw.update(t, np.array([1500.0, 0.0]), _feet()) is None
    for _ in range(40):
        t += DT
        assert sw.update(t, np.array([0.0, 0.0]), _feet()) is None
    assert sw.mode == 0 and sw.carried == 0.0


def test_a_foot_that_rises_lifts_off_at_once():
    sw = FootSwitch(S)
    t = _land(sw)
    t += DT
    assert sw.update(t, np.array([0.0, 0.0]), _feet(0.001)) is None
    t += DT
    assert sw.update(t, np.array([0.0, 0.0]), _feet(0.0021)) == "liftoff"


def test_without_the_threshold_the_old_rule_holds():
    sw = FootSwitch(MujocoParams(liftoff_load=0.0))
    t = _land(sw)
    out = []
    for _ in range(25):
        t += DT
        out.append(sw.update(t, np.array([0.0, 0.0]), _feet()))
    assert out.index("liftoff") == 19  # the window's end (20 ms), 3 unloaded ticks by then

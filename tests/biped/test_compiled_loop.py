"""The compiled closed loop (runlab.biped.compiled_loop) against the Python loop.

Both loops run the same controller decisions; the compiled one evaluates the installed
references, the task-space law, the integration, the events and the checks in one compiled
function. The issue asks for torques and states equal to 1e-10; they are in fact identical
(same compiled primitives, same floating-point operations), which is asserted as well.
"""

from __future__ import annotations

import numpy as np
import pytest

from runlab import biped
from runlab.biped import BipedParams, PlanarBiped, SimOptions
from runlab.biped.tslip_vppc import tslip_vppc_controller
from runlab.slip.params import ApexState
from runlab.slip.schedule import transient_fig5

ROBOT = PlanarBiped(BipedParams())


def _both(targets, start, make=None, **opt):
    out = []
    for engine in ("python", "compiled"):
        ctrl = None if make is None else make(targets)
        out.append(biped.run(ROBOT, targets, controller=ctrl, start=start,
                             options=SimOptions(engine=engine, **opt)))  # fmt: skip
    return out


def _assert_same(a, b):
    sa, sb = a.sim, b.sim
    assert a.fell == b.fell and len(sa.t) == len(sb.t)
    for name in ("t", "q", "v", "tau", "force", "mode", "control_t", "control_mode",
                 "control_com", "control_ref"):  # fmt: skip
        x, y = getattr(sa, name), getattr(sb, name)
        assert x.shape == y.shape, name
        assert np.max(np.abs(x - y), initial=0.0) <= 1e-10, name
        assert np.array_equal(x, y), name  # bitwise, in fact
    assert sa.events == sb.events
    assert sa.max_constraint_drift == sb.max_constraint_drift
    assert [s.pitch for s in a.strides] == [s.pitch for s in b.strides]
    assert [s.dx_u for s in a.strides] == [s.dx_u for s in b.strides]
    assert a.foot_errors == b.foot_errors
    for x, y in zip(sa.apexes, sb.apexes, strict=True):
        assert x["t"] == y["t"] and np.array_equal(x["q"], y["q"])


def test_momentum_controller_20_strides_at_2_m_s():
    a, b = _both([ApexState(0.8, 2.0)] * 20, None)
    assert not a.fell
    _assert_same(a, b)


def test_momentum_controller_fig5_transient():
    a, b = _both(transient_fig5(), ApexState(0.9, 0.0))
    assert not a.fell and len(a.strides) > 50
    _assert_same(a, b)


def test_tslip_vppc_controller_8_strides_at_3_m_s():
    a, b = _both([ApexState(0.8, 3.0)] * 8, None, lambda tg: tslip_vppc_controller(ROBOT, tg))
    assert not a.fell
    _assert_same(a, b)


def test_substeps_and_held_torques_at_events():
    """Two RK4 steps per tick, and the stricter hold of the torque over contact events."""
    a, b = _both([ApexState(0.8, 1.0)] * 4, None, substeps=2, update_on_event=False)
    _assert_same(a, b)


def test_a_failure_is_the_same_failure():
    """A pitch limit of 0.05 deg stops both loops at the same tick with the same message."""
    a, b = _both([ApexState(0.8, 2.0)] * 4, None, max_pitch=np.radians(0.05))
    assert a.fell and a.failure.reason == "pitch_limit"
    assert (a.failure.reason, a.failure.message, a.failure.time) == (
        b.failure.reason, b.failure.message, b.failure.time)  # fmt: skip
    assert np.array_equal(a.failure.state, b.failure.state)
    _assert_same(a, b)


def test_other_controllers_and_the_pinocchio_backend_use_the_python_loop(monkeypatch):
    from runlab.biped import compiled_loop

    def boom(*args, **kwargs):
        raise AssertionError("the compiled loop must not run here")

    monkeypatch.setattr(compiled_loop, "simulate_compiled", boom)
    r = biped.run(ROBOT, [ApexState(0.8, 1.0)] * 2, options=SimOptions(dynamics="pinocchio"))
    assert not r.fell
    with pytest.raises(AssertionError, match="must not run"):
        biped.run(ROBOT, [ApexState(0.8, 1.0)] * 2)

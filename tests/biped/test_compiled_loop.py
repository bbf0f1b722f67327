"""The biped's one loop (runlab.biped.compiled_loop): compiled against its Python twin.

``engine="python"`` runs the loop's and the law's functions uncompiled, from their own
code; the compiled engine runs them compiled. The runs must agree to 1e-10; they are in
fact identical (same floating-point operations), which is asserted as well. The cases:
the momentum controller and TSLIP-VPPC, substeps, held torques, a failure, and every
disturbance that once sent a run to a slower Python loop: sensor noise and delay, a model
error, a push, and a controller runlab's loop calls in Python at each tick.
"""

from __future__ import annotations

import numpy as np
import pytest

from runlab import biped
from runlab.biped import BipedParams, PlanarBiped, SimOptions
from runlab.biped.run import default_controller
from runlab.biped.tslip_vppc import tslip_vppc_controller
from runlab.slip.params import ApexState
from runlab.slip.schedule import transient_fig5

ROBOT = PlanarBiped(BipedParams())


NOISE = dict(encoder_noise=1e-3, encoder_rate_noise=0.05, imu_noise=2e-3, imu_rate_noise=0.05,
             sensor_seed=7)  # fmt: skip


def _both(targets, start, make=None, robot=ROBOT, **opt):
    out = []
    for engine in ("python", "compiled"):
        ctrl = None if make is None else make(targets)
        out.append(biped.run(robot, targets, controller=ctrl, start=start,
                             options=SimOptions(engine=engine, **opt)))  # fmt: skip
    assert [r.sim.engine for r in out] == ["python", "compiled"], out[1].sim.engine_reason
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


@pytest.mark.parametrize("opt", [NOISE, dict(sensor_delay=2), dict(sensor_delay=1, **NOISE),
                                 dict(update_on_event=True, **NOISE)], ids=["noise", "delay",
                                 "noise+delay", "noise+ideal"])  # fmt: skip
def test_sensor_noise_and_delay(opt):
    a, b = _both([ApexState(0.8, 2.0)] * 6, None, **opt)
    _assert_same(a, b)
    nominal = biped.run(ROBOT, [ApexState(0.8, 2.0)] * 6)
    assert not np.array_equal(a.sim.tau[:20], nominal.sim.tau[:20])  # the sensing acts


def test_a_model_error():
    """The controller plans on a 10 % heavier trunk than the plant's."""
    heavy = PlanarBiped(BipedParams(trunk_mass=66.0))
    a, b = _both([ApexState(0.8, 2.0)] * 6, None, robot=heavy,
                 make=lambda tg: default_controller(ROBOT, tg))  # fmt: skip
    assert not a.fell
    _assert_same(a, b)


@pytest.mark.parametrize("when", [0.7, 1.2])
def test_a_push(when):
    a, b = _both([ApexState(0.8, 2.0)] * 6, None, push_time=when, push_impulse=12.0)
    assert a.sim.records["push"] and a.sim.records["push"] == b.sim.records["push"]
    _assert_same(a, b)


def test_tslip_vppc_with_noise():
    a, b = _both([ApexState(0.8, 3.0)] * 5, None, lambda tg: tslip_vppc_controller(ROBOT, tg),
                 **NOISE)  # fmt: skip
    _assert_same(a, b)


class _Wrapped:
    """A controller of the user's, which runlab's loop calls in Python."""

    def __init__(self, inner) -> None:
        self.inner = inner

    def start(self, t, q, v, record=None) -> None:
        self.inner.start(t, q, v, record)

    def control(self, t, q, v, mode):
        return self.inner.control(t, q, v, mode)

    def notify(self, event, t, q, v, leg) -> None:
        self.inner.notify(event, t, q, v, leg)

    def reference(self, t, mode):
        return self.inner.reference(t, mode)


def test_a_controller_called_in_python_is_the_same_run():
    """runlab's controller called through its own ``control`` (the law, compiled, from
    Python) gives the run of the loop that runs the law itself."""
    targets = [ApexState(0.8, 2.0)] * 6
    own = biped.run(ROBOT, targets, options=SimOptions(**NOISE))
    user = biped.run(ROBOT, targets, controller=_Wrapped(default_controller(ROBOT, targets)),
                     options=SimOptions(**NOISE))  # fmt: skip
    assert (own.sim.engine, user.sim.engine) == ("compiled", "mixed")
    assert "_Wrapped" in user.sim.engine_reason
    _assert_same(own, user)


def test_the_result_says_which_engine_ran_and_why():
    tg = [ApexState(0.8, 1.0)] * 2
    cases = [
        (SimOptions(), None, "compiled", "compiled"),
        (SimOptions(engine="python"), None, "python", "reference"),
        (SimOptions(dynamics="pinocchio"), None, "python", "pinocchio"),
        (SimOptions(), default_controller(ROBOT, tg, dynamics="pinocchio"), "mixed",
         "'pinocchio'"),
        (SimOptions(plant="mujoco"), None, "mujoco", "MuJoCo"),
    ]  # fmt: skip
    for opt, ctrl, engine, why in cases:
        r = biped.run(ROBOT, tg, controller=ctrl, options=opt)
        assert not r.fell
        assert r.sim.engine == engine and why in r.sim.engine_reason, r.sim.engine_reason

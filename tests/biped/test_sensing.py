"""What the controller sees: sensor delay and noise (SimOptions.sensor_delay, *_noise)."""

from __future__ import annotations

import numpy as np
import pytest

from runlab.biped import BipedParams, PlanarBiped, SimOptions
from runlab.biped.run import default_controller, initial_state
from runlab.biped.simulate import simulate
from runlab.slip.params import ApexState

ROBOT = PlanarBiped(BipedParams())


class Spy:
    """A controller that records the states it is shown and commands zero torque."""

    def __init__(self) -> None:
        self.seen: list[tuple[float, np.ndarray, np.ndarray]] = []

    def start(self, t, q, v, record=None) -> None:
        pass

    def notify(self, event, t, q, v, leg) -> None:
        pass

    def control(self, t, q, v, mode) -> np.ndarray:
        self.seen.append((t, q.copy(), v.copy()))
        return np.zeros(4)


def _spy_run(**opt):
    q0, v0 = initial_state(ROBOT, ApexState(0.8, 2.0))
    spy = Spy()
    sim = simulate(ROBOT, spy, q0, v0, 0.2, options=SimOptions(**opt))
    return spy, sim


@pytest.mark.parametrize("delay", [1, 3])
def test_the_controller_sees_the_state_delay_ticks_old(delay):
    spy, sim = _spy_run(sensor_delay=delay)
    assert len(spy.seen) == len(sim.t) - 1  # one call per tick in flight
    for k, (t, q, v) in enumerate(spy.seen):
        assert t == sim.t[k]
        j = max(k - delay, 0)
        assert np.array_equal(q, sim.q[j]) and np.array_equal(v, sim.v[j])


def test_noise_has_the_given_standard_deviations_and_the_seed_fixes_it():
    sd = dict(encoder_noise=2e-3, encoder_rate_noise=0.2, imu_noise=1e-3, imu_rate_noise=0.1)
    spy, sim = _spy_run(sensor_seed=7, **sd)
    dq = np.array([q for _, q, _ in spy.seen]) - sim.q[: len(spy.seen)]
    dv = np.array([v for _, _, v in spy.seen]) - sim.v[: len(spy.seen)]
    assert np.all(dq[:, :2] == 0.0) and np.all(dv[:, :2] == 0.0)  # hip seen exactly
    n = len(dq)
    assert n >= 150
    for col, want in ((2, 1e-3), (3, 2e-3), (6, 2e-3)):
        assert np.std(dq[:, col]) == pytest.approx(want, rel=4 / np.sqrt(n))
    assert np.std(dv[:, 2]) == pytest.approx(0.1, rel=4 / np.sqrt(n))
    assert np.std(dv[:, 4]) == pytest.approx(0.2, rel=4 / np.sqrt(n))
    again, _ = _spy_run(sensor_seed=7, **sd)
    other, _ = _spy_run(sensor_seed=8, **sd)
    assert all(np.array_equal(a[1], b[1]) for a, b in zip(spy.seen, again.seen, strict=True))
    assert not np.array_equal(spy.seen[5][1], other.seen[5][1])


def test_inexact_sensing_runs_the_compiled_loop():
    """Delay and noise are the compiled loop's own (the controller's law runs in it)."""
    targets = [ApexState(0.8, 2.0)] * 2
    for opt in (SimOptions(), SimOptions(sensor_delay=1), SimOptions(imu_noise=1e-4)):
        sim = simulate(ROBOT, default_controller(ROBOT, targets),
                       *initial_state(ROBOT, targets[0]), 0.5, options=opt)  # fmt: skip
        assert sim.engine == "compiled", sim.engine_reason

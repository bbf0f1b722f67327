"""Biped speed figures: closed-loop real-time factor at 1 kHz and where the time goes.

Run with ``.venv/bin/python benchmarks/bench_biped.py``. Prints medians; asserts nothing.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from runlab.biped import PlanarBiped
from runlab.biped.controller import SlipEmbeddingController, initial_state
from runlab.biped.simulate import FLIGHT, _Plant, simulate
from runlab.slip import ApexState


def median_us(fn, n: int = 2000) -> float:
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts) * 1e6


def main() -> None:
    robot = PlanarBiped()
    apex = ApexState(0.8, 2.0)
    q0, v0 = initial_state(robot, apex)
    ctrl = SlipEmbeddingController(robot, [apex] * 20)
    res = simulate(robot, ctrl, q0, v0, 3.0)
    rtf = res.sim_time_s / res.wall_time_s
    print("# Biped benchmark: 2 m/s, apex 0.8 m, 1 kHz zero-order hold, RK4, one core")
    print(f"closed loop: {res.sim_time_s:.2f} s simulated in {res.wall_time_s:.2f} s wall: "
          f"real-time factor {rtf:.2f} (goal >= 5)")  # fmt: skip
    j = int(np.flatnonzero(res.mode >= 0)[5])
    q, v, tau = res.q[j], res.v[j], res.tau[j]
    plant = _Plant(robot)
    t_terms = median_us(lambda: robot.terms(q, v))
    t_dyn = median_us(lambda: robot.dynamics_terms(q, v, 0))
    t_acc = median_us(lambda: plant.accel(q, v, tau, 0))
    t_rk4 = median_us(lambda: plant.rk4(q, v, 1e-3, tau, 0), 500)
    t_ev = median_us(lambda: plant.events(q, v, tau, 0))
    t_ev_f = median_us(lambda: plant.events(q, v, tau, FLIGHT))
    print(f"robot.terms (controller's dynamics terms)   {t_terms:7.1f} us")
    print(f"robot.dynamics_terms (M, h, J, Jdot v)      {t_dyn:7.1f} us")
    print(f"constrained acceleration (one evaluation)   {t_acc:7.1f} us")
    print(f"one RK4 step (4 evaluations)                {t_rk4:7.1f} us")
    print(f"event functions, stance / flight            {t_ev:7.1f} / {t_ev_f:.1f} us")
    per_tick = res.wall_time_s / max(1, len(res.t)) * 1e6
    print(f"wall time per 1 ms tick, everything         {per_tick:7.1f} us")


if __name__ == "__main__":
    main()

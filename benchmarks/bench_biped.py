"""Biped speed figures: closed-loop real-time factor at 1 kHz and where the time goes.

Run with ``.venv/bin/python benchmarks/bench_biped.py``. Prints medians; asserts nothing.
The compiled backend (the default) is measured side by side with the Pinocchio backend,
in the same process, on the same run (2 m/s, apex 0.8 m, 6 strides).
"""

from __future__ import annotations

import cProfile
import pstats
import statistics
import time

import numpy as np

from runlab.biped import BipedDynamics, PlanarBiped, SimOptions, default_controller, initial_state
from runlab.biped.dynamics import FLIGHT
from runlab.biped.simulate import simulate
from runlab.slip import ApexState

APEX = ApexState(0.8, 2.0)
T_END = 3.3


def median_us(fn, n: int = 2000) -> float:
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts) * 1e6


def closed_loop(robot: PlanarBiped, dynamics: str):
    ctrl = default_controller(robot, [APEX] * 20, dynamics=dynamics)
    q0, v0 = initial_state(robot, APEX)
    res = simulate(robot, ctrl, q0, v0, T_END, options=SimOptions(dynamics=dynamics))
    assert res.failure is None, res.failure.message
    return res, ctrl


def breakdown(robot: PlanarBiped) -> dict[str, float]:
    """Share of the closed loop's time in the controller, the dynamics and the integration."""
    prof = cProfile.Profile()
    prof.enable()
    closed_loop(robot, "compiled")
    prof.disable()
    st = pstats.Stats(prof)
    total = max(v[3] for v in st.stats.values())  # simulate()'s cumulative time

    def cum(fn_name: str, file_part: str) -> float:
        return sum(v[3] for (f, _, n), v in st.stats.items() if n == fn_name and file_part in f)

    control = cum("torque", "simulate.py")
    terms = cum("terms", "dynamics.py")
    planning = cum("deadbeat_step", "deadbeat.py") + cum("simulate_step", "return_map.py")
    integ = cum("rk4", "dynamics.py") + cum("locate", "dynamics.py") + cum("impact", "dynamics.py")
    events = cum("events", "dynamics.py")
    return {
        "controller (all)": control,
        "  of which model terms": terms,
        "integration (RK4, event location, impacts)": integ,
        "event functions": events,
        "SLIP planning at liftoff (deadbeat_step)": planning,
        "rest (logging, checks, event handling)": total - control - integ - events - planning,
        "total": total,
    }


def main() -> None:
    robot = PlanarBiped()
    closed_loop(robot, "compiled")  # compile and warm up
    print("# Biped benchmark: 2 m/s, apex 0.8 m, 1 kHz zero-order hold, RK4, one core")
    rtf = {}
    for dyn in ("compiled", "pinocchio"):
        res, _ = closed_loop(robot, dyn)
        rtf[dyn] = res.sim_time_s / res.wall_time_s
        per_tick = res.wall_time_s / max(1, len(res.t)) * 1e6
        print(f"closed loop, {dyn:9s}: {res.sim_time_s:.2f} s simulated in "
              f"{res.wall_time_s:.2f} s wall, real-time factor {rtf[dyn]:5.2f} "
              f"({per_tick:.0f} us per tick)")  # fmt: skip
    print(f"compiled / pinocchio speed-up: {rtf['compiled'] / rtf['pinocchio']:.1f}x "
          f"(goal: real-time factor >= 5)")  # fmt: skip

    res, ctrl = closed_loop(robot, "compiled")
    j = int(np.flatnonzero(res.mode >= 0)[5])
    q, v, tau = res.q[j], res.v[j], res.tau[j]
    fast, ref = BipedDynamics(robot, "compiled"), BipedDynamics(robot, "pinocchio")
    print("\n# per call, median [us]            compiled   pinocchio")
    rows = [
        ("model terms (controller)", lambda: ctrl._terms(q, v), lambda: robot.terms(q, v)),
        ("constrained acceleration", lambda: fast.accel(q, v, tau, 0),
         lambda: ref.accel(q, v, tau, 0)),
        ("one RK4 step", lambda: fast.rk4(q, v, 1e-3, tau, 0), lambda: ref.rk4(q, v, 1e-3, tau, 0)),
        ("events, stance", lambda: fast.events(q, v, tau, 0), lambda: ref.events(q, v, tau, 0)),
        ("events, flight", lambda: fast.events(q, v, tau, FLIGHT),
         lambda: ref.events(q, v, tau, FLIGHT)),
    ]  # fmt: skip
    for name, f_fast, f_ref in rows:
        print(f"{name:32s} {median_us(f_fast):9.1f} {median_us(f_ref, 500):11.1f}")
    stance_ticks = int(np.sum(res.mode >= 0))
    t_ctrl = median_us(lambda: ctrl.control(res.t[j], q, v, 0), 500)
    print(f"{'controller.control, stance':32s} {t_ctrl:9.1f}   ({stance_ticks} stance ticks)")

    print("\n# where the closed loop's time goes (compiled, cProfile, so slower than above)")
    parts = breakdown(robot)
    total = parts.pop("total")
    for name, sec in parts.items():
        print(f"{name:44s} {100 * sec / total:5.1f} %")


if __name__ == "__main__":
    main()

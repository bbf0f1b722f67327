"""Biped speed figures: closed-loop real-time factor at 1 kHz and where the time goes.

Run with ``.venv/bin/python benchmarks/bench_biped.py [--smoke]`` (``--smoke``: 1 stride
and a few calls of each, every path in seconds, for ``tests/test_benchmarks.py``). Prints
medians; asserts nothing.

- The real-time factor of ``runlab.biped.run`` on 2 m/s, apex 0.8 m, 20 strides: the
  compiled loop (``SimOptions(engine="compiled")``, the default) side by side with its
  Python twin (``engine="python"``, the reference path) in the same process, median of 5
  each; and the reference path on the Pinocchio backend once.
- The compiled tick broken down: the control call, one RK4 step, the event functions.
- Per-call costs of the model on both backends.
"""

from __future__ import annotations

import argparse
import cProfile
import pstats
import statistics
import time
from dataclasses import dataclass

import numpy as np

from runlab import biped
from runlab.biped import BipedDynamics, PlanarBiped, SimOptions, default_controller, initial_state
from runlab.biped.dynamics import FLAT, FLIGHT
from runlab.biped.simulate import simulate
from runlab.slip import ApexState

APEX = ApexState(0.8, 2.0)


@dataclass(frozen=True)
class Sizes:
    """How much each figure runs: ``strides`` per run (over ``t_end`` [s] for
    :func:`simulate`), ``reps`` runs per real-time factor, ``calls`` per per-call median and
    ``kernel_calls`` per compiled tick part."""

    strides: int
    t_end: float
    reps: int
    calls: int
    kernel_calls: int


FULL = Sizes(strides=20, t_end=3.3, reps=5, calls=2000, kernel_calls=20000)
SMOKE = Sizes(strides=1, t_end=0.8, reps=1, calls=20, kernel_calls=200)


def median_us(fn, n: int = 2000) -> float:
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts) * 1e6


def closed_loop(robot: PlanarBiped, dynamics: str, sz: Sizes = FULL):
    ctrl = default_controller(robot, [APEX] * sz.strides, dynamics=dynamics)
    q0, v0 = initial_state(robot, APEX)
    res = simulate(robot, ctrl, q0, v0, sz.t_end, options=SimOptions(dynamics=dynamics))
    assert res.failure is None, res.failure.message
    return res, ctrl


def breakdown(robot: PlanarBiped, sz: Sizes = FULL) -> dict[str, float]:
    """Share of the Python reference path's time (``engine="python"``: the loop's and the
    law's functions uncompiled) in the law, the stride planning and the rest."""
    prof = cProfile.Profile()
    ctrl = default_controller(robot, [APEX] * sz.strides)
    q0, v0 = initial_state(robot, APEX)
    prof.enable()
    simulate(robot, ctrl, q0, v0, sz.t_end, options=SimOptions(engine="python"))
    prof.disable()
    st = pstats.Stats(prof)
    total = max(v[3] for v in st.stats.values())  # simulate()'s cumulative time

    def cum(fn_name: str, file_part: str) -> float:
        return sum(v[3] for (f, _, n), v in st.stats.items() if n == fn_name and file_part in f)

    law = cum("torque", "task_law.py")
    planning = cum("deadbeat_step", "deadbeat.py") + cum("simulate_step", "return_map.py")
    return {
        "the controller's law (task_law.torque, uncompiled)": law,
        "SLIP planning at liftoff (deadbeat_step)": planning,
        "rest (the loop uncompiled, the compiled dynamics)": total - law - planning,
        "total": total,
    }


def real_time_factor(robot: PlanarBiped, engine: str, dynamics: str = "compiled",
                     reps: int = 5, strides: int = 20) -> tuple[float, float]:
    """Median real-time factor of ``biped.run`` (``strides`` at 2 m/s) and us per tick."""
    rtf, tick = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        r = biped.run(robot, [APEX] * strides,
                      options=SimOptions(engine=engine, dynamics=dynamics))  # fmt: skip
        wall = time.perf_counter() - t0
        assert not r.fell, r.failure
        rtf.append(r.sim.sim_time_s / wall)
        tick.append(wall / len(r.sim.t) * 1e6)
    return statistics.median(rtf), statistics.median(tick)


def tick_breakdown(robot: PlanarBiped, sz: Sizes = FULL) -> None:
    """Median cost of the compiled tick's parts at a flight and a stance state of a run."""
    from numba import njit

    from runlab.biped import compiled_loop as cl
    from runlab.biped import kernel, task_law
    from runlab.biped.dynamics import rk4_from, solve

    @njit
    def control_part(n, prog, t, q, v, mode, tab):
        s = 0.0
        for _ in range(n):
            terms = kernel.all_terms(q, v, tab)
            s += task_law.torque(prog, t, q, v, mode, terms, tab)[0][0]
        return s

    @njit
    def step_part(n, q, v, tau, mode, tab):
        s = 0.0
        for _ in range(n):
            terms = kernel.all_terms(q, v, tab)
            a = solve(terms[0], terms[1], tau, mode, terms[7], terms[8])[0]
            s += rk4_from(q, v, 1e-3, tau, mode, tab, a)[0][0]
        return s

    @njit
    def event_part(n, q, v, tau, mode, tab):
        s = 0.0
        for _ in range(n):
            f = kernel.feet(q, tab)
            if mode < 0:
                s += cl._flight_events(f, q, v, tab, FLAT)[2]
            else:
                t1 = kernel.all_terms(q, v, tab)
                lam = solve(t1[0], t1[1], tau, mode, t1[7], t1[8])[1]
                s += cl._stance_events(f, lam, mode, FLAT)[0]
        return s

    tab = kernel.tables(robot.params)
    res, _ = closed_loop(robot, "compiled", sz)
    for label, sel in (("flight", res.mode < 0), ("stance", res.mode >= 0)):
        j = int(np.flatnonzero(sel)[40])
        q, v, tau, mode, t = res.q[j], res.v[j], res.tau[j], int(res.mode[j]), float(res.t[j])
        ctl = default_controller(robot, [APEX] * sz.strides)
        simulate(robot, ctl, *initial_state(robot, APEX), t + 1e-9)
        prog = ctl.program()
        cost = []
        for fn, extra in ((control_part, (prog, t, q, v, mode, tab)),
                          (step_part, (q, v, tau, mode, tab)),
                          (event_part, (q, v, tau, mode, tab))):  # fmt: skip
            fn(10, *extra)
            t0 = time.perf_counter()
            fn(sz.kernel_calls, *extra)
            cost.append((time.perf_counter() - t0) / sz.kernel_calls * 1e6)
        print(f"compiled tick, {label}: control {cost[0]:5.1f} us (model terms, references, "
              f"task law, solve), RK4 step {cost[1]:5.1f} us (with its first acceleration), "
              f"events {cost[2]:5.1f} us")  # fmt: skip


def main(sz: Sizes = FULL) -> None:
    """Print every figure at the sizes ``sz``."""
    robot = PlanarBiped()
    closed_loop(robot, "compiled", sz)  # compile and warm up
    biped.run(robot, [APEX] * 2)
    print(f"# Biped benchmark: 2 m/s, apex 0.8 m, {sz.strides} strides, 1 kHz zero-order hold, "
          "RK4, one core")  # fmt: skip
    fast, fast_tick = real_time_factor(robot, "compiled", reps=sz.reps, strides=sz.strides)
    slow, slow_tick = real_time_factor(robot, "python", reps=sz.reps, strides=sz.strides)
    pin, pin_tick = real_time_factor(robot, "python", "pinocchio", reps=1, strides=sz.strides)
    print(f"compiled loop (default):       real-time factor {fast:6.1f} ({fast_tick:5.1f} us "
          f"per tick, median of {sz.reps}; goal >= 50)")  # fmt: skip
    print(f"Python reference path:         real-time factor {slow:6.1f} ({slow_tick:5.1f} us "
          f"per tick, median of {sz.reps})")  # fmt: skip
    print(f"reference path, Pinocchio:     real-time factor {pin:6.1f} ({pin_tick:5.1f} us "
          "per tick, one run)")  # fmt: skip
    print(f"compiled / Python reference path: {fast / slow:.1f}x")
    tick_breakdown(robot, sz)

    res, ctrl = closed_loop(robot, "compiled", sz)
    j = int(np.flatnonzero(res.mode >= 0)[5])
    q, v, tau = res.q[j], res.v[j], res.tau[j]
    fast, ref = BipedDynamics(robot, "compiled"), BipedDynamics(robot, "pinocchio")
    print("\n# per call, median [us]            compiled   pinocchio")
    rows = [
        ("model terms (controller)", lambda: ctrl._terms(q, v, ctrl._model),
         lambda: robot.terms(q, v)),
        ("constrained acceleration", lambda: fast.accel(q, v, tau, 0),
         lambda: ref.accel(q, v, tau, 0)),
        ("one RK4 step", lambda: fast.rk4(q, v, 1e-3, tau, 0), lambda: ref.rk4(q, v, 1e-3, tau, 0)),
        ("events, stance", lambda: fast.events(q, v, tau, 0), lambda: ref.events(q, v, tau, 0)),
        ("events, flight", lambda: fast.events(q, v, tau, FLIGHT),
         lambda: ref.events(q, v, tau, FLIGHT)),
    ]  # fmt: skip
    few = max(1, sz.calls // 4)  # the slower calls
    for name, f_fast, f_ref in rows:
        print(f"{name:32s} {median_us(f_fast, sz.calls):9.1f} {median_us(f_ref, few):11.1f}")
    stance_ticks = int(np.sum(res.mode >= 0))
    t_ctrl = median_us(lambda: ctrl.control(res.t[j], q, v, 0), few)
    print(f"{'controller.control, stance':32s} {t_ctrl:9.1f}   ({stance_ticks} stance ticks)")

    print("\n# where the Python reference path's time goes (cProfile, so slower than above)")
    parts = breakdown(robot, sz)
    total = parts.pop("total")
    for name, sec in parts.items():
        print(f"{name:44s} {100 * sec / total:5.1f} %")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--smoke", action="store_true", help="tiny sizes (every path, seconds)")
    main(SMOKE if ap.parse_args().smoke else FULL)

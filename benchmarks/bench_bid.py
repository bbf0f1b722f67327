"""BID speed figures: one re-plan (both stances, x and y) and closed-loop steps per second.

Prints medians; not a pass/fail test. The paper's MATLAB/Simulink setup did a bit more than
1000 steps per second at 1 ms sampling; the goal here is >= 20,000 on one core. Run with
``.venv/bin/python benchmarks/bench_bid.py [--smoke]`` (``--smoke``: a few calls and a 1 s
run, for ``tests/test_benchmarks.py``).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np

from runlab.bid import BIDController, BIDParams, simulate
from runlab.bid.planner import PV, Command, CoMState, gait, plan_preview, preview_kernel
from runlab.bid.steering import constant


def replan_kernel_s(p: BIDParams, reps: int = 20_000) -> float:
    """Median time of one compiled re-plan (preview_kernel), in batches of 1000 calls."""
    pv = np.zeros(PV.size)
    # the records as plain tuples (preview_kernel's Python calling convention)
    args = (tuple(CoMState(0.0, 0.01, 0.02, 1.08, 2.0, 0.1, -0.6, False)),
            tuple(Command(0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0)), tuple(gait(p)), p.z_floor, pv)
    preview_kernel(*args)
    times = []
    for _ in range(reps // 1000):
        t0 = time.perf_counter()
        for _ in range(1000):
            preview_kernel(*args)
        times.append((time.perf_counter() - t0) / 1000)
    return statistics.median(times)


def replan_python_s(p: BIDParams, reps: int = 2000) -> float:
    """Median time of one re-plan through the Python API (validation + unpacking)."""
    plan_preview(p, (0, 0, 1.08), (2.0, 0.1, -0.6))
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        plan_preview(p, (0, 0, 1.08), (2.0, 0.1, -0.6), joystick=(2.0, 0.0, 0.0))
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def controller_python_s(p: BIDParams, reps: int = 2000) -> float:
    """Median time of one flight tick of BIDController.control() (a user's Python loop)."""
    ctrl = BIDController(p, constant(2.0))
    state = np.array([0.01, 0.02, 1.08, 2.0, 0.1, -0.6])
    ctrl.start(0.0, state)
    ts = []
    for k in range(reps):
        t0 = time.perf_counter()
        ctrl.control(k * 1e-3, state)
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def closed_loop_steps_per_s(p: BIDParams, duration: float = 60.0, reps: int = 5):
    """Median closed-loop control ticks per second at 1 ms (loop only, and whole simulate())."""
    simulate(p, duration=0.5, joystick=constant(2.0))
    loop, total = [], []
    for _ in range(reps):
        t0 = time.perf_counter()
        r = simulate(p, duration=duration, dt=1e-3, joystick=constant(2.0, 0.0, 0.2))
        total.append(r.control_steps / (time.perf_counter() - t0))
        loop.append(r.control_steps / r.wall_time_s)
    return statistics.median(loop), statistics.median(total)


def main(smoke: bool = False) -> None:
    """Print the figures; ``smoke``: a few calls and one 1 s run (every path, seconds)."""
    p = BIDParams()
    calls = 20 if smoke else 2000
    k = replan_kernel_s(p, 1000 if smoke else 20_000)
    py = replan_python_s(p, calls)
    ctl = controller_python_s(p, calls)
    loop, total = closed_loop_steps_per_s(p, *((1.0, 1) if smoke else (60.0, 5)))
    print(f"re-plan (2 stances, x and y), compiled kernel: median {k * 1e6:8.2f} us")
    print(f"re-plan through plan_preview() (Python API):   median {py * 1e6:8.2f} us")
    print(f"flight tick of BIDController.control():       median {ctl * 1e6:8.2f} us")
    print(f"closed loop at 1 ms, compiled loop:  {loop:12,.0f} steps/s "
          f"({loop / 1000:,.0f}x the paper's ~1000)")  # fmt: skip
    print(f"closed loop at 1 ms, whole simulate(): {total:10,.0f} steps/s "
          "(incl. sampling joystick/forces and allocation)")  # fmt: skip


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--smoke", action="store_true", help="tiny sizes (every path, seconds)")
    main(ap.parse_args().smoke)

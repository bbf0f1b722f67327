"""BID beyond the paper: the speed of the second closed loop (``runlab.bid.world``).

``simulate_world`` is written in Python around the compiled planner, so that each extension
is a switch; ``simulate`` is the compiled loop of the paper's BID. Both run the same 20 s at
1 m/s side by side in this process; the figure is the ratio and the control steps per
second. Prints medians of 3 runs; not a pass/fail test. ``--smoke``: 1 s runs and 2 stones,
once each (``tests/test_benchmarks.py``).
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from bench_slip import median_time
from runlab.bid import BIDParams, WorldOptions, simulate, simulate_world
from runlab.bid.steering import constant
from runlab.experiments.englsberger import stepping_stones


def _median_s(fn, reps: int = 3) -> float:
    fn()  # compile / warm
    return median_time(fn, reps)


def main(smoke: bool = False) -> None:
    """Print the figures; ``smoke``: 1 s runs and 2 stones, once each (seconds)."""
    p, joy = BIDParams(), constant(1.0)
    dur, reps = (1.0, 1) if smoke else (20.0, 3)
    ticks = round(dur / 1e-3)
    base = _median_s(lambda: simulate(p, duration=dur, joystick=joy, vel0=(1.0, 0.0, 0.0)),
                     reps)  # fmt: skip
    world = _median_s(lambda: simulate_world(p, dur, joystick=joy, vel0=(1.0, 0.0, 0.0)), reps)
    v0, crs, _ = stepping_stones.FULL.draw()  # the default seeded course, run to its end
    n = 2 if smoke else len(crs.stones)
    stones_run = simulate_world(p, stepping_stones.FULL.duration, joystick=constant(v0),
                                vel0=(v0, 0.0, 0.0), options=WorldOptions(stones=crs),
                                max_stances=n)  # fmt: skip
    steps = stones_run.control_steps
    stones = _median_s(lambda: simulate_world(p, stepping_stones.FULL.duration,
                                              joystick=constant(v0), vel0=(v0, 0.0, 0.0),
                                              options=WorldOptions(stones=crs),
                                              max_stances=n), reps)  # fmt: skip
    print(f"simulate (compiled loop), {dur:g} s at 1 m/s: {base:.3f} s, "
          f"{ticks / base:,.0f} steps/s")
    print(f"simulate_world, same run:              {world:.3f} s, {ticks / world:,.0f} steps/s "
          f"({world / base:.0f}x the compiled loop)")
    print(f"simulate_world over the default stepping-stone course ({n} stances, "
          f"{steps * 1e-3:.1f} s, 3 plans a tick, swinging feet): {stones:.3f} s, "
          f"{steps / stones:,.0f} steps/s")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--smoke", action="store_true", help="tiny sizes (every path, seconds)")
    main(ap.parse_args().smoke)

"""BID beyond the paper: the speed of the second closed loop (``runlab.bid.world``).

``simulate_world`` is written in Python around the compiled planner, so that each extension
is a switch; ``simulate`` is the compiled loop of the paper's BID. Both run the same 20 s at
1 m/s side by side in this process; the figure is the ratio and the control steps per
second. Prints medians of 3 runs; not a pass/fail test.
"""

from __future__ import annotations

import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

from bench_slip import median_time
from runlab.bid import BIDParams, WorldOptions, simulate, simulate_world
from runlab.bid.steering import constant
from runlab.bid.terrain import course


def _median_s(fn, reps: int = 3) -> float:
    fn()  # compile / warm
    return median_time(fn, reps)


def main() -> None:
    p, dur, joy = BIDParams(), 20.0, constant(1.0)
    ticks = round(dur / 1e-3)
    base = _median_s(lambda: simulate(p, duration=dur, joystick=joy, vel0=(1.0, 0.0, 0.0)))
    world = _median_s(lambda: simulate_world(p, dur, joystick=joy, vel0=(1.0, 0.0, 0.0)))
    stones = _median_s(lambda: simulate_world(p, 6.8, joystick=constant(1.15),
                                              vel0=(1.15, 0.0, 0.0),
                                              options=WorldOptions(stones=course(16))))
    print(f"simulate (compiled loop), 20 s at 1 m/s: {base:.3f} s, {ticks / base:,.0f} steps/s")
    print(f"simulate_world, same run:              {world:.3f} s, {ticks / world:,.0f} steps/s "
          f"({world / base:.0f}x the compiled loop)")
    print(f"simulate_world on 16 stepping stones (6.8 s, 3 plans a tick): {stones:.3f} s, "
          f"{6800 / stones:,.0f} steps/s")


if __name__ == "__main__":
    main()

"""SLIP speed figures: return map and dead-beat step, against a solve_ivp reference.

Run with ``make bench`` or ``.venv/bin/python benchmarks/bench_slip.py [--smoke]``
(``--smoke``: a few calls of each, for ``tests/test_benchmarks.py``). Prints medians; it
asserts nothing. The reference is a plain ``scipy.integrate.solve_ivp`` implementation
of the same return map (RK45 with event location for liftoff, analytic flight), written
here so that the ratio is measured side by side in one process.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import time

import numpy as np
from scipy.integrate import solve_ivp

from runlab.slip import ApexState, SlipParams, return_map
from runlab.slip.deadbeat import deadbeat_step


def reference_return_map(p: SlipParams, apex: ApexState, d: float, a: float,
                         rtol: float = 1e-10, atol: float = 1e-12) -> tuple[float, float]:
    """Straightforward solve_ivp implementation of the same apex-to-apex map."""
    m, k, l0, g = p.mass, p.stiffness, p.rest_length, p.gravity
    y_td = l0 * math.sin(a)
    s0 = [-l0 * math.cos(a), y_td, apex.speed, -math.sqrt(2 * g * (apex.height - y_td))]
    rdot_td = (s0[0] * s0[2] + s0[1] * s0[3]) / l0

    def force(s):
        r = math.hypot(s[0], s[1])
        return -k * (r - l0) - d * ((s[0] * s[2] + s[1] * s[3]) / r - rdot_td)

    def f(t, s):
        r = math.hypot(s[0], s[1])
        acc = force(s) / (m * r)
        return [s[2], s[3], acc * s[0], acc * s[1] - g]

    def liftoff(t, s):
        return force(s) if t > 1e-9 else 1.0

    liftoff.terminal = True
    liftoff.direction = -1
    sol = solve_ivp(f, (0.0, 5.0), s0, events=liftoff, rtol=rtol, atol=atol)
    s = sol.y_events[0][0]
    return s[1] + s[3] ** 2 / (2 * g), s[2]


def median_time(fn, n: int) -> float:
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main(smoke: bool = False) -> None:
    """Print the figures; ``smoke``: a few calls of each (every path, in about a second)."""
    # Calls of return_map and of the reference, targets, dead-beat calls, unreachable ones.
    sizes = (20, 3, 5, 10, 2) if smoke else (2000, 50, 200, 400, 20)
    fast_n, ref_n, n_targets, db_n, n_far = sizes
    p = SlipParams.human()
    apex = ApexState(1.0, 5.0)
    d, a = 0.0, 1.187
    return_map(p, apex, d, a)  # compile (or load the numba cache)
    deadbeat_step(p, apex, ApexState(1.05, 4.5))

    nxt = return_map(p, apex, d, a)
    ref = reference_return_map(p, apex, d, a)
    print(f"# SLIP benchmarks (human model, apex 1.0 m at 5.0 m/s), pid {os.getpid()}")
    print(f"return_map           next apex ({nxt.height:.10f}, {nxt.speed:.10f})")
    print(f"reference solve_ivp  next apex ({ref[0]:.10f}, {ref[1]:.10f})")
    dh, dv = abs(nxt.height - ref[0]), abs(nxt.speed - ref[1])
    print(f"agreement            {dh:.1e} m, {dv:.1e} m/s")

    t_rm = median_time(lambda: return_map(p, apex, d, a), fast_n)
    t_ref = median_time(lambda: reference_return_map(p, apex, d, a), ref_n)
    print(f"return_map median            {t_rm * 1e6:9.1f} us")
    print(f"solve_ivp reference median   {t_ref * 1e6:9.1f} us")
    print(f"speed-up (reference / runlab) {t_ref / t_rm:8.1f} x   (goal >= 10 x)")

    # Reachable targets by construction: the next apexes of random commands.
    rng = np.random.default_rng(0)
    targets = []
    while len(targets) < n_targets:
        zeta, ang = rng.uniform(-0.1, 0.1), rng.uniform(1.10, 1.22)
        try:
            targets.append(return_map(p, apex, zeta * math.sqrt(p.mass * p.stiffness), ang))
        except Exception:
            continue
    it = iter(targets * 10)
    t_db = median_time(lambda: deadbeat_step(p, apex, next(it)), db_n)
    t_db_fixed = median_time(lambda: deadbeat_step(p, apex, ApexState(1.05, 4.5)), db_n)
    print(f"deadbeat_step median ({n_targets} random reachable targets)    {t_db * 1e3:6.3f} ms")
    print(f"deadbeat_step median (1.0 m, 5 m/s -> 1.05 m, 4.5 m/s)  {t_db_fixed * 1e3:6.3f} ms"
          "   (goal < 5 ms)")
    # Unreachable targets: far from the apex; the answer is the closest command.
    far, times = [], []
    while len(far) < n_far:
        tg = ApexState(1.0 * rng.uniform(0.5, 2.0), max(0.0, 5.0 + rng.uniform(-4.0, 4.0)))
        t0 = time.perf_counter()
        cmd = deadbeat_step(p, apex, tg, strict=False)
        if not cmd.exact:
            far.append(tg)
            times.append(time.perf_counter() - t0)
    print(f"deadbeat_step on {n_far} unreachable targets: median "
          f"{statistics.median(times) * 1e3:6.1f} ms, max {max(times) * 1e3:6.1f} ms"
          "   (goal <= 10 ms)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--smoke", action="store_true", help="tiny sizes (every path, seconds)")
    main(ap.parse_args().smoke)

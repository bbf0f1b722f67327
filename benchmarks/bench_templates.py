"""Dead-beat cost of the two templates of Secer & Cinar, side by side in one process.

The paper argues that TSLIP-VPPC's 4-D dead-beat (Eq. 15) costs "drastically" more than
the SLIP's 2-D one (Eq. 5). Both templates are the ones embedded in runlab's biped
(:meth:`runlab.slip.SlipParams.robot`, :func:`runlab.biped.tslip_vppc.biped_tslip_params`),
on the same targets (the exact counts are printed): an apex at 0.74-0.88 m and 0.5-4 m/s, a
target within +-2 cm and +-0.3 m/s (and, for TSLIP, a pitch error of up to +-2 deg and
+-0.2 rad/s to correct to upright). Prints medians and return-map evaluations; asserts nothing.
``--smoke``: 3 targets instead of 60 (``tests/test_benchmarks.py``).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import numpy as np

from runlab.biped import BipedParams, PlanarBiped
from runlab.biped.tslip_vppc import biped_tslip_params
from runlab.slip import ApexState, SlipParams
from runlab.slip import deadbeat_step as slip_deadbeat
from runlab.slip import return_map as slip_map
from runlab.tslip import TslipApex
from runlab.tslip import deadbeat_step as tslip_deadbeat
from runlab.tslip import return_map as tslip_map


def cases(n: int = 60, seed: int = 0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        y, v = rng.uniform(0.74, 0.88), rng.uniform(0.5, 4.0)
        yield (y, v, y + rng.uniform(-0.02, 0.02), v + rng.uniform(-0.3, 0.3),
               np.radians(rng.uniform(-2, 2)), rng.uniform(-0.2, 0.2))  # fmt: skip


def timed(fn, *args, **kwargs):
    t0 = time.perf_counter()
    out = fn(*args, **kwargs)
    return time.perf_counter() - t0, out


def main(smoke: bool = False) -> None:
    """Print the figures; ``smoke``: on 3 targets (every path, seconds)."""
    slip = SlipParams.robot()
    tslip = biped_tslip_params(PlanarBiped(BipedParams()))
    slip_deadbeat(slip, ApexState(0.8, 2.0), ApexState(0.8, 2.0))  # compile
    tslip_deadbeat(tslip, TslipApex(0.8, 2.0, 0.0, 0.0), TslipApex(0.8, 2.0, 0.01, 0.0))
    rows = {"slip": [], "tslip": [], "tslip_warm": []}
    evals = {"slip": [], "tslip": [], "tslip_warm": []}
    exact = {"slip": 0, "tslip": 0, "tslip_warm": 0}
    t_map = {"slip": [], "tslip": []}
    for y, v, yt, vt, th, w in cases(3 if smoke else 60):
        t, c = timed(slip_deadbeat, slip, ApexState(y, v), ApexState(yt, vt), strict=False)
        rows["slip"].append(t)
        evals["slip"].append(c.iterations)
        exact["slip"] += c.exact
        t_map["slip"].append(timed(slip_map, slip, ApexState(y, v), c.damping,
                                   c.touchdown_angle)[0])  # fmt: skip
        apex, target = TslipApex(y, v, th, w), TslipApex(yt, vt, 0.0, 0.0)
        t, s = timed(tslip_deadbeat, tslip, apex, target)
        rows["tslip"].append(t)
        evals["tslip"].append(s.iterations)
        exact["tslip"] += s.exact
        t_map["tslip"].append(timed(tslip_map, tslip, apex, s)[0])
        # Warm start from the command of a slightly different apex (a closed loop's guess).
        near = TslipApex(y + 0.002, v + 0.01, th * 0.9, w * 0.9)
        g = tslip_deadbeat(tslip, near, target)
        t, s = timed(tslip_deadbeat, tslip, apex, target, guess=g.command())
        rows["tslip_warm"].append(t)
        evals["tslip_warm"].append(s.iterations)
        exact["tslip_warm"] += s.exact
    n = len(rows["slip"])
    med = {k: statistics.median(v) for k, v in rows.items()}
    print(f"dead-beat on {n} targets (median time, median return-map evaluations, "
          "exact):")  # fmt: skip
    for k, label in (("slip", "SLIP (Eq. 5, 2 unknowns)"), ("tslip", "TSLIP-VPPC (Eq. 15, 4)"),
                     ("tslip_warm", "TSLIP-VPPC, warm start")):  # fmt: skip
        print(f"  {label:28s} {med[k] * 1e3:8.3f} ms  {statistics.median(evals[k]):5.0f} evals"
              f"  {exact[k]}/{n} exact")  # fmt: skip
    print(f"  TSLIP / SLIP time ratio: {med['tslip'] / med['slip']:.1f}x "
          f"(warm: {med['tslip_warm'] / med['slip']:.1f}x)")  # fmt: skip
    ms = statistics.median(t_map["slip"]) * 1e6
    mt = statistics.median(t_map["tslip"]) * 1e6
    print(f"  one return map: SLIP {ms:.1f} us, TSLIP {mt:.1f} us ({mt / ms:.1f}x)")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--smoke", action="store_true", help="tiny sizes (every path, seconds)")
    main(ap.parse_args().smoke)

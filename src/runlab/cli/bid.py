"""``runlab bid run`` and ``runlab bid max-down-force``."""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys

from runlab.cli.common import (
    add_output_args,
    command,
    emit,
    finite,
    given,
    group,
    progress,
)
from runlab.experiments.registry import BID_SCENARIOS


def _cmd_run(args: argparse.Namespace) -> int:
    from runlab.experiments.outputs import write_outputs
    from runlab.experiments.registry import study

    st = study(args.scenario)
    result = st.run(fast=args.fast)
    summary = result.summary
    paths = write_outputs(st.load().plot(result), summary, args.out, st.stem,
                          plot_path=args.plot)  # fmt: skip
    emit(summary, paths, args.json)
    if summary.get("fell"):
        sys.stderr.write(f"runlab: bid run '{args.scenario}' fell: {summary['failure_reason']} "
                         f"at t = {summary.get('failure_time_s')} s\n")  # fmt: skip
        return 1
    return 0


def _cmd_max_down_force(args: argparse.Namespace) -> int:
    from runlab.experiments.outputs import write_outputs
    from runlab.experiments.registry import study

    st = study("max-down-force")
    # Only the conditions typed replace the (full or fast) config's own.
    typed = {k: getattr(args, k) for k in (*READING_FLAGS, "touchdown_guard")
             if given(args, _flag(k))}
    cfg = dataclasses.replace(st.config(fast=args.fast), **typed)
    total = max(1, math.ceil(math.log2((cfg.hi - cfg.lo) / cfg.tol)))
    with progress(total, "bisection", not args.json) as update:
        result = st.run(config=cfg, progress=update)
    paths = write_outputs(st.load().plot(result), result.summary, args.out, st.stem,
                          plot_path=args.plot)  # fmt: skip
    if args.json:
        print(json.dumps(result.summary, indent=2))
    else:
        c = result.summary["conditions"]
        print(f"max continuous downward force: {result.summary['max_down_force_N']:.1f} N "
              f"(paper: about 750 N); speed {c['speed_m_per_s']:g} m/s, force from "
              f"{c['t_on_s']:g} s for {c['hold_s']:g} s then {c['after_s']:g} s without, "
              f"{c['touchdown_guard']} touchdown, failure below "
              f"{c['failure_height_m']:g} m")  # fmt: skip
        for kind, path in paths.items():
            print(f"{kind}: {path}")
    return 0


#: The test conditions of ``bid max-down-force`` (the readings of Sec. IV), as flags:
#: ``name -> (help, unit)``. Their defaults are those of the (full or fast) config, so a flag
#: applies only when typed; ``max_down_force.Config`` checks the values.
READING_FLAGS = {"speed": ("joystick forward speed [default: 0, hop in place]", "m/s"),
                 "t_on": ("force onset [default: 0.5]", "s"),
                 "hold": ("force duration [default: 10, --fast 2]", "s"),
                 "after": ("unperturbed running after the force [default: 0]", "s"),
                 "failure_height": ("CoM height above the floor that counts as a fall "
                                    "[default: 0, the simulator's failures only]",
                                    "m")}  # fmt: skip


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def add_commands(sub) -> None:
    """The ``bid`` command group."""
    bsub = group(sub, "bid", "3D point-mass running with the BID controller")
    run = command(bsub, "run", "run one BID scenario (figure + JSON summary)", _cmd_run,
                  "Run a scenario of Englsberger et al. (Figs. 6-12, Sec. IV) or beyond the paper "
                  "(terrain, stepping stones, a platform, an observer, leg limits) on the "
                  "point-mass biped.")
    run.add_argument("--scenario", required=True, choices=sorted(BID_SCENARIOS),
                     help="which study to run")  # fmt: skip
    run.add_argument("--plot", help="figure path [default: OUT/bid_<scenario>.png]")
    add_output_args(run)
    run.add_argument("--fast", action="store_true", help="short settings (as in the tests)")
    mdf = command(bsub, "max-down-force", "bisect the largest continuous downward force [N] "
                  "survived for 10 s", _cmd_max_down_force)  # fmt: skip
    mdf.add_argument("--plot", help="figure path [default: OUT/bid_max_down_force.png]")
    add_output_args(mdf)
    mdf.add_argument("--fast", action="store_true", help="2 s hold, 25 N tolerance")
    for name, (text, unit) in READING_FLAGS.items():
        mdf.add_argument(_flag(name), type=finite(_flag(name)),
                         help=text.replace(" [default", f" [{unit}] [default", 1),
                         metavar=unit.upper().replace("/", "_PER_"))  # fmt: skip
    mdf.add_argument("--touchdown-guard", choices=("predicted", "desired"),
                     help="touchdown rule: Eq. 7 from the state, or the fixed z_floor + dz_TD "
                          "(Sec. III-A literally) [default: predicted]")  # fmt: skip

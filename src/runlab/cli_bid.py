"""``runlab bid ...`` commands: thin wrappers over the BID experiments.

Wire into :mod:`runlab.cli` with ``add_bid_commands(sub)`` in ``build_parser``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from runlab.cli import _emit, _Parser, _progress, add_output_args


def _cmd_bid_run(args: argparse.Namespace) -> int:
    from runlab.experiments.bid_scenarios import run_scenario
    from runlab.experiments.outputs import write_outputs

    mod, result = run_scenario(args.scenario, fast=args.fast)
    summary = result.summary
    stem = "bid_" + args.scenario.replace("-", "_")
    paths = write_outputs(mod.plot(result), summary, args.out, stem, plot_path=args.plot)
    _emit(summary, paths, args.json)
    if summary.get("fell"):
        sys.stderr.write(f"runlab: bid run '{args.scenario}' fell: {summary['failure_reason']} "
                         f"at t = {summary.get('failure_time_s')} s\n")  # fmt: skip
        return 1
    return 0


def _cmd_bid_max_down_force(args: argparse.Namespace) -> int:
    from runlab.experiments import bid_max_down_force as mdf
    from runlab.experiments.outputs import write_outputs

    cfg = mdf.FAST if args.fast else mdf.Config()
    import math

    total = max(1, math.ceil(math.log2((cfg.hi - cfg.lo) / cfg.tol)))
    with _progress(total, "bisection", not args.json) as update:
        result = mdf.run(cfg, progress=update)
    paths = write_outputs(mdf.plot(result), result.summary, args.out, "bid_max_down_force",
                  plot_path=args.plot)  # fmt: skip
    if args.json:
        print(json.dumps(result.summary, indent=2))
    else:
        print(f"max continuous downward force: {result.summary['max_down_force_N']:.1f} N "
              f"(paper: about 750 N)")  # fmt: skip
        for kind, path in paths.items():
            print(f"{kind}: {path}")
    return 0


def add_bid_commands(subparsers) -> None:
    """Add the ``bid`` command group (``bid run``, ``bid max-down-force``) to ``subparsers``."""
    from runlab.experiments.bid_scenarios import SCENARIOS

    bid = subparsers.add_parser("bid", help="3D point-mass running with the BID controller")
    bsub = bid.add_subparsers(dest="bid_command", metavar="SUBCOMMAND", parser_class=_Parser)
    run = bsub.add_parser(
        "run",
        help="run one BID scenario (figure + JSON summary)",
        description="Run a scenario of Englsberger et al. (Figs. 7-12) on the point-mass biped.",
    )
    run.add_argument("--scenario", required=True, choices=sorted(SCENARIOS),
                     help="which study to run")  # fmt: skip
    run.add_argument("--plot", help="figure path [default: OUT/bid_<scenario>.png]")
    add_output_args(run)
    run.add_argument("--fast", action="store_true", help="short settings (as in the tests)")
    run.set_defaults(func=_cmd_bid_run)
    mdf = bsub.add_parser(
        "max-down-force",
        help="bisect the largest continuous downward force [N] survived for 10 s",
    )
    mdf.add_argument("--plot", help="figure path [default: OUT/bid_max_down_force.png]")
    add_output_args(mdf)
    mdf.add_argument("--fast", action="store_true", help="2 s hold, 25 N tolerance")
    mdf.set_defaults(func=_cmd_bid_max_down_force)


def bid_main_job(out_dir) -> dict:
    """The BID part of ``make run``: ``joystick`` and ``push-y`` at full settings.

    Writes ``bid_joystick.{png,json}`` and ``bid_push_y.{png,json}`` into ``out_dir``;
    returns ``{scenario: {"figure": path, "summary": path, "fell": bool}}``.
    """
    from runlab.experiments.bid_scenarios import run_scenario
    from runlab.experiments.outputs import write_outputs

    out = {}
    for name in ("joystick", "push-y"):
        mod, result = run_scenario(name)
        paths = write_outputs(mod.plot(result), result.summary, Path(out_dir),
                      "bid_" + name.replace("-", "_"))  # fmt: skip
        out[name] = {**paths, "fell": bool(result.summary["fell"])}
    return out

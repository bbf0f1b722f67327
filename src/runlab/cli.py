"""``runlab`` command-line interface: thin wrappers over the experiments.

Errors from runlab (bad flags, invalid parameters, failed runs) print one line,
``runlab: error: ...``, on stderr and exit with status 2; there is no traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, NoReturn

from runlab.errors import InvalidParameter, RunlabError

DEG2RAD = math.pi / 180.0  # degrees exist only here and in plots


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line and exit 2."""

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"runlab: error: {message} (see '{self.prog} --help')\n")
        raise SystemExit(2)


def _finite(name: str) -> Callable[[str], float]:
    def conv(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return v

    return conv


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return v


@contextmanager
def _progress(total: int, description: str, enabled: bool):
    """A rich progress bar on stderr when it is a terminal; yields an ``update(n)``."""
    if not enabled or not sys.stderr.isatty():
        yield None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    with Progress(
        "[progress.description]{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=True,
    ) as bar:
        task = bar.add_task(description, total=total)
        yield lambda n: bar.update(task, completed=n)


def add_output_args(parser: argparse.ArgumentParser) -> None:
    """The ``--out`` folder and ``--json`` flag every run command has."""
    parser.add_argument("--out", default="results", help="output folder [default: results]")
    parser.add_argument("--json", action="store_true", help="print the summary to stdout")


def _emit(summary: dict, paths: dict[str, str], as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary, indent=2))
    else:
        for kind, path in paths.items():
            print(f"{kind}: {path}")


# ---------------------------------------------------------------- slip
def _slip_params(args: argparse.Namespace):
    from runlab.slip import SlipParams

    base = SlipParams.robot() if args.model == "robot" else SlipParams.human()
    return SlipParams(
        mass=args.mass if args.mass is not None else base.mass,
        stiffness=args.stiffness if args.stiffness is not None else base.stiffness,
        rest_length=args.rest_length if args.rest_length is not None else base.rest_length,
        gravity=args.gravity,
    )


def _cmd_slip_run(args: argparse.Namespace) -> int:
    from runlab.experiments import slip_demo
    from runlab.slip import ApexState
    from runlab.slip.closed_loop import run_deadbeat
    from runlab.slip.schedule import constant, load_toml, transient_fig5

    p = _slip_params(args)
    default_start = (1.0, 5.0) if args.model == "human" else (0.9, 0.0)
    start = ApexState(
        height=args.start_height if args.start_height is not None else default_start[0],
        speed=args.start_speed if args.start_speed is not None else default_start[1],
    )
    if args.schedule == "transient":
        targets = transient_fig5()
    elif args.schedule is not None:
        start, targets = load_toml(args.schedule, start)
    else:
        target = ApexState(
            height=args.height if args.height is not None else start.height,
            speed=args.speed if args.speed is not None else start.speed,
        )
        targets = constant(target, args.steps)
    with _progress(len(targets), "SLIP steps", not args.json) as update:
        import time

        t0 = time.perf_counter()
        result = run_deadbeat(p, start, targets, strict=args.strict, progress=update)
        summary = result.summary()
        summary["wall_time_s"] = time.perf_counter() - t0
    paths = {}
    if not args.no_plot:
        paths = slip_demo.write(result, summary, args.out, stem="slip_run")
    else:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "slip_run.json").write_text(json.dumps(summary, indent=2))
        paths = {"summary": str(out / "slip_run.json")}
    _emit(summary, paths, args.json)
    inexact = summary["exact"].count(False)
    if inexact:
        sys.stderr.write(f"runlab: warning: {inexact} target(s) were unreachable; the closest "
                         "command was applied (see 'exact' in the summary)\n")  # fmt: skip
    if result.failure:
        sys.stderr.write(f"runlab: run stopped after {result.steps_completed} steps: "
                         f"{result.failure_message}\n")  # fmt: skip
        return 1
    return 0


def _cmd_slip_gait(args: argparse.Namespace) -> int:
    from runlab.slip import ApexState
    from runlab.slip.model import apex_energy
    from runlab.slip.stability import periodic_gaits

    p = _slip_params(args)
    energy = apex_energy(p, ApexState(args.height, args.speed))
    rows = []
    for deg in args.angle_deg:
        for g in periodic_gaits(p, energy, deg * DEG2RAD):
            rows.append(
                {
                    "touchdown_angle_deg": deg,
                    "apex_height_m": g.apex.height,
                    "apex_speed_m_per_s": g.apex.speed,
                    "eigenvalue": g.eigenvalue,
                    "stable": g.stable,
                }
            )
        if not any(r["touchdown_angle_deg"] == deg for r in rows):
            rows.append({"touchdown_angle_deg": deg, "apex_height_m": None, "stable": None})
    if args.json:
        print(json.dumps({"energy_J": energy, "gaits": rows}, indent=2))
    else:
        print(f"conservative SLIP, energy {energy:.1f} J")
        print(f"{'angle [deg]':>12} {'apex y [m]':>11} {'speed [m/s]':>12} {'eig':>9}  stable")
        for r in rows:
            if r["apex_height_m"] is None:
                print(f"{r['touchdown_angle_deg']:12.2f} {'-':>11} {'-':>12} {'-':>9}  no gait")
            else:
                print(
                    f"{r['touchdown_angle_deg']:12.2f} {r['apex_height_m']:11.4f} "
                    f"{r['apex_speed_m_per_s']:12.4f} {r['eigenvalue']:9.4f}  {r['stable']}"
                )
    return 0


def _add_slip_model_flags(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--model", choices=["human", "robot"], default="human",
                    help="preset: human (80 kg, 20 kN/m, 1 m) or robot (64 kg, 25 kN/m, "
                         "0.65 m) [default: human]")  # fmt: skip
    ap.add_argument("--mass", type=_finite("--mass"), help="override the mass [kg]")
    ap.add_argument("--stiffness", type=_finite("--stiffness"), help="override k [N/m]")
    ap.add_argument("--rest-length", type=_finite("--rest-length"), help="override l0 [m]")
    ap.add_argument("--gravity", type=_finite("--gravity"), default=9.81,
                    help="gravity [m/s^2] [default: 9.81]")  # fmt: skip


# ---------------------------------------------------------------- biped
def _cmd_biped_run(args: argparse.Namespace) -> int:
    from runlab.biped.controller import ControllerParams
    from runlab.experiments import biped_run

    eig = tuple(args.eigenvalues) if args.eigenvalues else ControllerParams().eigenvalues
    cfg = biped_run.BipedRunConfig(
        speed=args.speed, apex_height=args.apex_height, steps=args.steps,
        link_mass=args.link_mass, trunk_control=not args.no_trunk_control,
        schedule=args.schedule, controller=ControllerParams(eigenvalues=eig),
    )  # fmt: skip
    with _progress(cfg.steps, "biped strides", not args.json) as update:
        result = biped_run.run(cfg, progress=update)
    paths = biped_run.write(result, args.out, animate=args.animate)
    _emit(result.summary, paths, args.json)
    if result.summary["fell"]:
        sys.stderr.write(f"runlab: the biped fell after {result.summary['steps_completed']} "
                         f"steps: {result.summary['failure_message']}\n")  # fmt: skip
        return 1
    return 0


def _cmd_biped_sweep(args: argparse.Namespace) -> int:
    from runlab.experiments import biped_sweep

    cfg = biped_sweep.SweepConfig(
        speeds=tuple(args.speeds), link_masses=tuple(args.link_masses),
        apex_height=args.apex_height, steps=args.steps, settle=args.settle,
        trunk_control=not args.no_trunk_control,
    )  # fmt: skip
    n = len(cfg.speeds) * len(cfg.link_masses)
    with _progress(n, "biped sweep cells", not args.json) as update:
        result = biped_sweep.sweep(cfg, jobs=args.jobs, progress=update)
    paths = biped_sweep.write(result, args.out)
    _emit(result, paths, args.json)
    if not args.json:
        for c in result["cells"]:
            dev = "fell" if c["fell"] else f"{c['pitch_deviation_deg']:.4f} deg"
            print(f"  m_l {c['link_mass_kg']:g} kg, {c['speed_m_per_s']:g} m/s: {dev}")
    return 0 if result["all_completed"] else 1


def _add_biped_commands(sub) -> None:
    biped = sub.add_parser("biped", help="full-order planar biped running SLIP-like")
    bsub = biped.add_subparsers(dest="biped_command", metavar="SUBCOMMAND", parser_class=_Parser)
    run = bsub.add_parser(
        "run",
        help="simulate the biped under SLIP embedding and trunk control",
        description="Simulate the ATRIAS-like planar biped (Secer & Cinar) tracking dead-beat "
        "SLIP strides, with the momentum-based foot placement keeping the trunk upright.",
    )
    run.add_argument("--speed", type=_finite("--speed"), default=2.0,
                     help="target apex speed [m/s] [default: 2]")  # fmt: skip
    run.add_argument("--apex-height", type=_finite("--apex-height"), default=0.8,
                     help="target apex COM height [m] [default: 0.8]")  # fmt: skip
    run.add_argument("--steps", type=_positive_int, default=50, help="strides [default: 50]")
    run.add_argument("--link-mass", type=_finite("--link-mass"), default=0.5,
                     help="mass of each of the 8 leg links [kg] [default: 0.5]")  # fmt: skip
    run.add_argument("--no-trunk-control", action="store_true",
                     help="turn the momentum-based foot placement off")  # fmt: skip
    run.add_argument("--schedule", choices=["constant", "transient"], default="constant",
                     help="constant target, or the 50-step transient of Fig. 5")  # fmt: skip
    run.add_argument("--eigenvalues", type=_finite("--eigenvalues"), nargs=3,
                     help="closed-loop eigenvalues of the trunk PID [default: 0.4 0.45 0.5]")
    add_output_args(run)
    run.add_argument("--animate", metavar="FILE.gif", help="write a stick-figure animation")
    run.set_defaults(func=_cmd_biped_run)

    sw = bsub.add_parser(
        "sweep",
        help="steady-state pitch deviation over speeds and link masses (Fig. 4)",
        description="Run the biped at constant apex targets over a grid of speeds and link "
        "masses and report the largest apex pitch after the first strides (Fig. 4).",
    )
    sw.add_argument("--speeds", type=_finite("--speeds"), nargs="+",
                    default=[0.0, 1.0, 2.0, 3.0, 4.0], help="[m/s] [default: 0 1 2 3 4]")
    sw.add_argument("--link-masses", type=_finite("--link-masses"), nargs="+",
                    default=[0.25, 0.5, 1.0, 1.5, 2.0, 2.5],
                    help="[kg] [default: 0.25 0.5 1 1.5 2 2.5]")
    sw.add_argument("--apex-height", type=_finite("--apex-height"), default=0.8,
                    help="[m] [default: 0.8]")
    sw.add_argument("--steps", type=_positive_int, default=50,
                    help="strides per cell [default: 50]")  # fmt: skip
    sw.add_argument("--settle", type=int, default=15,
                    help="first stride counted in the deviation [default: 15]")
    sw.add_argument("--no-trunk-control", action="store_true")
    sw.add_argument("--jobs", type=_positive_int, default=1,
                    help="worker processes [default: 1]")
    add_output_args(sw)
    sw.set_defaults(func=_cmd_biped_sweep)


# ---------------------------------------------------------------- demo
def _cmd_demo(args: argparse.Namespace) -> int:
    from runlab.experiments import biped_run, slip_demo

    cfg = slip_demo.DemoConfig()
    total = 5 * cfg.steps_per_phase
    with _progress(total, "SLIP demo", True) as update:
        result, summary = slip_demo.run(cfg, progress=update)
    paths = slip_demo.write(result, summary, args.out)
    print(
        f"SLIP demo (Fig. 5 schedule on the robot-scale SLIP): {summary['steps_completed']} "
        f"steps, max apex error {summary['max_abs_height_error_m']:.2e} m / "
        f"{summary['max_abs_speed_error_m_per_s']:.2e} m/s"
    )
    for kind, path in paths.items():
        print(f"  {kind}: {path}")
    bcfg = biped_run.BipedRunConfig(schedule="transient", steps=50)
    with _progress(bcfg.steps, "biped transient (Fig. 5)", True) as update:
        brun = biped_run.run(bcfg, progress=update)
    bpaths = biped_run.write(brun, args.out, stem="biped_transient",
                             animate=Path(args.out) / "biped_transient.gif")  # fmt: skip
    s = brun.summary
    status = f"fell ({s['failure_message']})" if s["fell"] else "no fall"
    print(f"Biped, Fig. 5 transient with trunk control: {s['steps_completed']} steps, {status}, "
          f"COM tracking RMS {s['com_tracking_rms_m']:.2e} m, real-time factor "
          f"{s['real_time_factor']:.2f}")  # fmt: skip
    for kind, path in bpaths.items():
        print(f"  {kind}: {path}")
    on, off, cmp_summary = biped_run.compare_trunk_control()
    cpaths = biped_run.write_comparison(on, off, cmp_summary, args.out)
    off_s = cmp_summary["trunk_control_off"]
    print(f"Biped at 2 m/s, trunk control on vs off: without it |pitch| > 30 deg after "
          f"{off_s['steps_before_pitch_30deg']} strides (COM tracking RMS "
          f"{off_s['com_tracking_rms_m']:.2e} m)")  # fmt: skip
    for kind, path in cpaths.items():
        print(f"  {kind}: {path}")
    from runlab.cli_bid import bid_main_job

    print("BID 3D point-mass running (Englsberger et al.): joystick and push-y scenarios")
    for name, info in bid_main_job(args.out).items():
        print(f"  BID {name}: {info['figure']}, {info['summary']}")
    return 0 if result.failure is None else 1


def build_parser() -> argparse.ArgumentParser:
    """The ``runlab`` argument parser."""
    ap = _Parser(prog="runlab", description="runlab: model-based control of robotic running.")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    demo = sub.add_parser("demo", help="the main job of 'make run': figures and summaries")
    demo.add_argument("--out", default="results", help="output folder [default: results]")
    demo.set_defaults(func=_cmd_demo)

    _add_biped_commands(sub)
    from runlab.cli_bid import add_bid_commands  # lazy: cli_bid imports helpers from here

    add_bid_commands(sub)
    slip = sub.add_parser("slip", help="extended SLIP template with dead-beat control")
    slip_sub = slip.add_subparsers(dest="slip_command", metavar="SUBCOMMAND",
                                   parser_class=_Parser)  # fmt: skip
    run = slip_sub.add_parser(
        "run",
        help="simulate N steps under dead-beat control toward a target schedule",
        description="Simulate the extended SLIP under shifted-damping dead-beat control "
        "(Secer & Cinar Eq. 5). Targets come from --height/--speed/--steps, from "
        "--schedule FILE.toml, or from --schedule transient (the 50-step Fig. 5 schedule).",
    )
    _add_slip_model_flags(run)
    run.add_argument("--start-height", type=_finite("--start-height"),
                     help="initial apex height [m] [default: 1.0 human, 0.9 robot]")  # fmt: skip
    run.add_argument("--start-speed", type=_finite("--start-speed"),
                     help="initial apex speed [m/s] [default: 5.0 human, 0.0 robot]")  # fmt: skip
    run.add_argument("--height", type=_finite("--height"), help="target apex height [m]")
    run.add_argument("--speed", type=_finite("--speed"), help="target apex speed [m/s]")
    run.add_argument("--steps", type=_positive_int, default=10,
                     help="number of steps for a constant target [default: 10]")  # fmt: skip
    run.add_argument("--schedule", help="TOML schedule file, or 'transient' (Fig. 5)")
    add_output_args(run)
    run.add_argument("--no-plot", action="store_true", help="skip the figure")
    run.add_argument("--strict", action="store_true",
                     help="stop at the first unreachable target instead of applying the "
                          "closest command")  # fmt: skip
    run.set_defaults(func=_cmd_slip_run)

    gait = slip_sub.add_parser(
        "gait", help="periodic gaits and their stability for the conservative SLIP"
    )
    _add_slip_model_flags(gait)
    gait.add_argument("--height", type=_finite("--height"), default=1.0,
                      help="apex height fixing the energy [m] [default: 1.0]")  # fmt: skip
    gait.add_argument("--speed", type=_finite("--speed"), default=5.0,
                      help="apex speed fixing the energy [m/s] [default: 5.0]")  # fmt: skip
    gait.add_argument("--angle-deg", type=_finite("--angle-deg"), nargs="+",
                      default=[67.0, 68.0, 69.0],
                      help="touchdown angles from the ground [deg] [default: 67 68 69]",
                      )  # fmt: skip
    gait.add_argument("--json", action="store_true", help="print JSON")
    gait.set_defaults(func=_cmd_slip_gait)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``runlab`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except RunlabError as err:
        sys.stderr.write(f"runlab: error: {_one_line(err)}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("runlab: interrupted\n")
        return 130


def _one_line(err: Any) -> str:
    return " ".join(str(err).split())


if __name__ == "__main__":
    raise SystemExit(main())

__all__ = ["InvalidParameter", "build_parser", "main"]

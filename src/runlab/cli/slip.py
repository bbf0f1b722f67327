"""``runlab slip run`` and ``runlab slip gait``."""

from __future__ import annotations

import argparse
import json
import sys

from runlab.cli.common import (
    add_output_args,
    command,
    emit,
    finite,
    given,
    group,
    integer,
    param_flag,
    progress,
)
from runlab.errors import InvalidParameter
from runlab.slip.params import ApexState, SlipParams
from runlab.slip.schedule import MAX_STEPS
from runlab.units import DEG2RAD


def _params(args: argparse.Namespace) -> SlipParams:
    base = SlipParams.robot() if args.model == "robot" else SlipParams.human()
    return SlipParams(
        mass=args.mass if args.mass is not None else base.mass,
        stiffness=args.stiffness if args.stiffness is not None else base.stiffness,
        rest_length=args.rest_length if args.rest_length is not None else base.rest_length,
        gravity=args.gravity,
    )


def _cmd_run(args: argparse.Namespace) -> int:
    from runlab.experiments.outputs import write_outputs
    from runlab.experiments.secer_cinar import slip_demo, slip_run
    from runlab.slip.schedule import constant

    if args.schedule is not None:
        for flag in ("--steps", "--height", "--speed"):
            if given(args, flag):
                raise InvalidParameter(flag, getattr(args, flag[2:]), "left out with --schedule "
                                       "(the schedule sets the targets and their number)")
    p = _params(args)
    h0, v0 = slip_run.PRESET_START[args.model]
    start = ApexState(height=args.start_height if args.start_height is not None else h0,
                      speed=args.start_speed if args.start_speed is not None else v0)  # fmt: skip
    targets = ()
    if args.schedule is None:
        target = ApexState(height=args.height if args.height is not None else start.height,
                           speed=args.speed if args.speed is not None else start.speed)  # fmt: skip
        targets = tuple(constant(target, args.steps))
    cfg = slip_run.SlipRunConfig(params=p, start=start, targets=targets, schedule=args.schedule,
                                 strict=args.strict)  # fmt: skip
    n = len(cfg.resolve()[1])
    with progress(n, "SLIP steps", not args.json) as update:
        result = slip_run.run(cfg, progress=update)
    summary = result.summary
    fig = None if args.no_plot else slip_demo.plot(result)
    if fig is None:
        from pathlib import Path

        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "slip_run.json").write_text(json.dumps(summary, indent=2))
        paths = {"summary": str(out / "slip_run.json")}
    else:
        paths = write_outputs(fig, summary, args.out, "slip_run")
    emit(summary, paths, args.json)
    if not args.json:
        done, want = summary["steps_completed"], summary["steps_requested"]
        state = (f"stopped: {summary['failure_reason']}" if summary["failure_reason"]
                 else "no fall")  # fmt: skip
        print(f"slip: {done} of {want} steps, {state}; {summary['exact'].count(True)} exact "
              f"dead-beat steps; largest apex errors "
              f"{summary['max_abs_height_error_m']:.2e} m / "
              f"{summary['max_abs_speed_error_m_per_s']:.2e} m/s; {summary['sim_time_s']:.2f} s "
              f"simulated in {summary['wall_time_s']:.2f} s")  # fmt: skip
    inexact = summary["exact"].count(False)
    if inexact:
        sys.stderr.write(f"runlab: warning: {inexact} target(s) were unreachable; the closest "
                         "command was applied (see 'exact' in the summary)\n")  # fmt: skip
    if result.run.failure:
        sys.stderr.write(f"runlab: run stopped after {result.run.steps_completed} steps: "
                         f"{result.run.failure.message}\n")  # fmt: skip
        return 1
    return 0


def _cmd_gait(args: argparse.Namespace) -> int:
    from runlab.slip.model import apex_energy
    from runlab.slip.params import check_apex
    from runlab.slip.stability import periodic_gaits

    p = _params(args)
    apex = ApexState(args.height, args.speed)
    try:
        check_apex("apex", apex)
    except InvalidParameter:
        raise InvalidParameter("--height/--speed", (args.height, args.speed),
                               "an apex within 1000 m and +-1000 m/s") from None
    energy = apex_energy(p, apex)
    rows = []
    for deg in args.angle_deg:
        for g in periodic_gaits(p, energy, deg * DEG2RAD):
            rows.append({"touchdown_angle_deg": deg, "apex_height_m": g.apex.height,
                         "apex_speed_m_per_s": g.apex.speed, "eigenvalue": g.eigenvalue,
                         "stable": g.stable})  # fmt: skip
        if not any(r["touchdown_angle_deg"] == deg for r in rows):
            rows.append({"touchdown_angle_deg": deg, "apex_height_m": None, "stable": None})
    if args.json:
        print(json.dumps({"energy_J": energy, "gaits": rows}, indent=2))
        return 0
    print(f"conservative SLIP, energy {energy:.1f} J")
    print(f"{'angle [deg]':>12} {'apex y [m]':>11} {'speed [m/s]':>12} {'eig':>9}  stable")
    for r in rows:
        if r["apex_height_m"] is None:
            print(f"{r['touchdown_angle_deg']:12.2f} {'-':>11} {'-':>12} {'-':>9}  no gait")
        else:
            print(f"{r['touchdown_angle_deg']:12.2f} {r['apex_height_m']:11.4f} "
                  f"{r['apex_speed_m_per_s']:12.4f} {r['eigenvalue']:9.4f}  {r['stable']}")
    return 0


def _model_flags(ap: argparse.ArgumentParser) -> None:
    h, r = SlipParams.human(), SlipParams.robot()
    ap.add_argument("--model", choices=["human", "robot"], default="human",
                    help=f"preset: human ({h.mass:g} kg, {h.stiffness:g} N/m, {h.rest_length:g} "
                         f"m) or robot ({r.mass:g} kg, {r.stiffness:g} N/m, {r.rest_length:g} m) "
                         "[default: human]")  # fmt: skip
    ap.add_argument("--mass", type=finite("--mass"), help="override the mass [kg]")
    ap.add_argument("--stiffness", type=finite("--stiffness"), help="override k [N/m]")
    ap.add_argument("--rest-length", type=finite("--rest-length"), help="override l0 [m]")
    param_flag(ap, "--gravity", SlipParams, "gravity", "gravity")


def add_commands(sub) -> None:
    """The ``slip`` command group."""
    ssub = group(sub, "slip", "extended SLIP template with dead-beat control")
    run = command(ssub, "run", "simulate N steps under dead-beat control toward a target "
                  "schedule", _cmd_run, "Simulate the extended SLIP under shifted-damping "
                  "dead-beat control (Secer & Cinar Eq. 5). Targets come from "
                  "--height/--speed/--steps, from --schedule FILE.toml, or from --schedule "
                  "transient (the 50-step Fig. 5 schedule).")  # fmt: skip
    _model_flags(run)
    run.add_argument("--start-height", type=finite("--start-height"),
                     help="initial apex height [m] [default: 1.0 human, 0.9 robot]")  # fmt: skip
    run.add_argument("--start-speed", type=finite("--start-speed"),
                     help="initial apex speed [m/s] [default: 5.0 human, 0.0 robot]")  # fmt: skip
    run.add_argument("--height", type=finite("--height"), help="target apex height [m]")
    run.add_argument("--speed", type=finite("--speed"), help="target apex speed [m/s]")
    run.add_argument("--steps", type=integer("--steps", 1, MAX_STEPS), default=10,
                     help=f"number of steps for a constant target, at most {MAX_STEPS} "
                     "[default: 10]")  # fmt: skip
    run.add_argument("--schedule", help="TOML schedule file, or 'transient' (Fig. 5)")
    add_output_args(run)
    run.add_argument("--no-plot", action="store_true", help="skip the figure")
    run.add_argument("--strict", action="store_true",
                     help="stop at the first unreachable target instead of applying the "
                          "closest command")  # fmt: skip

    gait = command(ssub, "gait", "periodic gaits and their stability for the conservative SLIP",
                   _cmd_gait)  # fmt: skip
    _model_flags(gait)
    gait.add_argument("--height", type=finite("--height"), default=1.0,
                      help="apex height fixing the energy [m] [default: 1.0]")  # fmt: skip
    gait.add_argument("--speed", type=finite("--speed"), default=5.0,
                      help="apex speed fixing the energy [m/s] [default: 5.0]")  # fmt: skip
    gait.add_argument("--angle-deg", type=finite("--angle-deg"), nargs="+",
                      default=[67.0, 68.0, 69.0],
                      help="touchdown angles from the ground [deg] [default: 67 68 69]")
    gait.add_argument("--json", action="store_true", help="print JSON")

"""``runlab biped run``, ``sweep``, ``robustness`` and ``mjcf``."""

from __future__ import annotations

import argparse
import sys

from runlab.cli.common import (
    add_output_args,
    biped_line,
    command,
    emit,
    finite,
    given,
    group,
    param_flag,
    progress,
)


def _cmd_run(args: argparse.Namespace) -> int:
    from runlab.biped import BipedParams, ControllerParams
    from runlab.biped.actuators import NO_LIMITS, ActuatorParams
    from runlab.biped.options import SimOptions
    from runlab.biped.sensors import preset
    from runlab.errors import InvalidParameter
    from runlab.experiments.outputs import write_outputs
    from runlab.experiments.secer_cinar import biped_run, fig5_compare

    both = args.controller == "both"
    if args.schedule == "transient":
        for flag in ("--speed", "--apex-height"):
            if given(args, flag):
                raise InvalidParameter(flag, getattr(args, flag[2:].replace("-", "_")),
                                       "left out with --schedule transient (Fig. 5 sets the "
                                       "targets)")  # fmt: skip
    actuators = NO_LIMITS
    if args.actuators == "atrias" or args.torque_limit is not None:
        cap = args.torque_limit
        if cap is None:
            actuators = ActuatorParams()
        elif not cap > 0:
            raise InvalidParameter("--torque-limit", cap, "a torque > 0 [N m]")
        else:
            actuators = ActuatorParams.capped(cap)
    if args.plant == "mujoco" and args.control == "ideal":
        raise InvalidParameter("--control", "ideal", "'strict' with --plant mujoco (MuJoCo's "
                               "contacts are seen at ticks)")  # fmt: skip
    if args.sensor_scale is not None and args.sensors == "none":
        raise InvalidParameter("--sensor-scale", args.sensor_scale, "used with --sensors mti1")
    if args.sensor_scale is not None and not 0.0 <= args.sensor_scale <= 100.0:
        raise InvalidParameter("--sensor-scale", args.sensor_scale, "in [0, 100]")
    sensors = preset(args.sensors, 1.0 if args.sensor_scale is None else args.sensor_scale)
    sim = SimOptions(update_on_event=args.control == "ideal", actuators=actuators,
                     plant=args.plant, sensors=sensors)
    if args.gait != "paper" and given(args, "--apex-height"):
        raise InvalidParameter("--apex-height", args.apex_height, "left out with --gait "
                               f"{args.gait} (the designed gait sets its apex height)")
    cfg = biped_run.BipedRunConfig(
        speed=args.speed, apex_height=args.apex_height, steps=args.steps, gait=args.gait,
        schedule=args.schedule, robot=BipedParams(link_mass=args.link_mass),
        controller=ControllerParams(eigenvalues=tuple(args.eigenvalues),
                                    trunk_control=not args.no_trunk_control),
        strategy="momentum" if both else args.controller, sim=sim,
    )  # fmt: skip
    if both and args.animate:
        raise InvalidParameter("--animate", args.animate, "used with one controller, not "
                               "--controller both")  # fmt: skip
    total = cfg.steps * (2 if both else 1)
    with progress(total, "biped strides", not args.json) as update:
        result = (fig5_compare if both else biped_run).run(cfg, progress=update)
    if both:
        paths = write_outputs(fig5_compare.plot(result), result.summary, args.out,
                              "biped_compare")  # fmt: skip
        summaries = result.summary["controllers"]
    else:
        paths = biped_run.write(result, args.out, animate=args.animate)
        summaries = {cfg.strategy: result.summary}
    emit(result.summary, paths, args.json)
    if not args.json:
        for n, s in summaries.items():
            print(biped_line(n, s))
    fell = [n for n, s in summaries.items() if s["fell"]]
    for n in fell:
        s = summaries[n]
        sys.stderr.write(f"runlab: the biped ({n}) fell after {s['steps_completed']} steps: "
                         f"{s['failure_message']}\n")  # fmt: skip
    return 1 if fell else 0


def _cmd_sweep(args: argparse.Namespace) -> int:
    from runlab.errors import InvalidParameter
    from runlab.experiments.outputs import write_outputs
    from runlab.experiments.secer_cinar import fig4_sweep

    cfg = fig4_sweep.SweepConfig(
        speeds=tuple(args.speeds), link_masses=tuple(args.link_masses),
        apex_height=args.apex_height, steps=args.steps, settle=args.settle,
        trunk_control=not args.no_trunk_control, jobs=args.jobs, controller=args.controller,
    )  # fmt: skip
    n = len(cfg.cells())
    if args.resume and args.store is None:
        raise InvalidParameter("--resume", True, "used with --store DIR")
    grid = {"store": args.store, "resume": args.resume, "scheduler": args.scheduler}
    with progress(n, "biped sweep cells", not args.json) as update:
        result = fig4_sweep.run(cfg, progress=update, **grid)
    summary = result.summary
    paths = write_outputs(fig4_sweep.plot(result), summary, args.out, "biped_sweep")
    emit(summary, paths, args.json)
    if not args.json:
        for c in summary["cells"]:
            dev = "fell" if c["fell"] else f"{c['pitch_deviation_deg']:.4f} deg"
            print(f"  {c['controller']}: m_l {c['link_mass_kg']:g} kg, "
                  f"{c['speed_m_per_s']:g} m/s: {dev}")  # fmt: skip
    fell = [c for c in summary["cells"] if c["fell"]]
    if fell:
        cells = ", ".join(f"{c['controller']} m_l {c['link_mass_kg']:g} kg {c['speed_m_per_s']:g} "
                          f"m/s ({c['failure_reason']})" for c in fell)  # fmt: skip
        sys.stderr.write(f"runlab: {len(fell)} of {len(summary['cells'])} cells fell: {cells}\n")
    return 0 if summary["all_completed"] else 1


def _cmd_robustness(args: argparse.Namespace) -> int:
    from runlab.experiments.outputs import write_outputs
    from runlab.experiments.secer_cinar import robustness

    # An unset flag takes the hardware scenario's value under --disturbance hardware.
    base = robustness.HARDWARE if args.disturbance == "hardware" else robustness.FULL
    given = {name: getattr(args, name)
             for name in ("magnitude", "steps", "gait", "sensors", "clearance",
                          "settle_height")}
    cfg = robustness.RobustnessConfig(
        disturbance=args.disturbance, seeds=args.seeds, controller=args.controller,
        speed=args.speed, plant=args.plant,
        **{k: getattr(base, k) if v is None else v for k, v in given.items()},
    )  # fmt: skip
    with progress(cfg.seeds, "robustness seeds", not args.json) as update:
        result = robustness.run(cfg, progress=update)
    summary = result.summary
    paths = write_outputs(robustness.plot(result), summary, args.out, "biped_robustness")
    emit(summary, paths, args.json)
    if not args.json:
        for x in summary["runs"]:
            state = f"fell ({x['failure_reason']})" if x["fell"] else "survived"
            print(f"  seed {x['seed']}: {x['steps_completed']} strides, {state}, "
                  f"largest pitch {x['max_pitch_deg']:.2f} deg")  # fmt: skip
        print(f"  {summary['survived']} of {summary['seeds']} survived")
    return 0


def _cmd_envelope(args: argparse.Namespace) -> int:
    from runlab.errors import InvalidParameter
    from runlab.experiments.outputs import write_outputs
    from runlab.experiments.secer_cinar import envelope

    try:
        cfg = envelope.EnvelopeConfig(speeds=tuple(args.speeds), torque_limit=args.torque_limit,
                                      verify_steps=args.verify_steps,
                                      controller=args.controller)  # fmt: skip
    except InvalidParameter as e:  # name the flag, not the field
        flag = "--" + e.name.split(".")[-1].replace("_", "-")
        raise InvalidParameter(flag, e.value, e.allowed) from None
    with progress(envelope.steps(cfg), "envelope speeds and runs", not args.json) as update:
        result = envelope.run(cfg, progress=update)
    s = result.summary
    paths = write_outputs(envelope.plot(result), s, args.out, "biped_envelope")
    emit(s, paths, args.json)
    if not args.json:
        print(f"  peak hip torque of the planned strides [N m], cap {s['limit_Nm']:g} N m:")
        for v, p, g in zip(s["speeds"], s["peak_torque_Nm"]["paper"], s["gaits"], strict=True):
            paper = "cannot run" if p is None else f"{p:6.0f}"
            fit = "" if g["feasible"] else "  (outside the envelope or the geometry)"
            print(f"  {v:4.1f} m/s: paper {paper}, designed {g['peak_torque_Nm']:6.0f} "
                  f"(k {g['stiffness_N_per_m'] / 1e3:.1f} kN/m, l0 {g['rest_length_m']:.3f} m, "
                  f"apex {g['apex_height_m']:.3f} m){fit}")  # fmt: skip
        for r in s["runs"]:
            state = f"fell ({r['failure_reason']})" if r["fell"] else "ran"
            print(f"  run {r['controller']} {r['speed_m_per_s']:g} m/s: {state}, "
                  f"{r['steps_completed']}/{r['steps']} strides, peak "
                  f"{r['peak_torque_Nm']:.0f} N m")  # fmt: skip
    return 1 if any(r["fell"] for r in s["runs"]) else 0


GAIT_HELP = ("paper: runlab's reading of the paper's gait (k 25 kN/m, l0 0.65 m); atrias: "
             "the gait designed within ATRIAS's torque envelope (runlab biped envelope) "
             "[default: paper]")

SENSORS_HELP = ("none: the controller sees the state; mti1: it sees only the estimate of an "
                "EKF fusing an MTi-1 class IMU, 14-bit motor encoders and contact detected 2 "
                "ticks late (runlab.biped.sensors) [default: none]")

PLANT_HELP = ("the simulated plant: runlab's rigid-body hybrid model, or the same robot in "
              "MuJoCo (soft contact with friction, contacts seen at ticks; strict control "
              "only) [default: runlab]")


def _cmd_mjcf(args: argparse.Namespace) -> int:
    from pathlib import Path

    from runlab.biped import BipedParams
    from runlab.biped.mjcf import mjcf_xml
    from runlab.errors import InvalidParameter

    path = Path(args.out_file)
    if path.is_dir() or not path.parent.is_dir():
        raise InvalidParameter("--out", args.out_file, "a file path in an existing directory")
    xml = mjcf_xml(BipedParams(link_mass=args.link_mass))
    path.write_text(xml)
    print(path)
    return 0


def add_commands(sub) -> None:
    """The ``biped`` command group."""
    from runlab.biped import BipedParams, ControllerParams
    from runlab.biped.gait import GAITS
    from runlab.biped.sensors import PRESETS
    from runlab.experiments.secer_cinar.biped_run import STRATEGIES, BipedRunConfig
    from runlab.experiments.secer_cinar.fig4_sweep import SweepConfig

    bsub = group(sub, "biped", "full-order planar biped running SLIP-like")
    run = command(bsub, "run", "simulate the biped under SLIP embedding and trunk control",
                  _cmd_run, "Simulate the ATRIAS-like planar biped (Secer & Cinar) tracking "
                  "dead-beat SLIP strides, with the momentum-based foot placement keeping the "
                  "trunk upright, or dead-beat TSLIP-VPPC strides (the paper's "
                  "baseline).")  # fmt: skip
    for flag, cls, name, text in (
        ("--speed", BipedRunConfig, "speed", "target apex speed"),
        ("--apex-height", BipedRunConfig, "apex_height", "target apex COM height"),
        ("--steps", BipedRunConfig, "steps", "strides"),
        ("--link-mass", BipedParams, "link_mass", "mass of each of the 8 leg links"),
        ("--schedule", BipedRunConfig, "schedule",
         "constant target, or the 50-step transient of Fig. 5"),
        ("--eigenvalues", ControllerParams, "eigenvalues",
         "closed-loop eigenvalues of the trunk PID"),
    ):  # fmt: skip
        param_flag(run, flag, cls, name, text)
    run.add_argument("--controller", choices=[*STRATEGIES, "both"], default="momentum",
                     help="momentum-based foot placement (the paper's), the TSLIP-VPPC "
                     "baseline, or both on the same schedule (Fig. 5) [default: momentum]")
    run.add_argument("--no-trunk-control", action="store_true",
                     help="turn the momentum-based foot placement off")  # fmt: skip
    run.add_argument("--control", choices=["strict", "ideal"], default="strict",
                     help="ideal: the torque is recomputed at a contact event inside a tick "
                     "(a zero-latency foot switch); strict: a zero-order hold, the torque "
                     "changes only at the 1 kHz ticks [default: strict]")  # fmt: skip
    run.add_argument("--actuators", choices=["none", "atrias"], default="none",
                     help="none: ideal torque sources; atrias: the torque cap and motor line "
                     "of runlab.biped.actuators (ATRIAS: 600 N m clamp, 1210 N m stall) "
                     "[default: none]")  # fmt: skip
    run.add_argument("--torque-limit", type=finite("--torque-limit"), metavar="NM",
                     help="joint torque cap [N m] on ATRIAS's motor line (implies "
                     "--actuators atrias with that cap)")  # fmt: skip
    run.add_argument("--plant", choices=["runlab", "mujoco"], default="runlab",
                     help=PLANT_HELP)
    run.add_argument("--gait", choices=list(GAITS), default="paper", help=GAIT_HELP)
    run.add_argument("--sensors", choices=list(PRESETS), default="none", help=SENSORS_HELP)
    run.add_argument("--sensor-scale", type=finite("--sensor-scale"), metavar="K",
                     help="with --sensors mti1: K times the data-sheet noise, bias and "
                     "encoder quantum [default: 1]")  # fmt: skip
    add_output_args(run)
    run.add_argument("--animate", metavar="FILE.gif", help="write a stick-figure animation")

    sw = command(bsub, "sweep", "steady-state pitch deviation over speeds and link masses "
                 "(Fig. 4)", _cmd_sweep, "Run the biped at constant apex targets over a grid of "
                 "speeds and link masses and report the largest apex pitch after the first "
                 "strides (Fig. 4).")  # fmt: skip
    for flag, name, text in (
        ("--speeds", "speeds", "apex speed targets"),
        ("--link-masses", "link_masses", "link masses"),
        ("--apex-height", "apex_height", "apex height target"),
        ("--steps", "steps", "strides per cell"),
        ("--settle", "settle", "first stride counted in the deviation"),
        ("--jobs", "jobs", "worker processes"),
        ("--controller", "controller", "which controllers to run"),
    ):  # fmt: skip
        param_flag(sw, flag, SweepConfig, name, text)
    sw.add_argument("--no-trunk-control", action="store_true")
    sw.add_argument("--store", metavar="DIR", help="results store: every finished cell is "
                    "written there at once (one JSON file a cell, keyed by its config and the "
                    "runlab version)")  # fmt: skip
    sw.add_argument("--resume", action="store_true",
                    help="read the cells already in --store instead of running them")
    sw.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                    help="run the cells on this Dask distributed scheduler (--jobs is then "
                    "ignored)")  # fmt: skip
    add_output_args(sw)

    from runlab.experiments.secer_cinar.robustness import RobustnessConfig

    rb = command(bsub, "robustness", "seeded runs under a disturbance: survival table and "
                 "figure", _cmd_robustness, "Run N seeded constant-target runs of the biped "
                 "under a disturbance the controller is not told about, and report for each "
                 "seed the strides completed, whether it fell and the largest pitch. The "
                 "disturbances: model-error (the controller's trunk mass, trunk inertia and "
                 "link mass each off by +-MAGNITUDE, a relative error, a random sign per "
                 "seed), ground-step (the ground steps by +-MAGNITUDE metres at a random "
                 "stride), push (an impulse of +-MAGNITUDE N s on the hip at a random "
                 "moment; in MuJoCo a one-tick pulse), noise (sensor noise of MAGNITUDE "
                 "rad on the joint angles and "
                 "the pitch, 100x that in rad/s on their rates), delay (the controller "
                 "sees the state MAGNITUDE ticks old) and sensors (the controller sees "
                 "the estimate from the sensor model at MAGNITUDE times its data-sheet "
                 "noise). hardware is the hardware scenario, all at once: the designed "
                 "gait, ATRIAS's torque limits, the sensor model and estimator, one tick of "
                 "delay, a +-10% model error and unforeseen ground steps of +-MAGNITUDE "
                 "metres every 2 to 4 strides, 100 strides (its flags' defaults: --magnitude "
                 "0.05 --steps 100 --gait atrias --sensors mti1 --clearance 0.25 "
                 "--settle-height 0.07).")  # fmt: skip
    for flag, name, text, kw in (
        ("--disturbance", "disturbance", "the disturbance", {}),
        ("--magnitude", "magnitude", "its size; model-error: the relative error (0.1 = "
         "+-10%); ground-step and hardware: the step height [m]; push: the impulse [N s]; "
         "noise: the angle noise's standard deviation [rad]; delay: ticks; sensors: the "
         "multiple of the data sheet's noise; hardware's default 0.05", {"default": None}),
        ("--seeds", "seeds", "runs (seeds 0 .. N-1)", {}),
        ("--steps", "steps", "strides per run; hardware's default 100", {"default": None}),
        ("--controller", "controller", "the controller", {}),
        ("--speed", "speed", "target apex speed", {}),
    ):  # fmt: skip
        param_flag(rb, flag, RobustnessConfig, name, text, **kw)
    rb.add_argument("--plant", choices=["runlab", "mujoco"], default="runlab", help=PLANT_HELP)
    rb.add_argument("--gait", choices=list(GAITS), default=None,
                    help=GAIT_HELP.replace("[default: paper]", "[default: paper; hardware: "
                                           "atrias]"))  # fmt: skip
    rb.add_argument("--sensors", choices=list(PRESETS), default=None,
                    help=SENSORS_HELP.replace("[default: none]", "[default: none; hardware: "
                                              "mti1]"))  # fmt: skip
    rb.add_argument("--clearance", type=finite("--clearance"), metavar="M",
                    help="the swing foot's clearance [m], in [0, 0.5] (ControllerParams."
                    "clearance) [default: 0.08; hardware: 0.25]")  # fmt: skip
    rb.add_argument("--settle-height", type=finite("--settle-height"), metavar="M",
                    help="the swing foot ends its forward motion this high above the "
                    "ground it believes and descends vertically [m], in [0, 0.5] "
                    "(ControllerParams.settle_height) [default: 0; hardware: 0.07]")  # fmt: skip
    add_output_args(rb)

    from runlab.experiments.secer_cinar.envelope import EnvelopeConfig

    ev = command(bsub, "envelope", "peak joint torque against speed: the paper's gait and "
                 "the designed gaits", _cmd_envelope, "For each speed, the peak hip torque of "
                 "the planned strides on this robot's legs for the paper's gait and for the "
                 "gait designed within the torque cap and the motor line (apex height, leg "
                 "stiffness and rest length chosen to minimise it; runlab.biped.gait). With "
                 "--verify-steps N, each speed also runs N strides closed loop on the "
                 "designed gait with the limits on.")  # fmt: skip
    for flag, name, text in (
        ("--speeds", "speeds", "apex speeds"),
        ("--torque-limit", "torque_limit", "joint torque cap, on ATRIAS's motor line"),
        ("--verify-steps", "verify_steps", "closed-loop strides per speed and controller "
         "(0: the plan only)"),
        ("--controller", "controller", "the controllers the verification runs"),
    ):  # fmt: skip
        param_flag(ev, flag, EnvelopeConfig, name, text)
    add_output_args(ev)

    mj = command(bsub, "mjcf", "write the MuJoCo model (MJCF) of the biped", _cmd_mjcf,
                 "Write the MJCF that the MuJoCo plant loads, generated from the biped's "
                 "parameters: a planar root, parallelogram legs closed by equality "
                 "constraints, point-like feet with soft contact and friction, and motors "
                 "on the four hip joints.")  # fmt: skip
    mj.add_argument("--out", dest="out_file", required=True, metavar="FILE.xml",
                    help="where to write it")
    param_flag(mj, "--link-mass", BipedParams, "link_mass", "mass of each of the 8 leg links")

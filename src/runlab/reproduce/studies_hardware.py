"""The report's study of a biped that could be built (issue 23): S1's controllers within
ATRIAS's torques, on the sensor model, through the disturbances a robot meets.

Every case runs both controllers; runlab's targets bind the momentum controller. The cases
run at two swing clearances, the default 0.08 m and the hardware scenario's 0.25 m: a foot
lifted 8 cm trips on an unseen step up of 10 cm, so the targets are judged at 0.25 m, and the
table shows both. At 0.25 m the hardware scenario's swing foot also ends its forward motion
7 cm up (``RobustnessConfig.settle_height``); the 0.08 m column is the default swing.
"""

from __future__ import annotations

from runlab.reproduce.papers import S1
from runlab.reproduce.study import Number, Part, ReportStudy, Verdict, target

#: Speeds [m/s] of the envelope under ATRIAS's 600 N m clamp and its 1210 N m motor peak.
SPEEDS_600 = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5)
SPEEDS_1210 = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)
#: The swing clearances [m] every robustness case runs at; the targets are judged at the
#: second (:data:`JUDGED`).
CLEARANCES = (0.08, 0.25)
JUDGED = 0.25  # the hardware scenario's (robustness.HARDWARE.clearance)
#: ``(key, label, disturbance, magnitude, plant, survivors needed of 10)``.
CASES = (
    ("sensors-1x", "sensors at the data sheet", "sensors", 1.0, "runlab", 10),
    ("sensors-3x", "sensors at 3x the data sheet", "sensors", 3.0, "runlab", 9),
    ("push-40", "pushes of 40 N s", "push", 40.0, "runlab", 10),
    ("push-60", "pushes of 60 N s", "push", 60.0, "runlab", 9),
    ("steps-10cm", "unseen steps of +-10 cm", "ground-step", 0.1, "runlab", 9),
    ("model-20", "+-20% model error", "model-error", 0.2, "runlab", 9),
    ("hardware", "the hardware scenario, 100 strides", "hardware", 0.05, "runlab", 9),
    ("hardware-mujoco", "the hardware scenario in MuJoCo", "hardware", 0.05, "mujoco", 9),
)  # fmt: skip
#: The figure's short names of the cases.
TICKS = {"sensors-1x": "sensors\n1x", "sensors-3x": "sensors\n3x", "push-40": "push\n40 N s",
         "push-60": "push\n60 N s", "steps-10cm": "steps\n+-10 cm", "model-20": "model\n+-20%",
         "hardware": "hardware\nrunlab plant", "hardware-mujoco": "hardware\nMuJoCo"}
CONTROLLERS = ("momentum", "tslip-vppc")
NAMES = {"momentum": "momentum", "tslip-vppc": "TSLIP-VPPC"}


def _seeds(fast: bool) -> int:
    return 2 if fast else 10


def _label(key: str, controller: str, clearance: float) -> str:
    return f"{key}|{controller}|{clearance:g}"


def _robust_config(case: tuple, controller: str, clearance: float, fast: bool):
    from runlab.experiments.secer_cinar.robustness import HARDWARE, RobustnessConfig

    _, _, disturbance, magnitude, plant, _ = case
    base = HARDWARE if disturbance == "hardware" else RobustnessConfig()
    steps = base.steps if not fast else (8 if disturbance == "hardware" else 12)
    # The hardware scenario's settled swing goes with its clearance (the judged one); the
    # 0.08 m column is the default swing, unsettled.
    settle = base.settle_height if clearance == JUDGED else None
    return RobustnessConfig(disturbance=disturbance, magnitude=magnitude, seeds=_seeds(fast),
                            steps=steps, controller=controller, plant=plant, gait=base.gait,
                            sensors=base.sensors, clearance=clearance,
                            settle_height=settle)  # fmt: skip


def _speeds(fast: bool) -> tuple[tuple[float, ...], tuple[float, ...]]:
    return ((2.0,), (4.0,)) if fast else (SPEEDS_600, SPEEDS_1210)


def _transient_config(controller: str, fast: bool):
    from runlab.biped.actuators import ActuatorParams
    from runlab.biped.options import SimOptions
    from runlab.experiments.secer_cinar.biped_run import BipedRunConfig

    return BipedRunConfig(schedule="transient", steps=4 if fast else 50, strategy=controller,
                          gait="atrias", sim=SimOptions(actuators=ActuatorParams.capped(1210.0)))


def _parts(fast: bool) -> list[Part]:
    from runlab.experiments.secer_cinar.envelope import EnvelopeConfig

    steps = 4 if fast else 50
    s600, s1210 = _speeds(fast)
    parts = [Part(f"envelope|{cap:g}|{v:g}", "envelope",
                  EnvelopeConfig(speeds=(v,), torque_limit=cap, verify_steps=steps))
             for cap, speeds in ((600.0, s600), (1210.0, s1210)) for v in speeds]  # fmt: skip
    parts += [Part(f"fig5|{c}", "biped-run", _transient_config(c, fast)) for c in CONTROLLERS]
    parts += [Part(_label(case[0], c, h), "robustness", _robust_config(case, c, h, fast))
              for case in CASES for c in CONTROLLERS for h in CLEARANCES]  # fmt: skip
    return parts


def _envelope_runs(s: dict[str, dict], cap: float, speeds, controller: str) -> list[dict]:
    return [r for v in speeds for r in s[f"envelope|{cap:g}|{v:g}"]["runs"]
            if r["controller"] == controller]  # fmt: skip


def _cell(x: dict) -> str:
    ok = [r["max_pitch_deg"] for r in x["runs"] if not r["fell"]]
    return f"{x['survived']}/{x['seeds']}" + (f", {max(ok):.0f} deg" if ok else "")


def _hardware_judge(s: dict[str, dict], fast: bool) -> Verdict:
    s600, s1210 = _speeds(fast)
    rows, claims, numbers = [], [], {}
    for cap, speeds in ((600.0, s600), (1210.0, s1210)):
        row = [f"within {cap:g} N m, {speeds[0]:g}-{speeds[-1]:g} m/s, 50 strides"]
        for c in CONTROLLERS:
            runs = _envelope_runs(s, cap, speeds, c)
            done = sum(not r["fell"] for r in runs)
            peak = max(r["peak_torque_Nm"] for r in runs)
            row += [f"{done}/{len(runs)} speeds, peak {peak:.0f} N m", ""]
            if c == "momentum":
                claims.append(target(f"envelope-{cap:g}", f"the momentum controller runs every "
                                     f"speed {speeds[0]:g}-{speeds[-1]:g} m/s on the designed "
                                     f"gait within {cap:g} N m",
                                     done == len(runs), f"{done} of {len(runs)} speeds, "
                                     f"peak {peak:.0f} N m"))  # fmt: skip
                numbers[f"envelope_{cap:g}"] = Number(f"within {cap:g} N m: speeds run",
                                                      f"{done}/{len(runs)}", "all")
        rows.append([*row, "all speeds"])
    row = ["Fig. 5 transient within 1210 N m"]
    for c in CONTROLLERS:
        x = s[f"fig5|{c}"]
        row += [f"{x['steps_completed']} strides" + (f" ({x['failure_reason']})"
                                                     if x["fell"] else ""), ""]  # fmt: skip
        if c == "momentum":
            claims.append(target("fig5-1210", "the momentum controller runs Fig. 5's transient "
                                 "on the designed gaits within 1210 N m", not x["fell"],
                                 f"{x['steps_completed']} strides"))  # fmt: skip
    rows.append([*row, "all strides"])
    for key, label, *_, need in CASES:
        row = [label]
        for c in CONTROLLERS:
            for h in CLEARANCES:
                row.append(_cell(s[_label(key, c, h)]))
        x = s[_label(key, "momentum", JUDGED)]
        seeds = x["seeds"]
        want = need * seeds / 10
        row.append(f">= {need}/10")
        rows.append(row)
        claims.append(target(key, f"the momentum controller (clearance {JUDGED:g} m) survives "
                             f"{label} in at least {need} of 10 seeds", x["survived"] >= want,
                             f"{x['survived']} of {seeds} seeds"))  # fmt: skip
        numbers[key] = Number(f"{label}: momentum survives", f"{x['survived']}/{seeds}",
                              f">= {need}/10")
    from runlab.experiments.secer_cinar.robustness import HARDWARE

    cols = ["case"] + [f"{NAMES[c]}, {h:g} m" for c in CONTROLLERS for h in CLEARANCES]
    table = {"title": "Survivors (seeds) and the largest |pitch| of the survivors, 2 m/s; "
                      "columns: controller, swing clearance (the envelope and Fig. 5 rows: "
                      f"the default clearance; the hardware rows at {JUDGED:g} m: the swing "
                      f"foot settled {100 * HARDWARE.settle_height:g} cm up)",
             "columns": [*cols, "target (momentum)"], "rows": rows}  # fmt: skip
    met = sum(c.status == "holds" for c in claims)
    head = f"{met} of {len(claims)} targets met (momentum, clearance {JUDGED:g} m)"
    return Verdict(tuple(claims), numbers, table, head)


def _draw(s: dict[str, dict], fast: bool):
    import matplotlib.pyplot as plt

    from runlab.viz.biped_plots import CONTROLLER_STYLE

    fig, ax = plt.subplots(figsize=(10, 4), layout="constrained")
    width = 0.2
    for j, (c, h) in enumerate((c, h) for c in CONTROLLERS for h in CLEARANCES):
        color, _, name = CONTROLLER_STYLE[c]
        xs = [i + (j - 1.5) * width for i in range(len(CASES))]
        ys = [s[_label(key, c, h)]["survived"] for key, *_ in CASES]
        ax.bar(xs, ys, width, color=color, alpha=1.0 if h == JUDGED else 0.45,
               label=f"{name}, clearance {h:g} m")  # fmt: skip
    seeds = _seeds(fast)
    for i, case in enumerate(CASES):
        ax.plot([i - 0.45, i + 0.45], [case[-1] * seeds / 10] * 2, color="k", lw=1.2,
                ls="--", label="target" if i == 0 else None)  # fmt: skip
    ax.set_xticks(range(len(CASES)), [TICKS[c[0]] for c in CASES], fontsize=8)
    ax.set_ylim(0, seeds * 1.45)
    ax.set_ylabel(f"survived (of {seeds} seeds)")
    ax.legend(fontsize=7, ncol=3, loc="upper center")
    ax.set_title("A biped that could be built: survivors per case (2 m/s; hardware: 100 "
                 "strides)", fontsize=10)
    return {"survival": fig, "envelope": _envelope_figure(s, fast)}


def _envelope_figure(s: dict[str, dict], fast: bool):
    import matplotlib.pyplot as plt

    from runlab.viz.biped_plots import CONTROLLER_STYLE

    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    s600, s1210 = _speeds(fast)
    for cap, speeds, ls in ((600.0, s600, "-"), (1210.0, s1210, ":")):
        plan = [s[f"envelope|{cap:g}|{v:g}"]["peak_torque_Nm"] for v in speeds]
        nan = float("nan")
        ax.plot(speeds, [nan if p["paper"][0] is None else p["paper"][0] for p in plan],
                "o" + ls, color="0.35",
                label=f"paper's gait, planned ({cap:g} N m study)")  # fmt: skip
        ax.plot(speeds, [nan if p["atrias"][0] is None else p["atrias"][0] for p in plan],
                "s" + ls, color="tab:green",
                label=f"designed within {cap:g} N m, planned")  # fmt: skip
        for c in CONTROLLERS:
            color, _, name = CONTROLLER_STYLE[c]
            runs = _envelope_runs(s, cap, speeds, c)
            ax.scatter(speeds, [r["peak_torque_Nm"] for r in runs], marker="D",
                       c=["white" if r["fell"] else color for r in runs], edgecolors=color,
                       zorder=3, label=f"{name}, run peak within {cap:g} N m (hollow: fell)")
        ax.axhline(cap, color="tab:red", lw=0.8, ls=ls)
    ax.set_xlabel("apex speed [m/s]")
    ax.set_ylabel("peak hip torque [N m]")
    ax.set_title("Peak joint torque: planned and run, 50 strides", fontsize=10)
    ax.legend(fontsize=6, loc="center")
    return fig


STUDIES = (
    ReportStudy(
        "s1-hardware", S1, "beyond the paper (Sec. VI, future work)",
        "Both controllers on gaits designed within ATRIAS's torques, on an IMU and encoders "
        "with a state estimator, through sensor noise, pushes, unseen steps, model errors "
        "and all of them at once (the hardware scenario), on runlab's plant and in MuJoCo.",
        "\u201cexperimental verification is also important to quantify robustness of our "
        "approach to unforeseen ground height disturbances and modeling and control "
        "errors\u201d",
        _parts, _hardware_judge, _draw, kind="runlab-target"),
)  # fmt: skip

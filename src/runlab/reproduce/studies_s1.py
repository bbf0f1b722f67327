"""The report's studies of Secer & Cinar (S1): the SLIP transient, Figs. 4 and 5, trunk
control on and off, and, beyond the paper, robustness and MuJoCo."""

from __future__ import annotations

import numpy as np

from runlab.reproduce.study import Number, Part, ReportStudy, Verdict, fmt

PAPER = "Secer & Cinar"
#: Steps and cells whose TSLIP-VPPC deviation is below this count as ties (hopping in
#: place: neither controller's trunk moves) [deg].
TIE_DEG = 1e-3


# ------------------------------------------------------------------ SLIP transient
def _slip_parts(fast: bool) -> list[Part]:
    from runlab.experiments.secer_cinar import slip_demo

    return [Part("run", "slip-demo", slip_demo.FULL, figure=True)]


def _slip_judge(s: dict[str, dict], fast: bool) -> Verdict:
    r = s["run"]
    done = r["steps_completed"] == r["steps_requested"]
    h, v = r["max_abs_height_error_m"], r["max_abs_speed_error_m_per_s"]
    ok = done and h < 1e-6 and v < 1e-6
    why = (f"every apex target of the 50-step schedule is met in one step, to {h:.1e} m and "
           f"{v:.1e} m/s" if ok else
           f"{r['steps_completed']} of {r['steps_requested']} steps, largest apex errors "
           f"{h:.1e} m and {v:.1e} m/s (a dead-beat law should reach each target in one step)")
    return Verdict("reproduced" if ok else "differs", why, {
        "steps": Number("steps completed", r["steps_completed"], r["steps_requested"]),
        "height_error": Number("largest apex height error", h, 0.0, "m"),
        "speed_error": Number("largest apex speed error", v, 0.0, "m/s"),
    }, headline=f"{r['steps_completed']}/{r['steps_requested']} apex targets, each in one "
                f"step (to {h:.0e} m, {v:.0e} m/s)")  # fmt: skip


# ------------------------------------------------------------------ Fig. 4
def _fig4_config(fast: bool):
    from runlab.experiments.secer_cinar import fig4_sweep

    if fast:
        return fig4_sweep.SweepConfig(link_masses=(0.25, 1.0, 2.5), steps=30, settle=15,
                                      controller="both")  # fmt: skip
    return fig4_sweep.COMPARE


def _cell_label(rc) -> str:
    return f"{rc.strategy}|{rc.robot.link_mass:g}kg|{rc.speed:g}m/s"


def _fig4_parts(fast: bool) -> list[Part]:
    return [Part(_cell_label(rc), "biped-run", rc) for rc in _fig4_config(fast).cells()]


def _fig4_result(s: dict[str, dict], fast: bool):
    from runlab.experiments.secer_cinar import fig4_sweep

    cfg = _fig4_config(fast)
    return fig4_sweep.assemble(cfg, [s[_cell_label(rc)] for rc in cfg.cells()])


def _fig4_draw(s: dict[str, dict], fast: bool):
    from runlab.experiments.secer_cinar import fig4_sweep

    return fig4_sweep.plot(_fig4_result(s, fast))


def _fig4_judge(s: dict[str, dict], fast: bool) -> Verdict:
    from runlab.experiments.secer_cinar.fig5_compare import _corr  # Pearson, None if flat

    cells = _fig4_result(s, fast).summary["cells"]
    by = {(c["controller"], c["link_mass_kg"], c["speed_m_per_s"]): c for c in cells}
    fell = [c for c in cells if c["fell"]]
    pairs = [(by[("momentum", m, v)], by[("tslip-vppc", m, v)])
             for (name, m, v) in by if name == "momentum" and v > 0]  # fmt: skip
    ok_pairs = [(a, b) for a, b in pairs if not a["fell"] and not b["fell"]]
    lower = sum(a["max_apex_pitch_deg"] < b["max_apex_pitch_deg"] for a, b in ok_pairs)
    ties = sum(b["max_apex_pitch_deg"] < TIE_DEG for _, b in ok_pairs)
    mom = [a["max_apex_pitch_deg"] for a, _ in ok_pairs]
    ts = [b for _, b in ok_pairs]
    rms_lower = sum(a["rms_pitch_deg"] < b["rms_pitch_deg"] for a, b in ok_pairs)
    c_speed = _corr([b["speed_m_per_s"] for b in ts], [b["max_apex_pitch_deg"] for b in ts])
    c_mass = _corr([b["link_mass_kg"] for b in ts], [b["max_apex_pitch_deg"] for b in ts])
    settle = _fig4_config(fast).settle
    numbers = {
        "cells": Number("moving cells (speed > 0) per controller", len(pairs)),
        "falls": Number("cells that fell (both controllers)", len(fell), 0),
        "momentum_lower": Number("moving cells with momentum's apex pitch below TSLIP-VPPC's",
                                 f"{lower} of {len(ok_pairs)}", "all"),
        "momentum_max": Number(f"momentum: largest apex |pitch| from stride {settle}",
                               max(mom, default=None), 0.0, "deg"),
        "tslip_max": Number(f"TSLIP-VPPC: largest apex |pitch| from stride {settle}",
                            max((b["max_apex_pitch_deg"] for b in ts), default=None), None,
                            "deg"),
        "rms_lower": Number("moving cells with momentum's RMS pitch (whole run) below "
                            "TSLIP-VPPC's", f"{rms_lower} of {len(ok_pairs)}"),
        "tslip_corr_speed": Number("TSLIP-VPPC: corr(apex pitch, speed)", c_speed, "> 0"),
        "tslip_corr_mass": Number("TSLIP-VPPC: corr(apex pitch, link mass)", c_mass, "> 0"),
    }  # fmt: skip
    ok = not fell and lower == len(ok_pairs) > 0 and (c_speed or 0) > 0 and (c_mass or 0) > 0
    why = (f"at the apexes in steady state the momentum controller's deviation is below "
           f"TSLIP-VPPC's in {lower} of {len(ok_pairs)} moving cells (at most "
           f"{fmt(max(mom, default=None))} deg: nearly zero, the strict hold's impact kick "
           f"is what is left), and TSLIP-VPPC's grows with leg mass and speed (correlations "
           f"{fmt(c_mass, 2)} and {fmt(c_speed, 2)}). Not in the RMS pitch over whole strides, "
           f"lower in only {rms_lower} of {len(ok_pairs)} cells: inside a stride the trunk "
           f"swings with the legs under both controllers")  # fmt: skip
    if not ok:
        why = (f"{len(fell)} cells fell; momentum below TSLIP-VPPC in {lower} of "
               f"{len(ok_pairs)} moving cells ({ties} ties); TSLIP-VPPC's correlation with "
               f"speed {fmt(c_speed, 2)}, with mass {fmt(c_mass, 2)}")  # fmt: skip
    rows = []
    for (name, m, v), c in sorted(by.items(), key=lambda kv: (kv[0][1], kv[0][2], kv[0][0])):
        if name != "momentum":
            continue
        t = by[("tslip-vppc", m, v)]
        rows.append([f"{m:g}", f"{v:g}", _dev(c), _dev(t)])
    table = {"title": f"Largest apex |pitch| from stride {settle} [deg]",
             "columns": ["m_l [kg]", "speed [m/s]", "momentum", "TSLIP-VPPC"], "rows": rows}
    head = (f"momentum below TSLIP-VPPC in {lower}/{len(ok_pairs)} moving cells (at most "
            f"{fmt(max(mom, default=None), 2)} against {fmt(numbers['tslip_max'].runlab, 3)} "
            f"deg)")  # fmt: skip
    return Verdict("reproduced" if ok else "differs", why, numbers, table, head)


def _dev(c: dict) -> str:
    return "fell" if c["fell"] else f"{c['max_apex_pitch_deg']:.3f}"


# ------------------------------------------------------------------ Fig. 5
def _fig5_parts(fast: bool) -> list[Part]:
    from runlab.experiments.secer_cinar import fig5_compare

    return [Part("both", "fig5-compare", fig5_compare.FULL, figure=True)]


def _fig5_judge(s: dict[str, dict], fast: bool) -> Verdict:
    c = s["both"]["claims"]
    m, t = c["momentum"], c["tslip-vppc"]
    numbers = {
        "momentum_max": Number("momentum: largest apex |pitch|", m["max_abs_pitch_deg"],
                               "below TSLIP-VPPC's", "deg"),
        "tslip_max": Number("TSLIP-VPPC: largest apex |pitch|", t["max_abs_pitch_deg"], None,
                            "deg"),
        "momentum_mean": Number("momentum: mean apex |pitch|", m["mean_abs_pitch_deg"],
                                "below TSLIP-VPPC's", "deg"),
        "tslip_mean": Number("TSLIP-VPPC: mean apex |pitch|", t["mean_abs_pitch_deg"], None,
                             "deg"),
        "tslip_corr_speed": Number("TSLIP-VPPC: corr(|pitch|, speed)",
                                   t["corr_abs_pitch_speed"], "> 0"),
        "momentum_corr_acc": Number("momentum: corr(|pitch|, |step-to-step speed change|)",
                                    m["corr_abs_pitch_step_acceleration"], "> 0"),
        "falls": Number("falls", int(m["fell"]) + int(t["fell"]), 0),
    }  # fmt: skip
    better = (m["max_abs_pitch_deg"] < t["max_abs_pitch_deg"]
              and m["mean_abs_pitch_deg"] < t["mean_abs_pitch_deg"])  # fmt: skip
    if better and not (m["fell"] or t["fell"]):
        return Verdict("reproduced", "the momentum controller's apex pitch is below "
                       "TSLIP-VPPC's over the whole transient", numbers,
                       headline=f"momentum {m['max_abs_pitch_deg']:.2f} deg against "
                                f"{t['max_abs_pitch_deg']:.2f} (largest apex pitch)")  # fmt: skip
    why = (f"not with runlab's default gains: TSLIP-VPPC's largest apex pitch is "
           f"{t['max_abs_pitch_deg']:.2f} deg against {m['max_abs_pitch_deg']:.2f} (mean "
           f"{t['mean_abs_pitch_deg']:.3f} against {m['mean_abs_pitch_deg']:.3f}). runlab's "
           f"TSLIP-VPPC re-plans every stride from the measured pitch, a one-step correction, "
           f"while the PID's eigenvalues (0.4-0.5) let a disturbance decay over several "
           f"strides; the paper gives neither its gains nor whether its TSLIP-VPPC re-plans "
           f"from the measured pitch. The correlations it reports hold "
           f"({fmt(t['corr_abs_pitch_speed'], 2)} with speed for TSLIP-VPPC, "
           f"{fmt(m['corr_abs_pitch_step_acceleration'], 2)} with acceleration for "
           f"momentum)")  # fmt: skip
    return Verdict("differs", why, numbers,
                   headline=f"TSLIP-VPPC lower: {t['max_abs_pitch_deg']:.2f} against "
                            f"{m['max_abs_pitch_deg']:.2f} deg largest apex pitch")  # fmt: skip


# ------------------------------------------------------------------ trunk on/off
def _trunk_parts(fast: bool) -> list[Part]:
    from runlab.experiments.secer_cinar import trunk_on_off

    return [Part("on-off", "trunk-on-off", trunk_on_off.FULL, figure=True)]


def _trunk_judge(s: dict[str, dict], fast: bool) -> Verdict:
    on, off = s["on-off"]["trunk_control_on"], s["on-off"]["trunk_control_off"]
    steps = s["on-off"]["steps"]
    on_pitch = float(np.max(np.abs(on["apex_pitch_deg"]))) if on["apex_pitch_deg"] else None
    numbers = {
        "on_strides": Number("with trunk control: strides", on["steps_completed"], steps),
        "on_pitch": Number("with trunk control: largest apex |pitch|", on_pitch, None, "deg"),
        "off_30deg": Number("without: strides before |pitch| > 30 deg",
                            off["steps_before_pitch_30deg"], "fails (unstable trunk)"),
        "off_tracking": Number("without: COM tracking RMS", off["com_tracking_rms_m"], None,
                               "m"),
    }  # fmt: skip
    ok = (not on["fell"] and off["steps_before_pitch_30deg"] is not None
          and on_pitch is not None and on_pitch < 5.0)  # fmt: skip
    why = (f"without the foot-placement offset the COM still tracks the SLIP "
           f"({1e3 * off['com_tracking_rms_m']:.2f} mm RMS) but the trunk passes 30 deg after "
           f"{off['steps_before_pitch_30deg']} strides; with it all {steps} strides run "
           f"within {fmt(on_pitch)} deg" if ok else
           "trunk control did not make the difference the paper describes: see the numbers")
    head = (f"off: |pitch| > 30 deg after {off['steps_before_pitch_30deg']} strides; on: "
            f"{on['steps_completed']} strides within {fmt(on_pitch, 2)} deg")  # fmt: skip
    return Verdict("reproduced" if ok else "differs", why, numbers, headline=head)


# ------------------------------------------------------------------ robustness
def _robust_cases(fast: bool) -> list[tuple[str, float, int]]:
    if fast:
        return [("ground-step", 0.05, 3), ("model-error", 0.1, 3)]
    return [("ground-step", 0.01, 10), ("ground-step", 0.03, 10), ("ground-step", 0.05, 10),
            ("model-error", 0.1, 10), ("push", 10.0, 10), ("noise", 1e-4, 10),
            ("delay", 1, 1)]  # fmt: skip


def _robust_parts(fast: bool) -> list[Part]:
    from runlab.experiments.secer_cinar.robustness import CONTROLLERS, RobustnessConfig

    return [Part(f"{c}|{d}|{m:g}", "robustness",
                 RobustnessConfig(disturbance=d, magnitude=m, seeds=n, controller=c))
            for c in CONTROLLERS for d, m, n in _robust_cases(fast)]  # fmt: skip


def _robust_draw(s: dict[str, dict], fast: bool):
    from runlab.experiments.secer_cinar.robustness import survival_figure

    return survival_figure(list(s.values()))


def _robust_judge(s: dict[str, dict], fast: bool) -> Verdict:
    from runlab.experiments.secer_cinar.robustness import UNITS

    rows, numbers = [], {}
    for d, m, _ in _robust_cases(fast):
        row = [f"{d} {m:g}{UNITS[d]}"]
        for c in ("momentum", "tslip-vppc"):
            x = s[f"{c}|{d}|{m:g}"]
            ok = [r["max_pitch_deg"] for r in x["runs"] if not r["fell"]]
            row.append(f"{x['survived']}/{x['seeds']}" + (f", {max(ok):.1f} deg" if ok else ""))
        rows.append(row)
    step = s["momentum|ground-step|0.05"]
    numbers["step5"] = Number("momentum survives unforeseen +-5 cm ground steps (seeds)",
                              f"{step['survived']}/{step['seeds']}",
                              "not measured (future work, Sec. VI)")  # fmt: skip
    tstep = s["tslip-vppc|ground-step|0.05"]
    numbers["tstep5"] = Number("TSLIP-VPPC survives +-5 cm", f"{tstep['survived']}/"
                               f"{tstep['seeds']}", "not measured")  # fmt: skip
    ok = step["survived"] >= 0.9 * step["seeds"]
    why = (f"beyond the paper: both controllers run over ground steps they are not told of "
           f"(momentum {step['survived']}/{step['seeds']} at +-5 cm, runlab's target 9 of 10 "
           f"seeds), with the touchdown re-plan; the table has every disturbance")
    if not ok:
        why = (f"beyond the paper: momentum survives +-5 cm in only {step['survived']} of "
               f"{step['seeds']} seeds (runlab's target: 9 of 10)")  # fmt: skip
    table = {"title": "Survivors and the largest |pitch| of the survivors (50 strides, 2 m/s)",
             "columns": ["disturbance", "momentum", "TSLIP-VPPC"], "rows": rows}
    head = (f"+-5 cm unforeseen steps: momentum {step['survived']}/{step['seeds']}, "
            f"TSLIP-VPPC {tstep['survived']}/{tstep['seeds']} (not in the paper)")
    return Verdict("reproduced" if ok else "differs", why, numbers, table, head)


# ------------------------------------------------------------------ MuJoCo
def _mujoco_config(fast: bool):
    from runlab.experiments.secer_cinar import plant_compare

    if fast:
        return plant_compare.CompareConfig(speeds=(0.0, 2.0, 4.0), steps=20, transient=0)
    return plant_compare.FULL


def _mujoco_label(rc) -> str:
    return f"{rc.sim.plant}|{rc.strategy}|{rc.schedule}|{rc.speed:g}"


def _mujoco_parts(fast: bool) -> list[Part]:
    return [Part(_mujoco_label(rc), "biped-run", rc) for rc in _mujoco_config(fast).cells()]


def _mujoco_result(s: dict[str, dict], fast: bool):
    from runlab.experiments.secer_cinar import plant_compare

    cfg = _mujoco_config(fast)
    return plant_compare.assemble(cfg, [s[_mujoco_label(rc)] for rc in cfg.cells()])


def _mujoco_draw(s: dict[str, dict], fast: bool):
    from runlab.experiments.secer_cinar import plant_compare

    return plant_compare.plot(_mujoco_result(s, fast))


def _mujoco_judge(s: dict[str, dict], fast: bool) -> Verdict:
    from runlab.experiments.secer_cinar import plant_compare

    rows = _mujoco_result(s, fast).summary["rows"]
    table_rows, lower = [], 0
    keys = [(r["controller"], r["speed"]) for r in rows if r["plant"] == "runlab"]
    for c, v in keys:
        a, b = (next(r for r in rows if r["plant"] == p and (r["controller"], r["speed"]) == (c, v))
                for p in ("runlab", "mujoco"))  # fmt: skip
        table_rows.append([c, str(v), plant_compare.cell(a), plant_compare.cell(b)])
    fell = [r for r in rows if r["fell"]]
    muj = {(r["controller"], r["speed"]): r for r in rows if r["plant"] == "mujoco"}
    moving = [v for (c, v) in muj if c == "momentum" and v not in (0.0, "fig5")]
    for v in moving:
        a, b = muj[("momentum", v)], muj[("tslip-vppc", v)]
        if not (a["fell"] or b["fell"]) and a["max_apex_pitch_deg"] < b["max_apex_pitch_deg"]:
            lower += 1
    numbers = {
        "runs": Number("runs (2 plants x 2 controllers)", len(rows)),
        "falls": Number("runs that fell", len(fell), 0),
        "mujoco_lower": Number("MuJoCo, moving runs with momentum's apex pitch below "
                               "TSLIP-VPPC's", f"{lower} of {len(moving)}",
                               "all (the Fig. 4 claim)"),
        "mujoco_pitch": Number("MuJoCo: largest apex |pitch| of any run",
                               max((r["max_apex_pitch_deg"] for r in rows
                                    if r["plant"] == "mujoco" and not r["fell"]),
                                   default=None), None, "deg"),
    }  # fmt: skip
    ok = not fell
    why = (f"beyond the paper: the same controller objects run every case in MuJoCo (soft "
           f"contact, closed loops as equality constraints) without a fall; the Fig. 4 "
           f"ordering (momentum below TSLIP-VPPC at the apexes) holds in {lower} of "
           f"{len(moving)} moving MuJoCo runs" if ok else
           f"{len(fell)} of {len(rows)} runs fell: see the table")  # fmt: skip
    table = {"title": "strides, largest apex |pitch|, apex height / speed error, COM RMS",
             "columns": ["controller", "speed [m/s]", "runlab plant", "MuJoCo"],
             "rows": table_rows}
    head = (f"{len(rows) - len(fell)}/{len(rows)} runs without a fall on both engines; in "
            f"MuJoCo momentum lower in {lower}/{len(moving)} moving runs")  # fmt: skip
    return Verdict("reproduced" if ok else "differs", why, numbers, table, head)


STUDIES = (
    ReportStudy(
        "s1-slip-transient", PAPER, "Sec. II",
        "Planar SLIP model with damper and constant forcing (Fig. 1), on Fig. 5's schedule.",
        "\u201cmodifies the leg damping d and touchdown angle \u03b1td once-per-step "
        "according to a deadbeat policy\u201d",
        _slip_parts, _slip_judge),
    ReportStudy(
        "s1-fig4", PAPER, "Fig. 4",
        "\u201cPostural deviation of our approach (solid blue) and TSLIP-VPPC (dashed "
        "orange) for various speeds and masses.\u201d",
        "\u201cour approach improves the postural deviation substantially with zero "
        "steady-state error [...] whereas TSLIP-VPPC suffers from increase in both velocity "
        "and leg mass\u201d",
        _fig4_parts, _fig4_judge, _fig4_draw),
    ReportStudy(
        "s1-fig5", PAPER, "Fig. 5",
        "\u201cHeight (top), forward velocity (middle), and trunk orientation (bottom) "
        "responses at apex in each step for our approach (solid blue) and TSLIP-VPPC "
        "(dashed orange).\u201d",
        "\u201cthe proposed strategy clearly outperforms the TSLIP-VPPC by providing less "
        "postural deviation\u201d",
        _fig5_parts, _fig5_judge),
    ReportStudy(
        "s1-trunk-on-off", PAPER, "Sec. I, III-C",
        "The biped at 2 m/s with the momentum-based foot placement on, then off.",
        "\u201cNotwithstanding the accurate realization of SLIP trajectories on the robot, "
        "uncontrolled trunk dynamics are often unstable, thus leading to failure.\u201d",
        _trunk_parts, _trunk_judge),
    ReportStudy(
        "s1-robustness", PAPER, "beyond the paper (Sec. VI, future work)",
        "Both controllers under unforeseen ground steps, model errors, pushes, sensor noise "
        "and delay (10 seeds each in the full run, 3 in --fast).",
        "\u201cexperimental verification is also important to quantify robustness of our "
        "approach to unforeseen ground height disturbances and modeling and control "
        "errors\u201d",
        _robust_parts, _robust_judge, _robust_draw),
    ReportStudy(
        "s1-mujoco", PAPER, "beyond the paper (a second physics engine)",
        "The same controllers on runlab's plant and in MuJoCo, 0-4 m/s and the Fig. 5 "
        "transient.",
        "The paper's results come from one simulator; runlab runs its controllers on a "
        "second, independent one.",
        _mujoco_parts, _mujoco_judge, _mujoco_draw),
)  # fmt: skip

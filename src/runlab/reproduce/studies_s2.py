"""The report's studies of Englsberger et al. (S2, BID): Figs. 6 to 12, the 10 kN lateral
force and the largest downward force, with the readings of the test conditions."""

from __future__ import annotations

import itertools
import math

from runlab.reproduce.study import Number, Part, ReportStudy, Verdict, fmt

PAPER = "Englsberger et al."
#: How close to the paper's "about" numbers runlab must come to count as reproduced.
ABOUT = 0.15


def _near(value: float | None, paper: float, rel: float = ABOUT) -> bool:
    return value is not None and abs(value - paper) <= rel * abs(paper)


def _one(experiment: str, label: str = "run"):
    """Parts: one point of a registered experiment at its full setting, with its figure."""

    def parts(fast: bool) -> list[Part]:
        from runlab.experiments.registry import study

        return [Part(label, experiment, study(experiment).config(fast=False), figure=True)]

    return parts


# ------------------------------------------------------------------ Fig. 6
def _fig6_judge(s: dict[str, dict], fast: bool) -> Verdict:
    r = s["run"]
    rms = r["cmp_rms_deviation_mm"]
    opt, brute = r["free_parameter_optimum"], r["free_parameter_brute_force"]
    rel = abs(opt - brute) / max(abs(opt), 1e-12)
    numbers = {
        "rms_opt": Number("CMP RMS deviation at the optimal p~ (Eq. 27)",
                          r["cmp_rms_deviation_optimum_mm"], "best focus", "mm"),
        "rms_off": Number("... at the other p~ drawn", ", ".join(f"{v:.1f}" for v in rms),
                          "worse focus", "mm"),
        "brute": Number("closed form against a brute-force minimiser (relative)", rel, 0.0),
    }  # fmt: skip
    ok = rel < 1e-4 and all(r["cmp_rms_deviation_optimum_mm"] <= v + 1e-9 for v in rms)
    why = (f"the optimum of Eq. 27 focuses the lines of action to "
           f"{r['cmp_rms_deviation_optimum_mm']:.2f} mm RMS, the other values spread them, "
           f"and a blind brute-force search finds the same p~ ({rel:.0e} relative)" if ok else
           "the closed-form optimum is not the best focus: see the numbers")
    head = (f"optimum focuses to {r['cmp_rms_deviation_optimum_mm']:.2f} mm RMS; brute force "
            f"agrees to {rel:.0e}")
    return Verdict("reproduced" if ok else "differs", why, numbers, headline=head)


# ------------------------------------------------------------------ Fig. 7
def _fig7_judge(s: dict[str, dict], fast: bool) -> Verdict:
    r = s["run"]
    err = r["final_phase_td_speed_error_m_per_s"]
    numbers = {
        "fell": Number("fell", r["fell"], False),
        "stances": Number("stances", r["stances"]),
        "peak": Number("peak leg force", r["peak_leg_force_N"], None, "N"),
        "settle": Number("last phase: |xdot - xdot_joystick| at each touchdown",
                         ", ".join(f"{v:.3f}" for v in err), "-> periodic", "m/s"),
    }  # fmt: skip
    ok = (not r["fell"] and len(err) >= 3 and err[-1] < 0.01
          and all(b < a for a, b in itertools.pairwise(err[1:])))  # fmt: skip
    why = (f"forward at 2 m/s, backward, then in place; after the last change the touchdown "
           f"speed error falls at every stance, to {err[-1] * 1e3:.1f} mm/s: a periodic gait"
           if ok else "the gait did not settle on a period after the last joystick change")
    head = f"settles on a period: touchdown speed error {1e3 * err[-1]:.1f} mm/s" if err else ""
    return Verdict("reproduced" if ok else "differs", why, numbers, headline=head)


# ------------------------------------------------------------------ Fig. 8
def _fig8_parts(fast: bool) -> list[Part]:
    from runlab.experiments.englsberger import joystick

    const = joystick.Config(joystick=joystick.Waves(b=0.0, c=0.0, d=0.0))
    return [Part("run", "joystick", joystick.FULL, figure=True),
            Part("constant", "joystick", const)]


def _fig8_judge(s: dict[str, dict], fast: bool) -> Verdict:
    r, c = s["run"], s["constant"]
    numbers = {
        "rms": Number("touchdown CoM error to the joystick target, varying input (RMS)",
                      r["tracking_rms_m"], "\u201cvery accurate\u201d", "m"),
        "max": Number("... largest", r["tracking_max_m"], None, "m"),
        "const": Number("the same with a constant joystick input (RMS)", c["tracking_rms_m"],
                        "smaller (deviations come from changing inputs)", "m"),
        "fell": Number("fell", r["fell"] or c["fell"], False),
    }  # fmt: skip
    ok = not (r["fell"] or c["fell"]) and c["tracking_rms_m"] < 0.1 * r["tracking_rms_m"]
    why = (f"the CoM follows the varying joystick to {1e3 * r['tracking_rms_m']:.0f} mm RMS at "
           f"touchdown and a constant input to {1e3 * c['tracking_rms_m']:.1f} mm, so the "
           f"larger deviations come from the changing inputs, as the paper explains (its "
           f"interface assumes constant rates)" if ok else
           "the deviations do not come from the changing inputs alone: see the numbers")
    head = (f"{1e3 * r['tracking_rms_m']:.0f} mm RMS with varying input, "
            f"{1e3 * c['tracking_rms_m']:.1f} mm with a constant one")
    return Verdict("reproduced" if ok else "differs", why, numbers, headline=head)


# ------------------------------------------------------------------ Fig. 9
def _fig9_parts(fast: bool) -> list[Part]:
    from runlab.experiments.englsberger import push

    return [Part(axis, f"push-{axis}", push.Config(axis=axis), figure=True)
            for axis in ("x", "y", "z")]


def _fig9_judge(s: dict[str, dict], fast: bool) -> Verdict:
    numbers, worst, fell = {}, 0.0, False
    rows = []
    for axis in ("x", "y", "z"):
        r = s[axis]
        fell = fell or r["fell"]
        per = r["periodicity_error"]
        row = [axis]
        for w in ("before", "during", "after"):
            p = per[w]["position_m"]
            worst = max(worst, p if p is not None else math.inf)
            row.append("-" if p is None else f"{1e3 * p:.3f} mm / "
                       f"{1e3 * per[w]['velocity_m_per_s']:.2f} mm/s")  # fmt: skip
        rows.append(row)
    numbers["periodic"] = Number("largest stride-to-stride touchdown change, second half of "
                                 "each window", 1e3 * worst if math.isfinite(worst) else None,
                                 "\u201cvery quickly converges\u201d", "mm")  # fmt: skip
    numbers["fell"] = Number("fell", fell, False)
    ok = not fell and worst < 1e-3
    why = (f"under -50 N along x, y and z and without it, the touchdown states repeat from "
           f"stride to stride to {1e3 * worst:.3f} mm within half a window: the phase plots "
           f"converge to limit cycles" if ok else
           "the gait did not settle on a limit cycle within half a window")
    table = {"title": "Stride-to-stride touchdown change (position / velocity)",
             "columns": ["force along", "before", "during", "after"], "rows": rows}
    head = f"limit cycles within half a window (strides repeat to {1e3 * worst:.3f} mm)"
    return Verdict("reproduced" if ok else "differs", why, numbers, table, head)


# ------------------------------------------------------------------ Figs. 10, 11
def _fig10_judge(s: dict[str, dict], fast: bool) -> Verdict:
    rows = s["run"]["speeds"]
    ratio = [r["secant_stiffness_ratio"] for r in rows]
    numbers = {
        "ratio": Number("secant stiffness at max compression / at half of it, per speed "
                        + "/".join(f"{r['speed_m_per_s']:g}" for r in rows) + " m/s",
                        ", ".join(f"{v:.3f}" for v in ratio),
                        "~1 slow, falling with speed (degressive)"),
        "compression": Number("largest leg compression, slowest / fastest",
                              f"{rows[0]['max_compression_m']:.3f} / "
                              f"{rows[-1]['max_compression_m']:.3f}", None, "m"),
    }  # fmt: skip
    ok = ratio[0] > 0.8 and ratio[-1] < ratio[0] - 0.1
    why = (f"nearly linear when slow (ratio {ratio[0]:.2f}, 1 is a linear spring) and more and "
           f"more degressive when fast ({ratio[-1]:.2f} at {rows[-1]['speed_m_per_s']:g} m/s)"
           if ok else "the stiffness profiles do not turn degressive with speed")
    head = (f"secant stiffness ratio {ratio[0]:.2f} slow, {ratio[-1]:.2f} at "
            f"{rows[-1]['speed_m_per_s']:g} m/s (1: linear)")
    return Verdict("reproduced" if ok else "differs", why, numbers, headline=head)


def _fig11_judge(s: dict[str, dict], fast: bool) -> Verdict:
    rows = s["run"]["speeds"]
    fz = [r["peak_fz_N"] for r in rows]
    mag = [r["peak_force_N"] for r in rows]
    spread = (max(fz) - min(fz)) / max(fz)
    same = [r["speed_m_per_s"] for r, m in zip(rows, mag, strict=True)
            if abs(m - mag[0]) <= 0.01 * mag[0]]  # fmt: skip
    top = max(same)
    numbers = {
        "fz": Number("spread of the peak F_z over the speeds", spread, 0.0),
        "mag": Number("peak |F_leg| per speed", ", ".join(f"{m:.0f}" for m in mag), None, "N"),
        "unchanged": Number("fastest speed with peak |F_leg| within 1% of 0 m/s", top,
                            "about 10 (higher above)", "m/s"),
    }  # fmt: skip
    fz_ok = spread < 0.01
    if fz_ok and top < rows[-1]["speed_m_per_s"] and _near(top, 10.0, 0.35):
        return Verdict("reproduced", f"F_z is the same at every speed (spread {spread:.1%}) and "
                       f"the peak |F_leg| is unchanged up to {top:g} m/s", numbers)  # fmt: skip
    why = (f"F_z is the same at every speed (spread {spread:.2%}: the planned F_z is "
           f"identical, the applied one differs by the projection of Eq. 29), but the peak "
           f"|F_leg| stays within 1% up to {top:g} m/s, the fastest speed run, where the "
           f"paper's grows above about 10 m/s. In runlab the peak |F_leg| is the peak F_z at "
           f"every speed: the horizontal force is small where F_z peaks")  # fmt: skip
    return Verdict("differs", why, numbers,
                   headline=f"F_z equal ({spread:.1%}); peak |F_leg| unchanged up to {top:g} "
                            f"m/s (paper: about 10)")  # fmt: skip


# ------------------------------------------------------------------ Fig. 12
def _fig12_judge(s: dict[str, dict], fast: bool) -> Verdict:
    r = s["run"]
    a, b = r["cmp_range_initial_mm"], r["cmp_range_steady_mm"]
    numbers = {
        "initial": Number("CMP deviation range, first stance", a, 22.0, "mm"),
        "steady": Number("... in steady running at 2 m/s", b, 6.0, "mm"),
    }
    ok = _near(a, 22.0) and _near(b, 6.0) and not r["fell"]
    why = (f"without the projection of Eq. 29 the force intersection point stays within "
           f"{a:.1f} mm at first and {b:.1f} mm in steady running, against about 22 and 6 mm"
           if ok else f"{a:.1f} and {b:.1f} mm against about 22 and 6 mm")
    return Verdict("reproduced" if ok else "differs", why, numbers,
                   headline=f"{a:.1f} / {b:.1f} mm against about 22 / 6 mm")


# ------------------------------------------------------------------ readings
def _readings_parts(experiment: str, module: str):
    def parts(fast: bool) -> list[Part]:
        import importlib

        readings = importlib.import_module(module).READINGS
        return [Part(label, experiment, cfg, figure=(label == "default"))
                for label, _, cfg in readings]  # fmt: skip

    return parts


def _readings(module: str):
    import importlib

    return importlib.import_module(module).READINGS


_LATERAL = "runlab.experiments.englsberger.lateral"
_DOWN = "runlab.experiments.englsberger.max_down_force"


def _lateral_judge(s: dict[str, dict], fast: bool) -> Verdict:
    rows, best = [], None
    for label, what, _ in _readings(_LATERAL):
        r = s[label]
        rows.append([label, what, "fell" if r["fell"] else "survived",
                     f"{r['leg_length_m']:.1f}"])
        if not r["fell"] and (best is None or abs(r["leg_length_m"] - 78.0)
                              < abs(best[1] - 78.0)):  # fmt: skip
            best = (label, r["leg_length_m"])
    d = s["default"]
    numbers = {
        "survived": Number("running goes on under 10 kN along y", not d["fell"], True),
        "leg": Number("largest stance leg length (default reading)", d["leg_length_m"], 78.0,
                      "m"),
        "closest": Number(f"closest reading ({best[0]})" if best else "closest reading",
                          best[1] if best else None, 78.0, "m"),
    }  # fmt: skip
    table = {"title": "Readings of the test (leg length up to [m]; paper: 78 m)",
             "columns": ["reading", "conditions", "outcome", "leg length [m]"], "rows": rows}
    if not d["fell"] and _near(d["leg_length_m"], 78.0, 0.1):
        return Verdict("reproduced", "running goes on; the leg reaches about the paper's "
                       "length", numbers, table)  # fmt: skip
    why = (f"running goes on under 200 body weights, as in the paper, but the stance leg "
           f"reaches {d['leg_length_m']:.1f} m, not 78 m. The paper does not say how long the "
           f"force acted or which leg it measured; across the readings the length runs from "
           f"{min(r['leg_length_m'] for r in s.values()):.1f} to "
           f"{max(r['leg_length_m'] for r in s.values()):.1f} m, the closest being "
           f"{best[0]} ({best[1]:.1f} m). The swing leg's length depends on runlab's own "
           f"swing path, so none of them is the paper's measurement for certain"
           if best else "the robot fell under every reading")  # fmt: skip
    head = (f"survives; stance leg {d['leg_length_m']:.1f} m against 78 m (readings "
            f"{min(r['leg_length_m'] for r in s.values()):.1f}-"
            f"{max(r['leg_length_m'] for r in s.values()):.1f} m)")
    return Verdict("differs", why, numbers, table, head)


def _down_judge(s: dict[str, dict], fast: bool) -> Verdict:
    rows, best = [], None
    for label, what, _ in _readings(_DOWN):
        r = s[label]
        f = r["max_down_force_N"]
        rows.append([label, what, f"{f:.0f}", f"{r['max_down_force_body_weights']:.2f}"])
        if best is None or abs(f - 750.0) < abs(best[1] - 750.0):
            best = (label, f)
    d = s["default"]
    numbers = {
        "force": Number("largest continuous downward force (default reading)",
                        d["max_down_force_N"], 750.0, "N"),
        "weights": Number("... in body weights", d["max_down_force_body_weights"], 1.5),
        "closest": Number(f"closest reading ({best[0]})", best[1], 750.0, "N"),
    }  # fmt: skip
    table = {"title": "Readings of the test (largest force survived; paper: about 750 N)",
             "columns": ["reading", "conditions", "force [N]", "body weights"], "rows": rows}
    if _near(d["max_down_force_N"], 750.0, 0.05):
        return Verdict("reproduced", "the default reading gives the paper's force", numbers,
                       table)  # fmt: skip
    near = [row[0] for row in rows if _near(float(row[2]), 750.0, 0.02)]
    why = (f"hopping in place runlab bears {d['max_down_force_N']:.0f} N "
           f"({d['max_down_force_body_weights']:.2f} body weights), not about 750 N (1.5). "
           f"The paper gives no test conditions; the readings within 2% of 750 N are "
           f"{', '.join(near) if near else 'none'}, so the paper's number fits a test run "
           f"at speed or with a collision test above the floor, which it does not "
           f"state")  # fmt: skip
    head = (f"{d['max_down_force_N']:.0f} N against about 750 N; about 750 N under: "
            f"{', '.join(near) if near else 'no reading'}")
    return Verdict("differs", why, numbers, table, head)


STUDIES = (
    ReportStudy(
        "s2-fig6", PAPER, "Fig. 6",
        "\u201cEffect of p~\u03c7 on force ray focusing (lines of action).\u201d",
        "\u201cThe polynomial parameters were chosen to result in the best achievable focus "
        "of the leg forces with the ground.\u201d",
        _one("fig6-free-parameter"), _fig6_judge),
    ReportStudy(
        "s2-fig7", PAPER, "Fig. 7",
        "\u201cForce profiles during running simulations.\u201d",
        "\u201cthe robot first accelerates forward, then backward and then switches to a "
        "periodic gait\u201d",
        _one("accelerate"), _fig7_judge),
    ReportStudy(
        "s2-fig8", PAPER, "Fig. 8",
        "\u201cTracking performance when steered by joystick input.\u201d",
        "\u201cvery accurate tracking performance. The higher deviations during some phases "
        "are caused by continuously changing joystick inputs\u201d",
        _fig8_parts, _fig8_judge),
    ReportStudy(
        "s2-fig9", PAPER, "Fig. 9",
        "\u201cRobustness examination for different constant external forces.\u201d "
        "(-50 N along x, y, z: 4 s off, 4 s on, 4 s off)",
        "\u201cfor perturbed and unperturbed phases, the system very quickly converges to "
        "corresponding limit cycles\u201d",
        _fig9_parts, _fig9_judge),
    ReportStudy(
        "s2-fig10", PAPER, "Fig. 10",
        "\u201cForce over leg compression (lTD - l) for increasing running speed "
        "(0-15m/s).\u201d",
        "\u201cwe find rather linear stiffness profiles for slow running and more and more "
        "degressive non-linear profiles for faster running\u201d",
        _one("speeds"), _fig10_judge),
    ReportStudy(
        "s2-fig11", PAPER, "Fig. 11",
        "\u201cComparison of force absolutes for different speeds.\u201d",
        "\u201cthe vertical force Fz is equal for all horizontal running speeds [...] up to a "
        "certain running speed (in the shown example about 10m/s), the maximum in the force "
        "magnitude |Fleg| is unchanged\u201d",
        _one("speeds"), _fig11_judge),
    ReportStudy(
        "s2-fig12", PAPER, "Fig. 12",
        "\u201cdeviation of force intersection point \u03c7int(ts) from mean intersection "
        "point [...] in case that [...] the force projection (29) is not activated\u201d",
        "\u201cThe initial range of deviation is about 22mm, while for stationary running it "
        "is about 6mm.\u201d",
        _one("cmp-deviation"), _fig12_judge),
    ReportStudy(
        "s2-lateral-10kN", PAPER, "Sec. IV",
        "A continuous lateral force of 10 kN (200 times the weight).",
        "\u201cwe increased the continuous unknown lateral perturbation force to 10.000N [...] "
        "while still running successfully. The resulting leg length of up to 78m is "
        "unrealistic\u201d",
        _readings_parts("lateral-10kN", _LATERAL), _lateral_judge),
    ReportStudy(
        "s2-max-down-force", PAPER, "Sec. IV",
        "The largest continuous downward force under which the robot keeps running.",
        "\u201cThe maximum continuous vertical (downward) force the robot could bear was about "
        "750N (i.e. 1.5 times robot's weight).\u201d",
        _readings_parts("max-down-force", _DOWN), _down_judge),
)  # fmt: skip

__all__ = ["STUDIES", "fmt"]

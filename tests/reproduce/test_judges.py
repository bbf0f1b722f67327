"""Every judge of the report, on made-up summaries: a case where it must pass and one where it
must fail (and, where a paper leaves a choice open, one where it is inconclusive).

The summaries carry only the keys each judge reads, with numbers chosen by hand, so a judge
that passes whatever it is given, or prints a sentence its numbers do not support, fails here.
"""

from __future__ import annotations

import copy
import itertools

import pytest

from runlab.reproduce import studies_beyond, studies_s1, studies_s2
from runlab.reproduce.study import (
    Claim,
    Reading,
    Verdict,
    paper_claim,
    study_status,
    target,
)


# ------------------------------------------------------------------ the rule
def test_a_claim_over_readings_is_reproduced_differs_or_inconclusive():
    yes, no = Reading("a", True, "1"), Reading("b", False, "2")
    assert paper_claim("k", "t", [yes, yes]).status == "reproduced"
    assert paper_claim("k", "t", [no, no]).status == "differs"
    c = paper_claim("k", "t", [yes, no])
    assert c.status == "inconclusive" and c.why == "holds under 1 of the 2 readings"
    assert paper_claim("k", "t", True, "x").status == "reproduced"
    assert paper_claim("k", "t", False, "x").status == "differs"
    with pytest.raises(ValueError):
        paper_claim("k", "t", [])


def test_the_study_status_follows_the_stated_rule():
    rep = paper_claim("a", "t", True, "")
    dif = paper_claim("b", "t", False, "")
    inc = paper_claim("c", "t", [Reading("x", True, ""), Reading("y", False, "")])
    assert study_status([rep, rep]) == "reproduced"
    assert study_status([rep, inc]) == "inconclusive"
    assert study_status([inc, dif, rep]) == "differs"
    ok, short = target("t", "t", True, ""), target("u", "u", False, "")
    assert study_status([ok, ok]) == "holds"
    assert study_status([ok, short]) == "falls-short"
    with pytest.raises(ValueError, match="either all"):
        study_status([rep, ok])
    with pytest.raises(ValueError):
        Verdict(())
    assert Verdict(missing="its runs failed").status == "missing"
    with pytest.raises(ValueError):
        Claim("k", "t", "reproduced-ish", "")


# ------------------------------------------------------------------ S1
def _slip(h: float) -> dict:
    return {"run": {"steps_completed": 50, "steps_requested": 50,
                    "max_abs_height_error_m": h, "max_abs_speed_error_m_per_s": 1e-11}}


def test_slip_judge():
    assert studies_s1._slip_judge(_slip(1e-12), False).status == "reproduced"
    assert studies_s1._slip_judge(_slip(1e-3), False).status == "differs"
    s = _slip(1e-12)
    s["run"]["steps_completed"] = 49
    assert studies_s1._slip_judge(s, False).status == "differs"


def _run(pitch: list[float], rms: float, speed=None, fell: bool = False) -> dict:
    return {"apex_pitch_deg": list(pitch), "rms_pitch_deg": rms, "fell": fell,
            "apex_speed": list(speed if speed is not None else [0.0] * len(pitch))}


def _fig4(mom, ts) -> dict:
    """Fig. 4 cells for every reading: ``mom(reading, m, v)`` and ``ts(reading, m, v)`` give
    ``(apex pitch, rms)``."""
    cfg = studies_s1._fig4_config(True)
    out = {}
    for label, rc in studies_s1._fig4_cells(True):
        name = label.split("|")[0] + ("|" + label.split("|")[1] if "vpp" in label else "")
        f = mom if rc.strategy == "momentum" else ts
        apex, rms = f(name, rc.robot.link_mass, rc.speed)
        out[label] = _run([apex] * cfg.steps, rms)
    return out


def _growing(name, m, v):
    return 0.1 * (1 + v) * (1 + m), 0.2 * (1 + v) * (1 + m)


def test_fig4_judge_passes_on_the_papers_shape():
    s = _fig4(lambda n, m, v: (0.01, 0.05), _growing)
    v = studies_s1._fig4_judge(s, True)
    assert v.status == "reproduced", v.why
    assert {c.key for c in v.claims} == {"zero-steady-state", "below-at-apex", "below-in-rms",
                                         "tslip-grows-with-speed", "tslip-grows-with-mass"}


def test_fig4_judge_fails_each_claim_on_its_own():
    base = (lambda n, m, v: (0.01, 0.05), _growing)
    # momentum's steady error above the stated threshold: only that claim differs
    v = studies_s1._fig4_judge(_fig4(lambda n, m, v: (0.5, 0.05), base[1]), True)
    st = {c.key: c.status for c in v.claims}
    assert st["zero-steady-state"] == "differs" and st["below-in-rms"] == "reproduced"
    # TSLIP-VPPC shrinking with speed: the growth claim differs
    v = studies_s1._fig4_judge(_fig4(base[0], lambda n, m, v: (1.0 / (1 + v), 2.0 / (1 + v))), True)
    st = {c.key: c.status for c in v.claims}
    assert st["tslip-grows-with-speed"] == "differs" and v.status == "differs"
    # a fall anywhere fails the comparisons
    s = _fig4(*base)
    s[next(k for k in s if k.startswith("eig-runlab") and "2.5kg|4m/s" in k)]["fell"] = True
    st = {c.key: c.status for c in studies_s1._fig4_judge(s, True).claims}
    assert st["zero-steady-state"] == "inconclusive"  # the other eigenvalue reading holds


def test_fig4_judge_is_inconclusive_when_a_reading_decides():
    # momentum below TSLIP-VPPC only when TSLIP-VPPC plans at liftoff only
    def ts(name, m, v):
        apex, rms = _growing(name, m, v)
        return (apex, rms) if "liftoff" in name else (apex * 1e-3, rms * 1e-3)

    v = studies_s1._fig4_judge(_fig4(lambda n, m, v: (0.01, 0.05), ts), True)
    st = {c.key: c for c in v.claims}
    assert st["below-at-apex"].status == "inconclusive"
    holds = {r.label.split("TSLIP-VPPC: ")[1]: r.holds for r in st["below-at-apex"].readings}
    assert all(h == ("liftoff" in k) for k, h in holds.items()), holds


def _fig5(mom_pitch: float, ts_pitch: dict) -> dict:
    """Fig. 5 runs per reading; TSLIP-VPPC's pitch grows with speed, momentum's with
    acceleration."""
    speed = [0.0] * 10 + [0.4 * k for k in range(1, 11)] + [4.0] * 10 + [
        4.0 - 0.4 * k for k in range(1, 11)] + [0.0] * 11
    acc = [0.0] + [abs(b - a) for a, b in itertools.pairwise(speed)]
    out = {}
    for st in ("momentum", "tslip-vppc"):
        for rd in studies_s1._readings(st, True):
            if st == "momentum":
                pitch = [mom_pitch * (0.2 + a) for a in acc]
            else:
                pitch = [ts_pitch[rd.name] * (0.1 + v / 4.0) for v in speed]
            out[rd.name] = _run(pitch, max(pitch), speed)
    return out


def test_fig5_judge():
    lo = {"vpp-free|apex": 1.0, "vpp-free|liftoff": 1.0}
    v = studies_s1._fig5_judge(_fig5(0.1, lo), True)
    assert v.status == "reproduced", v.why
    v = studies_s1._fig5_judge(_fig5(5.0, lo), True)
    assert {c.key: c.status for c in v.claims}["less-deviation"] == "differs"
    mixed = {"vpp-free|apex": 0.01, "vpp-free|liftoff": 1.0}
    v = studies_s1._fig5_judge(_fig5(0.1, mixed), True)
    assert v.status == "inconclusive"
    assert [r.holds for r in v.claims[0].readings] == [False, True, False, True]
    # no correlation with speed: TSLIP-VPPC's pitch flat
    s = _fig5(0.1, lo)
    for name in lo:
        s[name]["apex_pitch_deg"] = [1.0 + 0.01 * (k % 2) for k in range(51)]
    assert {c.key: c.status for c in studies_s1._fig5_judge(s, True).claims}[
        "tslip-corr-speed"] == "differs"


def _trunk(n30, track, on_pitch, fell=False) -> dict:
    return {"on-off": {"steps": 40,
                       "trunk_control_on": {"apex_pitch_deg": [on_pitch] * 41, "fell": fell,
                                            "steps_completed": 40},
                       "trunk_control_off": {"steps_before_pitch_30deg": n30,
                                             "com_tracking_rms_m": track}}}


def test_trunk_judge():
    assert studies_s1._trunk_judge(_trunk(38, 1e-4, 0.3), False).status == "reproduced"
    assert studies_s1._trunk_judge(_trunk(None, 1e-4, 0.3), False).status == "differs"
    assert studies_s1._trunk_judge(_trunk(38, 0.05, 0.3), False).status == "differs"
    assert studies_s1._trunk_judge(_trunk(38, 1e-4, 8.0), False).status == "differs"
    assert studies_s1._trunk_judge(_trunk(38, 1e-4, 0.3, fell=True), False).status == "differs"


def _robust(survived: int) -> dict:
    out = {}
    for c in ("momentum", "tslip-vppc"):
        for d, m, n in studies_s1._robust_cases(True):
            k = survived if d == "ground-step" else n
            out[f"{c}|{d}|{m:g}"] = {"survived": k, "seeds": n,
                                     "runs": [{"max_pitch_deg": 1.0, "fell": i >= k}
                                              for i in range(n)]}
    return out


def test_robustness_judge():
    assert studies_s1._robust_judge(_robust(3), True).status == "holds"
    v = studies_s1._robust_judge(_robust(2), True)
    assert v.status == "falls-short" and "2 of 3 seeds" in v.why


def _mujoco(fall: bool, mujoco_order: bool) -> dict:
    cfg = studies_s1._mujoco_config(True)
    out = {}
    for rc in cfg.cells():
        p = 0.1 if rc.strategy == "momentum" else 0.5
        if rc.sim.plant == "mujoco" and not mujoco_order:
            p = 0.6 - p
        s = _run([0.0] + [p] * 20, p)
        s.update(steps_completed=20, failure_reason=None, apex_pitch_max_deg_from_step_15=p,
                 apex_height_error_max_m=1e-3, apex_speed_error_max_m_per_s=1e-3,
                 com_tracking_rms_m=1e-4, max_penetration_m=0.0, max_constraint_drift_m=0.0,
                 peak_torque_Nm=[900.0], real_time_factor=1.0)
        out[studies_s1._mujoco_label(rc)] = s
    if fall:
        out[next(iter(out))]["fell"] = True
    return out


def test_mujoco_judge():
    assert studies_s1._mujoco_judge(_mujoco(False, True), True).status == "holds"
    v = studies_s1._mujoco_judge(_mujoco(False, False), True)
    assert {c.key: c.status for c in v.claims} == {"no-fall": "holds",
                                                   "ordering-in-mujoco": "falls-short"}
    v = studies_s1._mujoco_judge(_mujoco(True, True), True)
    assert {c.key: c.status for c in v.claims}["no-fall"] == "falls-short"


# ------------------------------------------------------------------ S2
def test_fig6_judge():
    good = {"run": {"cmp_rms_deviation_mm": [3.0, 2.0], "cmp_rms_deviation_optimum_mm": 0.5,
                    "free_parameter_optimum": 0.1, "free_parameter_brute_force": 0.1}}
    assert studies_s2._fig6_judge(good, False).status == "reproduced"
    bad = copy.deepcopy(good)
    bad["run"]["cmp_rms_deviation_optimum_mm"] = 2.5
    assert studies_s2._fig6_judge(bad, False).status == "differs"
    bad = copy.deepcopy(good)
    bad["run"]["free_parameter_brute_force"] = 0.2
    assert studies_s2._fig6_judge(bad, False).status == "differs"


def _fig7(err, fwd=2.2, bwd=-2.5, fell=False) -> dict:
    return {"run": {"final_phase_td_speed_error_m_per_s": err, "fell": fell, "stances": 20,
                    "peak_leg_force_N": 2000.0, "phase_peak_speeds_m_per_s": [fwd, bwd],
                    "forward_m_per_s": 2.0}}


def test_fig7_judge():
    assert studies_s2._fig7_judge(_fig7([0.8, 0.2, 0.03, 0.005]), False).status == "reproduced"
    assert studies_s2._fig7_judge(_fig7([0.8, 0.2, 0.3, 0.005]), False).status == "differs"
    assert studies_s2._fig7_judge(_fig7([0.8, 0.2, 0.03, 0.02]), False).status == "differs"
    assert studies_s2._fig7_judge(_fig7([0.8, 0.2, 0.03, 0.005], fwd=1.0),
                                  False).status == "differs"


def test_fig8_judge():
    def s(a, b):
        return {"run": {"tracking_rms_m": a, "tracking_max_m": 2 * a, "fell": False},
                "constant": {"tracking_rms_m": b, "fell": False}}

    assert studies_s2._fig8_judge(s(0.04, 0.001), False).status == "reproduced"
    assert studies_s2._fig8_judge(s(0.04, 0.02), False).status == "differs"


def _fig9(p: float | None) -> dict:
    w = {"position_m": p, "velocity_m_per_s": 1e-5}
    return {axis: {"fell": False, "periodicity_error": {"before": w, "during": w, "after": w}}
            for axis in "xyz"}


def test_fig9_judge():
    assert studies_s2._fig9_judge(_fig9(6e-6), False).status == "reproduced"
    assert studies_s2._fig9_judge(_fig9(0.01), False).status == "differs"
    assert studies_s2._fig9_judge(_fig9(None), False).status == "differs"


def _speeds(ratio, fz, mag) -> dict:
    v = [0.0, 3.0, 6.0, 9.0, 12.0, 15.0]
    return {"run": {"speeds": [{"speed_m_per_s": a, "secant_stiffness_ratio": r,
                                "peak_fz_N": f, "peak_force_N": m, "max_compression_m": 0.1}
                               for a, r, f, m in zip(v, ratio, fz, mag, strict=True)]}}


def test_fig10_judge():
    fz = [2000.0] * 6
    ok = _speeds([0.87, 0.89, 0.89, 0.83, 0.78, 0.72], fz, fz)
    assert studies_s2._fig10_judge(ok, False).status == "reproduced"
    flat = _speeds([0.95] * 6, fz, fz)
    assert {c.key: c.status for c in studies_s2._fig10_judge(flat, False).claims} == {
        "linear-when-slow": "reproduced", "more-degressive-when-fast": "differs"}
    soft = _speeds([0.6, 0.6, 0.6, 0.5, 0.4, 0.3], fz, fz)
    assert {c.key: c.status for c in studies_s2._fig10_judge(soft, False).claims}[
        "linear-when-slow"] == "differs"


def test_fig11_judge():
    fz = [2000.0] * 6
    paper = _speeds([0.9] * 6, fz, [2000.0, 2000.0, 2001.0, 2005.0, 2100.0, 2300.0])
    assert studies_s2._fig11_judge(paper, False).status == "reproduced"
    same = _speeds([0.9] * 6, fz, fz)
    v = studies_s2._fig11_judge(same, False)
    assert {c.key: c.status for c in v.claims} == {"fz-equal": "reproduced",
                                                   "magnitude-unchanged-to-10": "differs"}
    assert "up to 15 m/s" in v.claims[1].why
    spread = _speeds([0.9] * 6, [2000.0, 2100.0, 2200.0, 2300.0, 2400.0, 2500.0], fz)
    assert {c.key: c.status for c in studies_s2._fig11_judge(spread, False).claims}[
        "fz-equal"] == "differs"


def test_fig12_judge():
    run = {"fell": False, "cmp_range_initial_mm": 23.0, "cmp_range_steady_mm": 5.4}
    assert studies_s2._fig12_judge({"run": run}, False).status == "reproduced"
    run["cmp_range_steady_mm"] = 12.0
    assert studies_s2._fig12_judge({"run": run}, False).status == "differs"
    run.update(cmp_range_steady_mm=5.4, fell=True)
    assert studies_s2._fig12_judge({"run": run}, False).status == "differs"


def _lateral(legs: dict, fell=()) -> dict:
    from runlab.experiments.englsberger.lateral import READINGS

    return {label: {"leg_length_m": legs.get(label, 40.0), "fell": label in fell,
                    "failure_reason": "x" if label in fell else None}
            for label, _, _ in READINGS}  # fmt: skip


def test_lateral_judge():
    from runlab.experiments.englsberger.lateral import READINGS

    every = {label: 78.0 for label, _, _ in READINGS}
    assert studies_s2._lateral_judge(_lateral(every), False).status == "reproduced"
    v = studies_s2._lateral_judge(_lateral({"both-legs": 80.0}), False)
    assert v.status == "inconclusive"
    assert {c.key: c.status for c in v.claims}["survives"] == "reproduced"
    v = studies_s2._lateral_judge(_lateral({}, fell=[r[0] for r in READINGS]), False)
    assert v.status == "differs"


def _down(forces: dict) -> dict:
    from runlab.experiments.englsberger.max_down_force import READINGS

    return {label: {"max_down_force_N": forces.get(label, 1000.0),
                    "max_down_force_body_weights": forces.get(label, 1000.0) / 490.5}
            for label, _, _ in READINGS}  # fmt: skip


def test_down_force_judge():
    from runlab.experiments.englsberger.max_down_force import READINGS

    assert studies_s2._down_judge(_down({r[0]: 760.0 for r in READINGS}),
                                  False).status == "reproduced"
    v = studies_s2._down_judge(_down({"default": 904.0, "running-5.5": 752.0}), False)
    assert v.status == "inconclusive" and "running-5.5" in v.headline
    assert studies_s2._down_judge(_down({}), False).status == "differs"


# ------------------------------------------------------------------ hardware (issue 23)
def _hardware(survived: int, fell_speed: float | None = None, transient_fell: bool = False):
    from runlab.reproduce import studies_hardware as sh

    out = {}
    s600, s1210 = sh._speeds(True)
    for cap, speeds in ((600.0, s600), (1210.0, s1210)):
        for v in speeds:
            runs = [{"controller": c, "fell": v == fell_speed, "peak_torque_Nm": 0.9 * cap}
                    for c in sh.CONTROLLERS]  # fmt: skip
            out[f"envelope|{cap:g}|{v:g}"] = {"runs": runs,
                                              "peak_torque_Nm": {"paper": [1400.0],
                                                                 "atrias": [500.0]}}
    for c in sh.CONTROLLERS:
        out[f"fig5|{c}"] = {"steps_completed": 3 if transient_fell else 4,
                            "fell": transient_fell, "failure_reason": None}
    for key, *_ in sh.CASES:
        for c in sh.CONTROLLERS:
            for h in sh.CLEARANCES:
                runs = [{"fell": i >= survived, "max_pitch_deg": 5.0} for i in range(2)]
                out[sh._label(key, c, h)] = {"survived": survived, "seeds": 2, "runs": runs}
    return out


def test_hardware_judge():
    from runlab.reproduce import studies_hardware as sh

    v = sh._hardware_judge(_hardware(2), True)
    assert v.status == "holds" and len(v.claims) == 3 + len(sh.CASES)
    assert len(v.table["rows"]) == 3 + len(sh.CASES)
    short = sh._hardware_judge(_hardware(1), True)
    assert short.status == "falls-short" and "1 of 2 seeds" in short.why
    assert sum(c.status == "holds" for c in short.claims) == 3  # the envelope still holds
    torque = sh._hardware_judge(_hardware(2, fell_speed=2.0), True)
    assert torque.status == "falls-short" and "0 of 1 speeds" in torque.why
    assert sh._hardware_judge(_hardware(2, transient_fell=True), True).status == "falls-short"


# ------------------------------------------------------------------ every judge is tested
def test_every_study_judge_is_tested_here():
    import inspect
    import sys

    from runlab.reproduce import STUDIES

    here = inspect.getsource(sys.modules[__name__])
    for st in STUDIES:
        if st.judge.__module__ == studies_beyond.__name__:
            continue  # tests/reproduce/test_judges_beyond.py
        assert f"{st.judge.__name__}(" in here, st.name

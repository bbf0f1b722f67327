"""Both controllers on one schedule (Secer & Cinar, Fig. 5): the proposed momentum-based foot
placement against TSLIP-VPPC, on the same robot, embedding and contact shaping.

Each controller runs :mod:`runlab.experiments.secer_cinar.biped_run`; this module adds the
per-step pitch table, the paper's Fig. 5 claims as numbers, and the three-panel figure.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from runlab.experiments.result import Result
from runlab.experiments.secer_cinar import biped_run
from runlab.experiments.secer_cinar.biped_run import STRATEGIES, BipedRunConfig

FULL = BipedRunConfig(schedule="transient")
FAST = BipedRunConfig(schedule="transient", steps=4)


def _corr(a, b) -> float | None:
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.size < 3 or np.std(a) == 0 or np.std(b) == 0:
        return None
    return float(np.corrcoef(a, b)[0, 1])


def claims(summaries: dict) -> dict:
    """Fig. 5's claims as numbers: deviation per controller and its correlations.

    ``|pitch_k|`` (apex ``k``) against the apex speed ``v_k`` and against the step-to-step
    acceleration ``|v_k - v_{k-1}|``, over the steps both controllers completed.
    """
    out = {}
    for name, s in summaries.items():
        pitch = np.abs(s["apex_pitch_deg"][1:])
        speed = np.asarray(s["apex_speed"])
        acc = np.abs(np.diff(speed))
        out[name] = {
            "max_abs_pitch_deg": float(pitch.max()) if pitch.size else None,
            "mean_abs_pitch_deg": float(pitch.mean()) if pitch.size else None,
            "rms_pitch_deg": s["rms_pitch_deg"],
            "corr_abs_pitch_speed": _corr(pitch, speed[1:]),
            "corr_abs_pitch_step_acceleration": _corr(pitch, acc),
            "fell": s["fell"],
        }
    return out


def run(config: BipedRunConfig = FULL,
        progress: Callable[[int], None] | None = None) -> Result:  # fmt: skip
    """Run ``config`` once per controller (its ``strategy`` is overridden)."""
    summaries, runs = {}, {}
    done = [0]

    def tick(n: int) -> None:
        if progress is not None:
            progress(done[0] + n)

    for name in STRATEGIES:
        r = biped_run.run(dataclasses.replace(config, strategy=name), progress=tick)
        done[0] += config.steps
        runs[name], summaries[name] = r, r.summary
    n = min(len(s["apex_pitch_deg"]) for s in summaries.values())
    table = [{"step": k, **{f"{name}_pitch_deg": summaries[name]["apex_pitch_deg"][k]
                            for name in STRATEGIES}} for k in range(n)]  # fmt: skip
    summary = {
        "config": {"schedule": config.schedule, "steps": config.steps,
                   "link_mass_kg": config.robot.link_mass},
        "controllers": summaries, "pitch_table": table, "claims": claims(summaries),
    }  # fmt: skip
    return Result(config, runs, summary)


def plot(result: Result) -> dict:
    """``{"apex": the three apex panels with both controllers}`` (Fig. 5)."""
    from runlab.viz.biped_plots import plot_apex_comparison

    return {"apex": plot_apex_comparison(result.summary["controllers"])}

"""Issue 23's targets, each in full (slow): the report's ``s1-hardware`` cases for the
momentum controller at the judged swing clearance. A target not met is a strict ``xfail``
with the measured figure, so the test turns red the day it is met (update the mark then)."""

from __future__ import annotations

import pytest

from runlab.experiments.secer_cinar import robustness as rb
from runlab.reproduce import studies_hardware as sh

#: Targets not met on main, with the last full run's figure (10 seeds).
NOT_MET: dict[str, str] = {
    "hardware-mujoco": "7/10 (no_apex 3)",
}

pytestmark = pytest.mark.slow


def _cases() -> list:
    return [pytest.param(case, id=case[0], marks=[pytest.mark.xfail(
        strict=True, reason=f"not met: {NOT_MET[case[0]]}")] if case[0] in NOT_MET else [])
        for case in sh.CASES]  # fmt: skip


@pytest.mark.parametrize("case", _cases())
def test_the_momentum_controller_meets_the_target(case):
    need = case[-1]
    s = rb.run(sh._robust_config(case, "momentum", sh.JUDGED, fast=False)).summary
    assert s["survived"] >= need, [(r["seed"], r["failure_reason"]) for r in s["runs"]]


@pytest.mark.parametrize(("cap", "speeds"), [(600.0, sh.SPEEDS_600), (1210.0, sh.SPEEDS_1210)])
def test_the_designed_gaits_run_within_the_torque_cap(cap, speeds):
    from runlab.experiments.secer_cinar import envelope

    s = envelope.run(envelope.EnvelopeConfig(speeds=speeds, torque_limit=cap, verify_steps=50,
                                             controller="momentum")).summary  # fmt: skip
    assert all(not r["fell"] for r in s["runs"]), s["runs"]
    assert max(r["peak_torque_Nm"] for r in s["runs"]) <= cap + 1e-9


def test_fig5_transient_within_1210():
    from runlab.experiments.secer_cinar import biped_run

    s = biped_run.run(sh._transient_config("momentum", fast=False)).summary
    assert not s["fell"] and s["steps_completed"] == 50

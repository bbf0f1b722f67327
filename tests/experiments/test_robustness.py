"""The biped robustness study (model errors) and its CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from runlab import biped
from runlab.biped import BipedParams, PlanarBiped, SimOptions
from runlab.biped.run import default_controller
from runlab.cli import main
from runlab.errors import InvalidParameter
from runlab.experiments.secer_cinar import robustness as rb
from runlab.slip.params import ApexState

NOMINAL = BipedParams()


def test_model_error_scales_each_parameter_by_plus_or_minus_the_magnitude():
    for seed in range(6):
        m = rb.model_error(NOMINAL, 0.2, seed)
        for name in ("trunk_mass", "trunk_inertia", "link_mass"):
            ratio = getattr(m, name) / getattr(NOMINAL, name)
            assert ratio == pytest.approx(0.8) or ratio == pytest.approx(1.2)
        assert m.link_length == NOMINAL.link_length and m.gravity == NOMINAL.gravity
        assert m == rb.model_error(NOMINAL, 0.2, seed)  # seeded
    heavier = {rb.model_error(NOMINAL, 0.1, s).trunk_mass > NOMINAL.trunk_mass for s in range(10)}
    assert len(heavier) == 2  # both signs occur over 10 seeds
    with pytest.raises(InvalidParameter, match="magnitude"):
        rb.RobustnessConfig(magnitude=1.5)


def test_a_controller_with_its_own_model_runs_in_the_compiled_loop():
    """The compiled loop evaluates the controller's law on the controller's own model (a
    model error) and the plant on the plant's: the same run as the Python reference."""
    plant = PlanarBiped(NOMINAL)
    targets = [ApexState(0.8, 2.0)] * 3
    wrong = PlanarBiped(rb.model_error(NOMINAL, 0.1, 0))
    runs = [biped.run(plant, targets, controller=default_controller(wrong, targets),
                      options=SimOptions(engine=e)) for e in ("compiled", "python")]
    assert [r.sim.engine for r in runs] == ["compiled", "python"]
    assert np.array_equal(runs[0].sim.q, runs[1].sim.q)
    right = biped.run(plant, targets)
    assert not np.array_equal(runs[0].sim.q[:50], right.sim.q[:50])  # the error matters

def test_zero_model_error_is_the_nominal_run():
    cfg = rb.RobustnessConfig(magnitude=0.0, seeds=1, steps=3)
    row = rb.run(cfg).summary["runs"][0]
    nominal = biped.run(PlanarBiped(NOMINAL), [ApexState(0.8, 2.0)] * 3)
    assert row["steps_completed"] == 3 and not row["fell"]
    assert row["max_pitch_deg"] == pytest.approx(np.degrees(np.max(np.abs(nominal.sim.q[:, 2]))),
                                                 rel=1e-12)  # fmt: skip


def test_model_error_study_short_and_cli(tmp_path, capsys):
    rc = main(["biped", "robustness", "--disturbance", "model-error", "--magnitude", "0.1",
               "--seeds", "2", "--steps", "3", "--controller", "momentum", "--out",
               str(tmp_path), "--json"])  # fmt: skip
    assert rc == 0
    s = json.loads(capsys.readouterr().out)
    assert s["seeds"] == 2 and len(s["runs"]) == 2
    assert s["survived"] == sum(not x["fell"] for x in s["runs"])
    for x in s["runs"]:
        assert set(x) >= {"seed", "magnitude", "steps_completed", "fell", "max_pitch_deg"}
        assert x["magnitude"] == 0.1 and 0 <= x["steps_completed"] <= 3
    assert (tmp_path / "biped_robustness_seeds.png").stat().st_size > 10_000
    again = rb.run(rb.RobustnessConfig(magnitude=0.1, seeds=2, steps=3)).summary
    assert again["runs"] == s["runs"]  # deterministic


@pytest.mark.slow
@pytest.mark.parametrize("controller", rb.CONTROLLERS)
@pytest.mark.parametrize("magnitude", [0.1, 0.2])
def test_model_error_study_full(controller, magnitude):
    s = rb.run(rb.RobustnessConfig(magnitude=magnitude, controller=controller)).summary
    assert s["seeds"] == 10 and len(s["runs"]) == 10
    for x in s["runs"]:
        assert x["fell"] == (x["steps_completed"] < 50)


def test_ground_step_study_short(tmp_path, capsys):
    rc = main(["biped", "robustness", "--disturbance", "ground-step", "--magnitude", "0.02",
               "--seeds", "2", "--steps", "12", "--out", str(tmp_path), "--json"])  # fmt: skip
    assert rc == 0
    s = json.loads(capsys.readouterr().out)
    for x in s["runs"]:
        assert 5 <= x["step_stride"] <= 8 and abs(x["step_height_m"]) == 0.02
        k, h = rb.ground_step(12, 0.02, x["seed"])
        assert (x["step_stride"], x["step_height_m"]) == (k, h)
        # Nothing happens before the step: the run completes at least the strides before it.
        assert x["steps_completed"] >= x["step_stride"]


@pytest.mark.parametrize(("disturbance", "magnitude"), [("noise", 1e-3), ("delay", 1)])
def test_noise_and_delay_studies_short(disturbance, magnitude):
    s = rb.run(rb.RobustnessConfig(disturbance=disturbance, magnitude=magnitude, seeds=2,
                                   steps=3)).summary  # fmt: skip
    assert s["survived"] == sum(not x["fell"] for x in s["runs"]) and s["seeds"] == 2
    with pytest.raises(InvalidParameter, match="magnitude"):
        rb.RobustnessConfig(disturbance="delay", magnitude=1.5)
    with pytest.raises(InvalidParameter, match="magnitude"):
        rb.RobustnessConfig(disturbance="noise", magnitude=0.5)


def test_push_study_short():
    s = rb.run(rb.RobustnessConfig(disturbance="push", magnitude=5.0, seeds=2,
                                   steps=12)).summary  # fmt: skip
    for x in s["runs"]:
        k, impulse, phase = rb.push(12, 5.0, x["seed"])
        assert (x["push_stride"], x["push_impulse_Ns"]) == (k, impulse) and 0 <= phase < 1
        assert x["steps_completed"] >= k


def test_survival_figure_has_a_bar_per_case_and_controller():
    import matplotlib

    matplotlib.use("Agg")
    sums = [rb.run(rb.RobustnessConfig(disturbance=d, magnitude=m, seeds=1, steps=2,
                                       controller=c)).summary
            for c in ("momentum", "tslip-vppc") for d, m in (("model-error", 0.1),
                                                             ("ground-step", 0.01))]  # fmt: skip
    fig = rb.survival_figure(sums)
    ax = fig.axes[0]
    assert len(ax.patches) == 4
    assert [t.get_text() for t in ax.get_xticklabels()] == ["model-error\n0.1",
                                                            "ground-step\n0.01 m"]
    assert sorted(p.get_height() for p in ax.patches) == sorted(s["survived"] for s in sums)


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["momentum", "tslip-vppc"])
def test_ground_step_5cm_study_full(controller):
    """Issue 11's target: +-5 cm unforeseen steps survived in at least 9 of 10 seeds."""
    s = rb.run(rb.RobustnessConfig(disturbance="ground-step", magnitude=0.05,
                                   controller=controller)).summary  # fmt: skip
    assert s["survived"] >= 9, s["runs"]


def test_the_sensors_disturbance_and_the_designed_gait():
    """``sensors``: the seeds run on the estimate at MAGNITUDE x the data sheet (each seed its
    own noise and biases), and report the estimator's errors; ``--gait atrias`` runs the
    designed gait; ``sensors="mti1"`` under the raw ``noise`` disturbance is refused."""
    cfg = rb.RobustnessConfig(disturbance="sensors", magnitude=3.0, seeds=2, steps=3)
    out = rb.run(cfg).summary
    assert out["survived"] == 2
    errs = [r["estimation_error"]["pitch_deg"]["rms"] for r in out["runs"]]
    assert all(e > 0.0 for e in errs) and errs[0] != errs[1]
    plain = rb.run(rb.RobustnessConfig(disturbance="delay", magnitude=0, seeds=1, steps=2))
    assert plain.summary["runs"][0]["estimation_error"] is None
    g = rb.run(rb.RobustnessConfig(disturbance="delay", magnitude=1, seeds=1, steps=3,
                                   gait="atrias")).summary  # fmt: skip
    assert g["gait"] == "atrias" and g["survived"] == 1
    with pytest.raises(InvalidParameter, match="sensors"):
        rb.RobustnessConfig(disturbance="noise", magnitude=1e-3, sensors="mti1")


def test_a_higher_swing_clears_an_unseen_step_up():
    """A +10 cm step the controller is not told of: the default swing (8 cm of clearance)
    meets the step's face and the run falls at the step's stride; lifted to 20 cm it steps
    over and runs on."""
    low = rb.RobustnessConfig(disturbance="ground-step", magnitude=0.1, seeds=1, steps=12)
    first = rb.run_one(low, 0)
    assert first["step_height_m"] == 0.1
    assert first["fell"] and first["steps_completed"] in (first["step_stride"] - 1,
                                                          first["step_stride"])  # fmt: skip
    high = rb.run_one(rb.RobustnessConfig(disturbance="ground-step", magnitude=0.1, seeds=1,
                                          steps=12, clearance=0.2), 0)  # fmt: skip
    assert not high["fell"] and high["steps_completed"] == 12
    with pytest.raises(InvalidParameter, match="clearance"):
        rb.RobustnessConfig(clearance=0.9)
    with pytest.raises(InvalidParameter, match="settle_height"):
        rb.RobustnessConfig(settle_height=-0.01)

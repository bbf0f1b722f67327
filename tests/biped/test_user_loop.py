"""The example of a MuJoCo loop of one's own (``examples/mujoco_user_loop.py``): public
names only, and runlab's MuJoCo plant's numbers, bit for bit."""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path

import numpy as np

from runlab.biped import PlanarBiped, SimOptions, run
from runlab.slip import ApexState

EXAMPLE = Path(__file__).parents[2] / "examples" / "mujoco_user_loop.py"


def _example():
    spec = importlib.util.spec_from_file_location("mujoco_user_loop", EXAMPLE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_example_imports_public_names_only():
    tree = ast.parse(EXAMPLE.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            assert node.module in {"__future__", "runlab.biped", "runlab.slip"}, node.module
            assert not any(a.name.startswith("_") for a in node.names)
        elif isinstance(node, ast.Import):
            assert {a.name for a in node.names} <= {"mujoco", "numpy"}
        elif isinstance(node, ast.Attribute):
            assert not node.attr.startswith("_"), node.attr


def test_the_example_matches_runlabs_mujoco_plant_bit_for_bit():
    strides = 2
    mine = _example().main(strides=strides, height=1.0, speed=2.0)
    sim = run(PlanarBiped(), [ApexState(1.0, 2.0)] * strides,
              options=SimOptions(plant="mujoco")).sim  # fmt: skip
    n = len(mine["t"])
    assert n > 500 and len(sim.t) > n  # the plant runs on to the next apex
    for key in ("t", "q", "v", "tau", "mode"):
        np.testing.assert_array_equal(mine[key], getattr(sim, key)[:n], err_msg=key)
    assert [e[1] for e in mine["events"]].count("liftoff") == strides
    assert mine["events"] == sim.events[: len(mine["events"])]

"""Registry of the BID scenarios: name -> (module, full config, fast config)."""

from __future__ import annotations

from runlab.experiments import (
    bid_accelerate,
    bid_cmp_deviation,
    bid_joystick,
    bid_lateral,
    bid_push,
    bid_speeds,
)

SCENARIOS = {
    "accelerate": (bid_accelerate, bid_accelerate.Config(), bid_accelerate.FAST),
    "joystick": (bid_joystick, bid_joystick.Config(), bid_joystick.FAST),
    "push-x": (bid_push, bid_push.Config(axis="x"), bid_push.fast("x")),
    "push-y": (bid_push, bid_push.Config(axis="y"), bid_push.fast("y")),
    "push-z": (bid_push, bid_push.Config(axis="z"), bid_push.fast("z")),
    "lateral-10kN": (bid_lateral, bid_lateral.Config(), bid_lateral.FAST),
    "speeds": (bid_speeds, bid_speeds.Config(), bid_speeds.FAST),
    "cmp-deviation": (bid_cmp_deviation, bid_cmp_deviation.Config(), bid_cmp_deviation.FAST),
}


def run_scenario(name: str, fast: bool = False):
    """Run one scenario; returns ``(module, result)``."""
    mod, full, quick = SCENARIOS[name]
    return mod, mod.run(quick if fast else full)

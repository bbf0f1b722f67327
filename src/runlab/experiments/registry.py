"""One registry of every study of both papers: name -> module, full and fast configs, stem.

Each study module has ``run(config) -> result`` (with ``result.summary``), ``plot(result)``
and ``FULL``/``FAST`` configs. Modules are imported only when a study is used.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import Any

from runlab.errors import InvalidParameter

SECER_CINAR = "Secer & Cinar"
ENGLSBERGER = "Englsberger et al."


def _named(full: str = "FULL", fast: str = "FAST") -> Callable[[ModuleType, bool], Any]:
    return lambda mod, quick: getattr(mod, fast if quick else full)


_FULL_FAST = _named()


@dataclass(frozen=True)
class Study:
    """One figure or study.

    Attributes
    ----------
    name : str
        Registry key, e.g. ``"push-y"``.
    paper : str
        :data:`SECER_CINAR` or :data:`ENGLSBERGER`.
    module : str
        Import path of the experiment module.
    stem : str
        Output file stem (``<stem>.png``, ``<stem>.json``).
    configs : callable
        ``(module, fast) -> config``.
    """

    name: str
    paper: str
    module: str
    stem: str
    configs: Callable[[ModuleType, bool], Any] = _FULL_FAST

    def load(self) -> ModuleType:
        """The experiment module."""
        return importlib.import_module(self.module)

    def config(self, fast: bool = False) -> Any:
        """The full (default) or the fast config."""
        return self.configs(self.load(), fast)

    def run(self, fast: bool = False, config: Any = None, **kwargs: Any) -> Any:
        """Run the study with its full or fast config (or ``config``)."""
        mod = self.load()
        return mod.run(self.config(fast) if config is None else config, **kwargs)


_SC = "runlab.experiments.secer_cinar."
_EN = "runlab.experiments.englsberger."


def _push(axis: str) -> Callable[[ModuleType, bool], Any]:
    return lambda mod, quick: mod.fast(axis) if quick else mod.Config(axis=axis)


def _biped_run(mod: ModuleType, quick: bool) -> Any:
    return mod.BipedRunConfig(steps=3 if quick else 50)


def _transient(mod: ModuleType, quick: bool) -> Any:
    return mod.BipedRunConfig(schedule="transient", steps=4 if quick else 50)


STUDIES: dict[str, Study] = {s.name: s for s in (
    Study("slip-demo", SECER_CINAR, _SC + "slip_demo", "slip_demo"),
    Study("biped-run", SECER_CINAR, _SC + "biped_run", "biped_run", _biped_run),
    Study("biped-transient", SECER_CINAR, _SC + "biped_run", "biped_transient", _transient),
    Study("trunk-on-off", SECER_CINAR, _SC + "trunk_on_off", "biped_trunk_on_off"),
    Study("fig4-sweep", SECER_CINAR, _SC + "fig4_sweep", "biped_sweep"),
    Study("fig4-compare", SECER_CINAR, _SC + "fig4_sweep", "biped_sweep_compare",
          _named("COMPARE", "COMPARE_FAST")),
    Study("fig5-compare", SECER_CINAR, _SC + "fig5_compare", "biped_compare"),
    Study("robustness", SECER_CINAR, _SC + "robustness", "biped_robustness"),
    Study("plant-compare", SECER_CINAR, _SC + "plant_compare", "biped_plants"),
    Study("envelope", SECER_CINAR, _SC + "envelope", "biped_envelope"),
    Study("accelerate", ENGLSBERGER, _EN + "accelerate", "bid_accelerate"),
    Study("joystick", ENGLSBERGER, _EN + "joystick", "bid_joystick"),
    Study("push-x", ENGLSBERGER, _EN + "push", "bid_push_x", _push("x")),
    Study("push-y", ENGLSBERGER, _EN + "push", "bid_push_y", _push("y")),
    Study("push-z", ENGLSBERGER, _EN + "push", "bid_push_z", _push("z")),
    Study("lateral-10kN", ENGLSBERGER, _EN + "lateral", "bid_lateral_10kN"),
    Study("speeds", ENGLSBERGER, _EN + "speeds", "bid_speeds"),
    Study("cmp-deviation", ENGLSBERGER, _EN + "cmp_deviation", "bid_cmp_deviation"),
    Study("max-down-force", ENGLSBERGER, _EN + "max_down_force", "bid_max_down_force"),
    Study("fig6-free-parameter", ENGLSBERGER, _EN + "fig6_free_parameter", "bid_fig6"),
    Study("stepping-stones", ENGLSBERGER, _EN + "stepping_stones", "bid_stepping_stones"),
    Study("terrain-unknown", ENGLSBERGER, _EN + "terrain_unknown", "bid_terrain_unknown"),
    Study("platform-jump", ENGLSBERGER, _EN + "platform_jump", "bid_platform_jump"),
    Study("push-observer", ENGLSBERGER, _EN + "push_observer", "bid_push_observer"),
    Study("limits", ENGLSBERGER, _EN + "limits", "bid_limits"),
)}  # fmt: skip

#: The single-run BID scenarios of ``runlab bid run --scenario``.
BID_SCENARIOS = ("accelerate", "cmp-deviation", "fig6-free-parameter", "joystick",
                 "lateral-10kN", "push-x", "push-y", "push-z", "speeds",
                 # beyond the paper (runlab.bid.world)
                 "stepping-stones", "terrain-unknown", "platform-jump", "push-observer",
                 "limits")  # fmt: skip
#: Those of them that plan one stance and simulate nothing (no control steps, no fall).
PLANNING_STUDIES = ("fig6-free-parameter",)


def study(name: str) -> Study:
    """The study called ``name``, else :class:`InvalidParameter` listing the names."""
    if name not in STUDIES:
        raise InvalidParameter("study", name, "one of " + ", ".join(sorted(STUDIES)))
    return STUDIES[name]

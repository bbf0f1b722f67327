"""BID Sec. IV: a continuous 10 kN lateral force (200 times the weight); keep running.

The paper reports "leg length of up to 78 m" and not how it was measured. Two options of
:class:`Config` say what is measured and when:

- **legs**: ``"stance"`` (the default) measures the stance leg (CoM to stance foot, the
  largest per stance); ``"both"`` also counts the swing leg (CoM to the swing foot on its
  spline path) at every control tick;
- **force timing**: the force acts from ``t_on`` to ``t_off`` [s] of a ``duration`` [s] run
  (Fig. 9's protocol: on at 4 s, off at 8 s, 12 s in all).

:data:`READINGS` lists the readings the report compares.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from runlab.bid.plant import WindowForce
from runlab.experiments.englsberger.common import BIDConfig, ScenarioResult, base_summary
from runlab.parameters import choice_param, param

LEGS = ("stance", "both")


@dataclass(frozen=True)
class Config(BIDConfig):
    """Force ``force`` [N] along +y from ``t_on`` to ``t_off`` [s] of a
    ``duration`` [s] run; ``legs`` says which legs' lengths count."""

    force: float = param(10_000.0, unit="N", lo=-1e6, hi=1e6,
                         source="Sec. IV: 200 times the weight")  # fmt: skip
    t_on: float = param(0.0, unit="s", lo=0.0, hi=3600.0)
    duration: float = param(10.0, unit="s", lo=0.0, lo_open=True, hi=3600.0)
    t_off: float = param(3600.0, unit="s", lo=0.0, hi=3600.0,
                         doc="force end (the default outlasts any run)")  # fmt: skip
    legs: str = choice_param("stance", LEGS, doc="legs whose length is measured")


FULL = Config()
FAST = Config(duration=2.0)

#: ``(label, what it changes, config)`` of the readings the report compares.
READINGS: tuple[tuple[str, str, Config], ...] = (
    ("default", "force on for the whole 10 s, stance leg", FULL),
    ("both-legs", "force on for the whole 10 s, stance and swing legs",
     Config(legs="both")),
    ("fig9-timing", "Fig. 9's protocol (4 s off, 4 s on, 4 s off), stance leg",
     Config(t_on=4.0, t_off=8.0, duration=12.0)),
    ("fig9-timing-both-legs", "Fig. 9's protocol, stance and swing legs",
     Config(t_on=4.0, t_off=8.0, duration=12.0, legs="both")),
)  # fmt: skip


def leg_lengths(run) -> np.ndarray:
    """CoM-to-foot distance of each leg at every tick, ``(N, 2)`` [m]."""
    return np.linalg.norm(run.feet - run.pos[:, None, :], axis=2)


def run(config: Config = FULL) -> ScenarioResult:
    c = config
    r = c.simulate(c.duration, external_force=WindowForce((0.0, c.force, 0.0), c.t_on, c.t_off))
    s = base_summary(r, "lateral-10kN")
    ml = r.stances["max_leg_length"]
    s["max_leg_length_m"] = float(ml.max()) if ml.size else None
    half = r.stances["t_td"] > 0.5 * c.duration
    s["steady_max_leg_length_m"] = float(ml[half].max()) if half.any() else None
    both = leg_lengths(r)
    s["max_leg_length_both_m"] = float(both.max()) if both.size else None
    s["leg_length_m"] = s["max_leg_length_both_m"] if c.legs == "both" else s["max_leg_length_m"]
    s["legs"] = c.legs
    s["max_lateral_speed_m_per_s"] = float(np.abs(r.vel[:, 1]).max())
    return ScenarioResult(c, r, s)


def plot(result: ScenarioResult):
    from runlab.viz.bid_plots import plot_lateral

    return plot_lateral(result.run, f"BID: {result.config.force:g} N lateral force")

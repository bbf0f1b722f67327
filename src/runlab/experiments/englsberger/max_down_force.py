"""BID Sec. IV: the largest continuous downward force under which running goes on.

The paper states one number ("about 750 N (i.e. 1.5 times robot's weight). For higher forces,
it would finally collide with the ground") and none of its test conditions. Each condition
is an option of :class:`Config`, so every reading of the text is a run of this experiment:

- **speed**: hop in place (0, the default) or run forward at a joystick speed [m/s];
- **force timing**: the force starts at ``t_on`` and acts for ``hold`` seconds, then the
  run goes on unperturbed for ``after`` seconds (Fig. 9's protocol is 4 s / 4 s / 4 s);
- **touchdown rule**: ``touchdown_guard="predicted"`` (Eq. 7 from the state, runlab's
  default) or ``"desired"`` (the fixed ``z_floor + dz_TD``, Sec. III-A read literally);
- **failure test**: the run fails when the simulator stops it (the CoM at the floor, no
  touchdown height above it, no plan), and also, with ``failure_height > 0``, when the CoM
  comes below ``failure_height`` [m] above the floor (a collision of a body with legs).

:data:`READINGS` lists the readings the report compares.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from runlab.bid.controller import GUARDS
from runlab.bid.plant import WindowForce
from runlab.experiments.englsberger.common import BIDConfig
from runlab.parameters import choice_param, param


@dataclass(frozen=True)
class Config(BIDConfig):
    """A bisection on ``[lo, hi]`` [N] for the largest downward force that is survived.

    Running "goes on" when the run does not fail (module docstring) from ``t = 0`` to
    ``t_on + hold + after``.
    """

    lo: float = param(0.0, unit="N", lo=0.0, hi=1e5, doc="bracket start")
    hi: float = param(3000.0, unit="N", lo=0.0, hi=1e5, doc="bracket end")
    tol: float = param(1.0, unit="N", lo=0.0, lo_open=True, hi=1e4)
    t_on: float = param(0.5, unit="s", lo=0.0, hi=100.0, doc="force onset")
    hold: float = param(10.0, unit="s", lo=0.0, lo_open=True, hi=100.0,
                        source="Sec. IV: 'continuous'", doc="force duration")  # fmt: skip
    after: float = param(0.0, unit="s", lo=0.0, hi=100.0,
                         doc="unperturbed running after the force")  # fmt: skip
    speed: float = param(0.0, unit="m/s", lo=0.0, hi=15.0,
                         doc="joystick forward speed (0: hop in place)")  # fmt: skip
    touchdown_guard: str = choice_param("predicted", GUARDS, doc="touchdown rule")
    failure_height: float = param(0.0, unit="m", lo=0.0, hi=1.0,
                                  doc="CoM height above the floor that counts as a "
                                      "collision (0: only the simulator's failures)")  # fmt: skip

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.hi > self.lo:
            from runlab.errors import InvalidParameter

            raise InvalidParameter("Config.hi", self.hi, f"> lo = {self.lo:g} [N]")

    @property
    def duration(self) -> float:
        """Simulated time of each trial [s]."""
        return self.t_on + self.hold + self.after


FULL = Config()
FAST = Config(hold=2.0, tol=25.0)

#: The readings of Sec. IV's test conditions that the report puts side by side:
#: ``(label, what it changes, config)``.
READINGS: tuple[tuple[str, str, Config], ...] = (
    ("default", "hop in place, force from 0.5 s for 10 s, Eq. 7 touchdown, "
                "failure = CoM at the floor", FULL),
    ("fig9-timing", "Fig. 9's protocol: 4 s unperturbed, 4 s of force, 4 s unperturbed",
     Config(t_on=4.0, hold=4.0, after=4.0)),
    ("desired-touchdown", "touchdown at the fixed z_floor + dz_TD (Sec. III-A literally)",
     Config(touchdown_guard="desired")),
    ("running-2", "running at 2 m/s (the speed of Fig. 12)", Config(speed=2.0)),
    ("running-5.5", "running at 5.5 m/s", Config(speed=5.5)),
    ("collision-0.33", "failure when the CoM is below 0.33 m (a body with legs "
                       "meets the ground)", Config(failure_height=0.33)),
)  # fmt: skip


@dataclass
class Result:
    config: Config
    trials: list  # (force, survived, failure_reason, last apex height)
    summary: dict


def survives(c: Config, force: float):
    """Whether running goes on under ``force`` [N] down: ``(ok, reason, last apex height,
    run)``."""
    from runlab.bid.steering import constant

    push = WindowForce((0.0, 0.0, -force), c.t_on, c.t_on + c.hold)
    joystick = constant(c.speed) if c.speed > 0 else None
    r = c.simulate(c.duration, external_force=push, joystick=joystick,
                   vel0=(c.speed, 0.0, 0.0), touchdown_guard=c.touchdown_guard)  # fmt: skip
    ap = r.apexes["pos"]
    reason = r.failure.reason if r.failure else None
    ok = not r.fell
    if ok and c.failure_height > 0 and r.pos.size:
        if float(np.min(r.pos[:, 2])) - c.params.z_floor < c.failure_height:
            ok, reason = False, "com_below_failure_height"
    return ok, reason, (float(ap[-1, 2]) if ap.size else None), r


def run(config: Config = FULL, progress=None) -> Result:
    """The bisection; ``progress(i)`` after each trial."""
    c = config
    t0 = time.perf_counter()
    lo, hi = c.lo, c.hi
    trials, steps = [], 0
    ok, reason, apex, r = survives(c, hi)
    steps += r.control_steps
    trials.append((hi, ok, reason, apex))
    if ok:
        lo = hi
    i = 0
    while hi - lo > c.tol and not ok:
        mid = 0.5 * (lo + hi)
        ok_m, reason, apex, r = survives(c, mid)
        steps += r.control_steps
        trials.append((mid, ok_m, reason, apex))
        lo, hi = (mid, hi) if ok_m else (lo, mid)
        i += 1
        if progress:
            progress(i)
    _, _, apex_lo, _ = survives(c, lo)
    summary = {
        "max_down_force_N": lo,
        "bracket_N": [lo, hi],
        "max_down_force_body_weights": lo / c.params.weight,
        "apex_height_at_limit_m": apex_lo,
        "first_failure_reason": next((t[2] for t in trials if not t[1]), None),
        "paper_N": 750.0,
        "hold_s": c.hold,
        "conditions": {"speed_m_per_s": c.speed, "t_on_s": c.t_on, "hold_s": c.hold,
                       "after_s": c.after, "touchdown_guard": c.touchdown_guard,
                       "failure_height_m": c.failure_height},
        "trials": [
            {"force_N": f, "survived": s, "failure_reason": fr, "last_apex_m": a}
            for f, s, fr, a in trials
        ],
        "control_steps": steps,
        "wall_time_s": time.perf_counter() - t0,
    }  # fmt: skip
    return Result(c, trials, summary)


def plot(result: Result):
    from runlab.viz.bid_plots import plot_bisection

    return plot_bisection(result.trials, "BID: continuous downward force, bisection")

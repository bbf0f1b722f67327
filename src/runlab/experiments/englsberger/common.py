"""Shared pieces of the BID experiments: results, summaries, periodicity."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from runlab.bid import BIDParams
from runlab.bid.simulate import BIDRun
from runlab.experiments.result import Result as ScenarioResult
from runlab.parameters import param, validate

__all__ = ["BIDConfig", "ScenarioResult", "base_summary", "joystick_frame_touchdowns",
           "stride_periodicity", "sway_targets"]


@dataclass(frozen=True)
class BIDConfig:
    """What every BID study sets: the design parameters and the control period [s]."""

    params: BIDParams = field(default_factory=BIDParams)
    dt: float = param(1e-3, unit="s", lo=0.0, lo_open=True, hi=0.1, source="Sec. IV: 1 ms")

    def __post_init__(self) -> None:
        validate(self)

    def simulate(self, duration: float, **kwargs) -> BIDRun:
        """:func:`runlab.bid.simulate` with this study's parameters and period."""
        from runlab.bid import simulate

        return simulate(self.params, duration=duration, dt=self.dt, **kwargs)


def base_summary(run: BIDRun, scenario: str) -> dict:
    """The keys every BID summary has (``fell``, ``failure_reason``, times, steps)."""
    s = run.summary()
    s["scenario"] = scenario
    return s


def sway_targets(run: BIDRun) -> np.ndarray:
    """Joystick CoM target (nominal + sway) at every touchdown, (S, 2) [m]."""
    p = run.params
    st = run.stances
    t = st["t_td"]
    k = np.minimum((t / run.dt).astype(int), run.t.size - 1)
    tau = t - run.t[k]
    nom = run.ref_pos[k] + run.joystick[k, :2] * tau[:, None]
    h = run.ref_heading[k] + run.joystick[k, 2] * tau
    side = np.where(st["leg"] == 0, 1.0, -1.0)
    return nom + (side * p.dx_com_TD)[:, None] * np.stack([-np.sin(h), np.cos(h)], axis=1)


def joystick_frame_touchdowns(run: BIDRun) -> np.ndarray:
    """Touchdown states ``(S, 6)`` relative to the joystick: ``Delta x``, ``Delta y`` (from
    the nominal CoM extrapolated to the touchdown time), ``z`` and the rates less the
    joystick's velocity (Fig. 9's axes)."""
    st = run.stances
    rel = st["td_state"].copy()
    if run.t.size:
        k = np.minimum((st["t_td"] / run.dt).astype(int), run.t.size - 1)
        rel[:, :2] -= run.ref_pos[k] + run.joystick[k, :2] * (st["t_td"] - run.t[k])[:, None]
        rel[:, 3:5] -= run.joystick[k, :2]
    return rel


def stride_periodicity(states: np.ndarray) -> dict:
    """How far successive strides are from periodic.

    ``states`` are touchdown states ``(S, 6)`` in the joystick frame (``Delta x``, ``Delta y``,
    ``z`` and their rates). A stride is two steps (the sway alternates), so the error is the
    largest ``|s_{k+2} - s_k|`` over the given touchdowns, split into position [m] and
    velocity [m/s].
    """
    if states.shape[0] < 3:
        return {"position_m": None, "velocity_m_per_s": None, "strides": 0}
    d = states[2:] - states[:-2]
    return {
        "position_m": float(np.linalg.norm(d[:, :3], axis=1).max()),
        "velocity_m_per_s": float(np.linalg.norm(d[:, 3:], axis=1).max()),
        "strides": int(d.shape[0]),
    }

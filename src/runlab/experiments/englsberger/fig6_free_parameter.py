"""BID Fig. 6: the effect of the free parameter ``p~_chi`` on force focusing (Eqs. 19-27).

One stance of the paper's nominal running: touchdown at ``dz_TD`` after a fall from the
apex ``dz_apex``, a horizontal touchdown speed ``speed``, and the next touchdown target
``chi_TD,2,des`` that a steady gait at that speed asks for (the take-off state flown for
``T_f``, Eq. 18). The five boundary conditions (Eq. 19) leave one free parameter
(Eq. 20, ``p_chi = p_chi,0 + r_chi p~``); for several values of it the study draws the
leg-force lines of action, from the CoM to their ground intersection (the CMP, Eq. 21),
and reports the RMS deviation of the CMP from its mean (the square root of Eq. 25).

runlab's planner picks ``p~`` in closed form (Eq. 27, :func:`runlab.bid.plan_horizontal`);
the study also finds it by brute force over a fine grid of ``p~``, from its own solution
of Eq. 19 (``numpy.linalg.solve``) and its own CMP evaluation, as an independent check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from runlab.bid import BIDParams, plan_horizontal, plan_vertical
from runlab.bid.flight import time_to_touchdown, touchdown_height
from runlab.bid.horizontal import cmp_at, horizontal_boundary_matrix
from runlab.bid.poly import poly
from runlab.parameters import int_param, param, validate


@dataclass(frozen=True)
class Config:
    """The stance and the free-parameter values drawn.

    Attributes
    ----------
    speed : float
        Horizontal CoM speed at touchdown, and of the steady gait [m/s].
    offsets : int
        Lines drawn on each side of the optimum (Fig. 6 shows a few).
    spread : float
        The CMP's RMS deviation of the outermost lines drawn [m] (the offsets of ``p~``
        from the optimum are spaced evenly up to it).
    samples : int
        CMP evaluation times per stance (the paper's ``n``), and lines of action drawn.
    grid : int
        Points of the brute-force search for the best ``p~``, over ``+-10 / T_s^5`` (then a
        bounded Brent search between the best point's neighbours).
    params : BIDParams
    """

    speed: float = param(1.0, unit="m/s", lo=0.0, hi=10.0, source="design choice")
    offsets: int = int_param(2, lo=1, hi=10)
    spread: float = param(0.03, unit="m", lo=0.0, lo_open=True, hi=1.0, source="design choice")
    samples: int = int_param(25, lo=2, hi=10_000)
    grid: int = int_param(4001, lo=11, hi=1_000_000)
    params: BIDParams = field(default_factory=BIDParams)

    def __post_init__(self) -> None:
        validate(self)


FULL = Config()
FAST = Config(samples=15, grid=801)


@dataclass
class Result:
    config: Config
    summary: dict
    t: np.ndarray  # evaluation times [s]
    free: np.ndarray  # the p~ values drawn
    com: np.ndarray  # (len(free), samples, 2): CoM (chi, z) at the times [m]
    cmp: np.ndarray  # (len(free), samples): CMP chi at the times [m]


def _stance(c: Config):
    """The vertical plan, ``T_f``, and the horizontal boundary conditions of one stance."""
    p = c.params
    z_td = p.z_floor + p.dz_TD
    zdot_td = -math.sqrt(2.0 * p.g * (p.dz_apex - p.dz_TD))
    pz = plan_vertical(p, z_td, zdot_td)
    z_to, zdot_to = poly(pz, p.T_s, 0), poly(pz, p.T_s, 1)
    z_td2 = p.z_floor + touchdown_height(z_to, zdot_to, p.z_floor, p.dz_TD, p.d_apex_TD_min,
                                         p.g)  # fmt: skip
    t_f = time_to_touchdown(z_to, zdot_to, z_td2, p.g)
    # A steady gait: the stance and the flight both at the touchdown speed.
    chi2 = c.speed * (p.T_s + t_f)
    return pz, t_f, np.array([0.0, c.speed, 0.0, 0.0, chi2])


def solution(B: np.ndarray, b: np.ndarray, free: float) -> np.ndarray:
    """``p_chi`` (6,) with ``B p = b`` (Eq. 19) and ``p[5] = free`` (Eq. 20)."""
    head = np.linalg.solve(B[:, :5], b - B[:, 5] * free)
    return np.append(head, free)


def run(config: Config = FULL) -> Result:
    """The lines of action and the CMP's RMS deviation for the optimum and its offsets."""
    c = config
    p = c.params
    pz, t_f, b = _stance(c)
    B = horizontal_boundary_matrix(p.T_s, t_f)
    best = plan_horizontal(p, b[0], b[1], b[4], t_f, pz, n=c.samples)
    s_star = float(best[5])
    t = (np.arange(c.samples) + 0.5) * p.T_s / c.samples  # Eq. (22)'s evaluation times

    def cmp_of(s: float) -> np.ndarray:
        pc = solution(B, b, s)
        return np.array([cmp_at(ti, pc, pz, p.z_floor, p.g) for ti in t])

    def rms(s: float) -> float:
        x = cmp_of(s)
        return float(np.sqrt(np.mean((x - x.mean()) ** 2)))

    # The RMS deviation grows linearly away from the optimum: this slope spaces the lines.
    slope = math.sqrt(max(rms(s_star + 1.0) ** 2 - rms(s_star) ** 2, 1e-300))
    free = s_star + (c.spread / slope) * np.linspace(-1.0, 1.0, 2 * c.offsets + 1)
    # Brute force, blind to the closed form: a grid over a wide range, then Brent.
    from scipy.optimize import minimize_scalar

    wide = 10.0 * p.T_s**-5
    grid = np.linspace(-wide, wide, c.grid)
    k = int(np.argmin([rms(s) for s in grid]))
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, c.grid - 1)]
    s_brute = float(minimize_scalar(rms, bounds=(lo, hi), method="bounded",
                                    options={"xatol": 1e-9 * wide}).x)  # fmt: skip
    com = np.stack([np.stack([[poly(solution(B, b, s), ti, 0), poly(pz, ti, 0)] for ti in t])
                    for s in free])  # fmt: skip
    cmps = np.stack([cmp_of(s) for s in free])
    rms_free = [rms(s) for s in free]
    summary = {
        "scenario": "fig6-free-parameter",
        "speed_m_per_s": c.speed, "T_s_s": p.T_s, "T_f_s": t_f,
        "free_parameter_optimum": s_star,
        "free_parameter_brute_force": s_brute,
        "brute_force_rms_mm": 1e3 * rms(s_brute),
        "free_parameters": free.tolist(),
        "cmp_rms_deviation_mm": [1e3 * r for r in rms_free],
        "cmp_rms_deviation_optimum_mm": 1e3 * rms(s_star),
        "cmp_range_mm": [1e3 * float(x.max() - x.min()) for x in cmps],
        "fell": False, "failure_reason": None,
    }  # fmt: skip
    return Result(c, summary, t, free, com, cmps)


def plot(result: Result):
    """Fig. 6: lines of action (CoM to CMP) of the stance for each ``p~``, side by side."""
    import matplotlib.pyplot as plt

    r, s = result, result.summary
    n = len(r.free)
    fig, axes = plt.subplots(1, n, figsize=(2.6 * n, 3.6), sharey=True, layout="constrained")
    mid = n // 2
    z_floor = r.config.params.z_floor
    for k, ax in enumerate(np.atleast_1d(axes)):
        for (x, z), xc in zip(r.com[k], r.cmp[k], strict=True):
            ax.plot([x, xc], [z, z_floor], color="C0" if k == mid else "C1", lw=0.8)
        ax.plot(r.com[k][:, 0], r.com[k][:, 1], "k-", lw=1.5)
        ax.axhline(z_floor, color="k", lw=1)
        tag = "optimum (Eq. 27)" if k == mid else f"p~ = {r.free[k]:.3g}"
        ax.set_title(f"{tag}\nCMP RMS {s['cmp_rms_deviation_mm'][k]:.1f} mm", fontsize=9)
        ax.set_xlabel("x [m]")
        mid_x = 0.5 * (r.com[k][0, 0] + r.com[k][-1, 0])
        ax.set_xlim(mid_x - 0.15, mid_x + 0.15)
    np.atleast_1d(axes)[0].set_ylabel("z [m]")
    fig.suptitle(f"Fig. 6: the free parameter and force focusing ({s['speed_m_per_s']:g} m/s "
                 f"stance; lines of action from the CoM to the ground)")  # fmt: skip
    return fig

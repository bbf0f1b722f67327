"""Figures of closed-loop SLIP runs."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from runlab.slip.closed_loop import SlipRun


def plot_run(run: SlipRun, title: str = "") -> plt.Figure:
    """COM path with the stance legs, leg force, and apex height and speed per step.

    Parameters
    ----------
    run
        Result of :func:`runlab.slip.closed_loop.run_deadbeat`.
    title
        Figure title.
    """
    fig = plt.figure(figsize=(11, 7.5), layout="constrained")
    gs = fig.add_gridspec(3, 2, height_ratios=[1.3, 1, 1])
    ax_path = fig.add_subplot(gs[0, :])
    ax_force = fig.add_subplot(gs[1, :])
    ax_h = fig.add_subplot(gs[2, 0])
    ax_v = fig.add_subplot(gs[2, 1])

    x_min, x_max = 0.0, 0.0
    for k, (step, t0) in enumerate(zip(run.steps, run.step_start_times, strict=True)):
        smp = step.sample(2e-3)
        pos = smp["pos"]
        st = smp["stance"]
        ax_path.plot(pos[:, 0], pos[:, 1], color="tab:blue", lw=1.2,
                     label="COM" if k == 0 else None)  # fmt: skip
        ax_path.plot(pos[st, 0], pos[st, 1], color="tab:red", lw=1.8,
                     label="stance" if k == 0 else None)  # fmt: skip
        idx = np.flatnonzero(st)
        for j in [*idx[::max(1, len(idx) // 4)].tolist(), idx[-1]]:
            ax_path.plot([step.foot_x, pos[j, 0]], [0.0, pos[j, 1]], color="0.55", lw=0.8)
        ax_path.plot(step.foot_x, 0.0, "k^", ms=4)
        ax_force.plot(t0 + smp["t"], smp["leg_force"] / 1e3, color="tab:red", lw=1.0)
        x_min, x_max = min(x_min, pos[:, 0].min()), max(x_max, pos[:, 0].max())
    ax_path.axhline(0.0, color="k", lw=0.8)
    ax_path.set_xlabel("x [m]")
    ax_path.set_ylabel("y [m]")
    ax_path.set_title("COM path with stance legs (grey) and footholds (triangles)")
    if x_max - x_min > 8 * run.params.rest_length:
        ax_path.set_aspect("auto")
    else:
        ax_path.set_aspect("equal", adjustable="datalim")
    ax_path.legend(loc="upper right", fontsize=8)
    ax_force.set_xlabel("t [s]")
    ax_force.set_ylabel("leg force F [kN]")
    ax_force.set_title("Leg force, Eq. (1) with shifted damping")

    n = len(run.apexes)
    k_ap = np.arange(n)
    k_tg = np.arange(1, len(run.targets) + 1)
    for ax, attr, label in ((ax_h, "height", "apex height [m]"),
                            (ax_v, "speed", "apex speed [m/s]")):  # fmt: skip
        ax.plot(k_tg, [getattr(t, attr) for t in run.targets], "s", mfc="none", color="0.4",
                label="target")  # fmt: skip
        ax.plot(k_ap, [getattr(a, attr) for a in run.apexes], ".-", color="tab:blue",
                label="SLIP")  # fmt: skip
        ax.set_xlabel("apex k")
        ax.set_ylabel(label)
        ax.legend(fontsize=8)
    if run.failure:
        fig.suptitle(f"{title}  (stopped: {run.failure.reason})")
    elif title:
        fig.suptitle(title)
    return fig

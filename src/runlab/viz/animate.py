"""Stick-figure animation of a biped run (GIF through pillow, MP4 through ffmpeg)."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter

from runlab.biped.model import TH, X, Y


def _bodies(robot, q):
    hip = q[[X, Y]]
    th = q[TH]
    top = hip + robot.params.trunk_com_offset * 2 * np.array([-np.sin(th), np.cos(th)])
    return hip, top, robot.leg_points(q)


def animate_biped(run, path: str | Path, fps: int = 30, max_frames: int = 600) -> Path:
    """Animate trunk, both parallelograms, the ground and the SLIP reference COM."""
    r, robot = run.sim, run.robot
    step = max(1, round(1.0 / (fps * (r.t[1] - r.t[0])))) if len(r.t) > 1 else 1
    idx = np.arange(0, len(r.t), step)[:max_frames]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.set_aspect("equal")
    ax.axhline(0.0, color="k", lw=1)
    (trunk,) = ax.plot([], [], lw=5, color="tab:blue")
    legs = [ax.plot([], [], lw=2, color=c)[0] for c in ("tab:red", "tab:green")]
    (com,) = ax.plot([], [], "ko", ms=5, label="COM")
    (ref,) = ax.plot([], [], "x", color="tab:orange", ms=8, label="SLIP reference")
    ax.legend(loc="upper right", fontsize=8)
    ref_t, ref_xy = r.control_t, r.control_ref

    def frame(j):
        q = r.q[j]
        hip, top, lg = _bodies(robot, q)
        trunk.set_data([hip[0], top[0]], [hip[1], top[1]])
        for line, pts in zip(legs, lg, strict=True):
            line.set_data(pts[:, 0], pts[:, 1])
        c = robot.com(q)
        com.set_data([c[0]], [c[1]])
        if ref_t.size:
            i = min(np.searchsorted(ref_t, r.t[j]), ref_t.size - 1)
            ref.set_data([ref_xy[i, 0]], [ref_xy[i, 1]])
        ax.set_xlim(hip[0] - 1.2, hip[0] + 1.2)
        ax.set_ylim(-0.05, 1.4)
        ax.set_title(f"t = {r.t[j]:.2f} s")
        return [trunk, *legs, com, ref]

    anim = FuncAnimation(fig, frame, frames=idx, blit=False)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".mp4":
        anim.save(path, fps=fps)
    else:
        anim.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return path

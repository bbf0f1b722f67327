"""Stick-figure animation of a biped run (GIF through pillow, MP4 through ffmpeg).

The animation covers the whole run at a fixed playback rate (``speed`` seconds of
simulation per second of video, ``fps`` frames a second). Every frame's geometry is
computed up front from the parallelogram's closed form (no model call per frame), and the
frames are drawn on a small canvas; the drawing is what costs (``benchmarks/bench_animate.py``).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation

from runlab.biped.coordinates import A1, A2, B1, B2, TH, X, Y
from runlab.errors import InvalidParameter
from runlab.parameters import real

#: Most frames one animation may have (a 10-minute run at 20 fps).
MAX_FRAMES = 12_000


def _e(angle: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(angle), np.sin(angle)], axis=-1)


def frame_geometry(params, q: np.ndarray) -> dict[str, np.ndarray]:
    """Trunk segment and both leg polygons for states ``q`` (n, 7), from the closed form
    ``knee = hip + d e(th + a)``, ``foot = hip + d (e(th + a) + e(th + b))``."""
    hip = q[:, [X, Y]]
    th = q[:, TH]
    top = hip + 2 * params.trunk_com_offset * np.stack([-np.sin(th), np.cos(th)], axis=-1)
    d = params.link_length
    legs = []
    for ia, ib in ((A1, B1), (A2, B2)):
        ka = hip + d * _e(th + q[:, ia])
        kb = hip + d * _e(th + q[:, ib])
        foot = ka + (kb - hip)
        legs.append(np.stack([hip, ka, foot, kb, hip], axis=1))  # (n, 5, 2)
    return {"hip": hip, "top": top, "legs": legs}


def animate_biped(run, path: str | Path, fps: int = 20, speed: float = 1.0,
                  dpi: int = 72) -> Path:  # fmt: skip
    """Animate trunk, both parallelograms, the ground, the COM and the SLIP reference.

    Parameters
    ----------
    run
        A :class:`~runlab.biped.BipedRun`.
    path
        ``.gif`` (pillow) or ``.mp4`` (needs an ffmpeg writer).
    fps
        Frames per second of video [1/s].
    speed
        Simulated seconds per second of video (1: real time) [-].
    dpi
        Resolution of the 8 x 4 inch frames [1/inch].
    """
    fps = int(real("fps", fps, 1, 120))
    speed = real("speed", speed, 0.01, 100.0)
    r, robot = run.sim, run.robot
    path = Path(path)
    if path.suffix.lower() not in (".gif", ".mp4"):
        raise InvalidParameter("path", str(path), "a .gif or .mp4 file")
    if len(r.t) < 2:
        raise InvalidParameter("run", f"{len(r.t)} samples", "a run of at least two ticks")
    times = np.arange(r.t[0], r.t[-1] + 1e-12, speed / fps)
    if len(times) > MAX_FRAMES:
        raise InvalidParameter("speed", speed, f"fast enough for at most {MAX_FRAMES} frames "
                               f"({len(times)} at {fps} fps)")  # fmt: skip
    idx = np.minimum(np.searchsorted(r.t, times), len(r.t) - 1)
    geo = frame_geometry(robot.params, r.q[idx])
    ci = np.minimum(np.searchsorted(r.control_t, r.t[idx]), max(len(r.control_t) - 1, 0))
    com = r.control_com[ci] if len(r.control_t) else geo["hip"]
    ref = r.control_ref[ci] if len(r.control_t) else np.full_like(geo["hip"], np.nan)

    fig, ax = plt.subplots(figsize=(8, 4), dpi=dpi)
    fig.subplots_adjust(0.01, 0.01, 0.99, 0.92)
    ax.set_aspect("equal")
    # No tick labels: the camera moves, and relaying the ticks out was half of each frame.
    # The ground carries a mark every metre instead.
    ax.set_axis_off()
    x0, x1 = float(geo["hip"][:, 0].min()) - 2.0, float(geo["hip"][:, 0].max()) + 2.0
    ax.plot([x0, x1], [0.0, 0.0], color="k", lw=1)
    marks = np.arange(np.floor(x0), np.ceil(x1) + 1.0)
    ax.plot(np.repeat(marks, 3), np.tile([0.0, -0.04, np.nan], len(marks)), color="k", lw=1)
    (trunk,) = ax.plot([], [], lw=5, color="tab:blue")
    legs = [ax.plot([], [], lw=2, color=c)[0] for c in ("tab:red", "tab:green")]
    (com_dot,) = ax.plot([], [], "ko", ms=5, label="COM")
    (ref_dot,) = ax.plot([], [], "x", color="tab:orange", ms=8, label="SLIP reference")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_ylim(-0.05, 1.4)
    title = ax.set_title("")

    def frame(j):
        hip, top = geo["hip"][j], geo["top"][j]
        trunk.set_data([hip[0], top[0]], [hip[1], top[1]])
        for line, pts in zip(legs, geo["legs"], strict=True):
            line.set_data(pts[j, :, 0], pts[j, :, 1])
        com_dot.set_data([com[j, 0]], [com[j, 1]])
        ref_dot.set_data([ref[j, 0]], [ref[j, 1]])
        ax.set_xlim(hip[0] - 1.2, hip[0] + 1.2)
        title.set_text(f"t = {r.t[idx[j]]:.2f} s")
        return [trunk, *legs, com_dot, ref_dot, title]

    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".mp4":
        FuncAnimation(fig, frame, frames=len(idx), blit=False).save(path, fps=fps, dpi=dpi)
    else:
        # One draw per frame, straight into pillow (FuncAnimation.save draws each twice).
        from PIL import Image

        images = []
        for j in range(len(idx)):
            frame(j)
            fig.canvas.draw()
            rgb = np.asarray(fig.canvas.buffer_rgba())[..., :3]
            img = Image.fromarray(rgb)
            images.append(img.quantize(colors=64, method=Image.Quantize.FASTOCTREE))
        images[0].save(path, save_all=True, append_images=images[1:], loop=0,
                       duration=round(1000 / fps))
    plt.close(fig)
    return path

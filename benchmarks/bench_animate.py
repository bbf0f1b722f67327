"""Animation speed: the whole-run renderer against the first one, side by side.

Run with ``.venv/bin/python benchmarks/bench_animate.py [--smoke]`` (``--smoke``: 3 strides
at 5 fps, the legacy renderer cut at 10 frames, for ``tests/test_benchmarks.py``). Prints
timings; asserts nothing.

The reference is the first renderer (kept below as ``legacy``): a model call per frame
(COM and leg polygons through Pinocchio), 100 dpi, 30 fps cut at 600 frames. Both render
the same run (the Fig. 5 transient, 50 strides) to a GIF; the figure is seconds per frame
and seconds per simulated second, and the ratio of the two renderers.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter

from runlab.biped.model import TH, X, Y
from runlab.experiments.secer_cinar import biped_run
from runlab.viz.animate import animate_biped


def legacy(run, path, fps=30, max_frames=600):
    """The first renderer, as it was (model calls per frame, cut at ``max_frames``)."""
    r, robot = run.sim, run.robot
    step = max(1, round(1.0 / (fps * (r.t[1] - r.t[0]))))
    idx = np.arange(0, len(r.t), step)[:max_frames]
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.set_aspect("equal")
    ax.axhline(0.0, color="k", lw=1)
    (trunk,) = ax.plot([], [], lw=5, color="tab:blue")
    legs = [ax.plot([], [], lw=2, color=c)[0] for c in ("tab:red", "tab:green")]
    (com,) = ax.plot([], [], "ko", ms=5)
    (ref,) = ax.plot([], [], "x", color="tab:orange", ms=8)

    def frame(j):
        q = r.q[j]
        hip, th = q[[X, Y]], q[TH]
        top = hip + robot.params.trunk_com_offset * 2 * np.array([-np.sin(th), np.cos(th)])
        trunk.set_data([hip[0], top[0]], [hip[1], top[1]])
        for line, pts in zip(legs, robot.leg_points(q), strict=True):
            line.set_data(pts[:, 0], pts[:, 1])
        c = robot.com(q)
        com.set_data([c[0]], [c[1]])
        i = min(np.searchsorted(r.control_t, r.t[j]), r.control_t.size - 1)
        ref.set_data([r.control_ref[i, 0]], [r.control_ref[i, 1]])
        ax.set_xlim(hip[0] - 1.2, hip[0] + 1.2)
        ax.set_ylim(-0.05, 1.4)
        ax.set_title(f"t = {r.t[j]:.2f} s")
        return [trunk, *legs, com, ref]

    FuncAnimation(fig, frame, frames=idx).save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return len(idx), r.t[idx[-1]]


def main(smoke: bool = False) -> None:
    """Print the figures; ``smoke``: 3 strides at 5 fps, 10 legacy frames (seconds)."""
    # Strides; the renderers' frame rates (their own defaults) and the legacy one's cut.
    steps, old_fps, new_fps, frames = (3, 5, 5, 10) if smoke else (50, 30, 20, 600)
    res = biped_run.run(biped_run.BipedRunConfig(schedule="transient", steps=steps))
    run = res.run
    dur = float(run.sim.t[-1])
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        n_old, t_old = legacy(run, Path(d) / "old.gif", fps=old_fps, max_frames=frames)
        old = time.perf_counter() - t0
        t0 = time.perf_counter()
        animate_biped(run, Path(d) / "new.gif", fps=new_fps)
        new = time.perf_counter() - t0
        from PIL import Image

        n_new = Image.open(Path(d) / "new.gif").n_frames
    print(f"run: {dur:.1f} s simulated")
    print(f"legacy: {n_old} frames up to t = {t_old:.1f} s, {old:.1f} s "
          f"({1e3 * old / n_old:.0f} ms/frame, {old / t_old:.2f} s per simulated s)")
    print(f"now:    {n_new} frames up to t = {dur:.1f} s, {new:.1f} s "
          f"({1e3 * new / n_new:.0f} ms/frame, {new / dur:.2f} s per simulated s)")
    print(f"speed-up per simulated second: {(old / t_old) / (new / dur):.1f}x")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--smoke", action="store_true", help="tiny sizes (every path, seconds)")
    main(ap.parse_args().smoke)

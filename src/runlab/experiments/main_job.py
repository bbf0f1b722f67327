"""The main job of ``make run`` (``runlab demo``): the headline figures of both papers.

1. the SLIP dead-beat transient (Fig. 5 schedule on the robot-scale SLIP);
2. the full-order biped through the Fig. 5 transient, with an animation;
3. the biped with trunk control on and off;
4. BID: joystick tracking (Fig. 8) and the push along y (Fig. 9).
"""

from __future__ import annotations

from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from pathlib import Path

from runlab.experiments.outputs import write_outputs
from runlab.experiments.registry import study

Bar = Callable[[int, str], AbstractContextManager]


def _no_bar(total: int, description: str) -> AbstractContextManager:
    return nullcontext(None)


def run(out_dir: str | Path, say: Callable[[str], None] = print, bar: Bar = _no_bar) -> bool:
    """Run the main job into ``out_dir``; ``say`` gets the report lines, ``bar(total, what)``
    makes a progress context (yielding ``update(n)`` or None). Returns True when the SLIP
    demo completed."""
    from runlab.experiments.secer_cinar import biped_run

    out = Path(out_dir)
    steps = 5 * study("slip-demo").config().steps_per_phase
    with bar(steps, "SLIP demo") as update:
        result, paths = _study("slip-demo", out, progress=update)
    s = result.summary
    say(f"SLIP demo (Fig. 5 schedule on the robot-scale SLIP): {s['steps_completed']} steps, "
        f"max apex error {s['max_abs_height_error_m']:.2e} m / "
        f"{s['max_abs_speed_error_m_per_s']:.2e} m/s")  # fmt: skip
    _list(paths, say)

    tr = study("biped-transient")
    tcfg = tr.config()
    with bar(tcfg.steps, "biped transient (Fig. 5)") as update:
        brun = tr.run(progress=update)
    bpaths = biped_run.write(brun, out, stem=tr.stem, animate=out / f"{tr.stem}.gif")
    b = brun.summary
    status = f"fell ({b['failure_message']})" if b["fell"] else "no fall"
    say(f"Biped, Fig. 5 transient with trunk control: {b['steps_completed']} steps, {status}, "
        f"COM tracking RMS {b['com_tracking_rms_m']:.2e} m, real-time factor "
        f"{b['real_time_factor']:.2f}")  # fmt: skip
    _list(bpaths, say)

    cmp, cpaths = _study("trunk-on-off", out)
    off = cmp.summary["trunk_control_off"]
    say(f"Biped at 2 m/s, trunk control on vs off: without it |pitch| > 30 deg after "
        f"{off['steps_before_pitch_30deg']} strides (COM tracking RMS "
        f"{off['com_tracking_rms_m']:.2e} m)")  # fmt: skip
    _list(cpaths, say)

    say("BID 3D point-mass running (Englsberger et al.): joystick and push-y scenarios")
    for name in ("joystick", "push-y"):
        _, p = _study(name, out)
        say(f"  BID {name}: {p['figure']}, {p['summary']}")
    return result.run.failure is None


def _study(name: str, out: Path, **kwargs):
    """Run a registered study at its full setting and write its figure and summary."""
    st = study(name)
    res = st.run(**kwargs)
    return res, write_outputs(st.load().plot(res), res.summary, out, st.stem)


def _list(paths: dict, say: Callable[[str], None]) -> None:
    for kind, path in paths.items():
        say(f"  {kind}: {path}")

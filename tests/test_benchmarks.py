"""Every benchmark runs to the end on tiny sizes (``--smoke``), so that none can rot.

Each ``benchmarks/bench_*.py`` runs as ``__main__`` in this process (on the runlab sources
it imports, already compiled: no interpreter start or import per benchmark), and must exit
0 and print its ratios (:data:`PRINTS`: lines it prints only once it has measured them).
A new benchmark fails here until it takes ``--smoke`` and is listed in :data:`PRINTS`. The
figures themselves are not checked: they are measurements, and tiny sizes make them noisy.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import runpy
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BENCHMARKS = ROOT / "benchmarks"
SCRIPTS = sorted(p.name for p in BENCHMARKS.glob("bench_*.py"))

#: What each benchmark prints once it has measured its figures.
PRINTS = {
    "bench_animate.py": ("speed-up per simulated second:",),
    "bench_bid.py": ("compiled kernel: median", "closed loop at 1 ms, compiled loop:"),
    "bench_biped.py": ("compiled / Python reference path:", "compiled tick, stance:",
                       "where the Python reference path's time goes"),
    "bench_coldstart.py": ("runlab --help",),
    "bench_fast_path.py": ("holds", "biped tick / plant step", "MuJoCo loop overhead"),
    "bench_mujoco.py": ("overhead / mj_step =",),
    "bench_slip.py": ("speed-up (reference / runlab)", "unreachable targets: median"),
    "bench_templates.py": ("TSLIP / SLIP time ratio:",),
    "bench_world.py": ("x the compiled loop)", "stepping-stone course"),
}  # fmt: skip

#: The ratios of issue 22 that ``bench_fast_path.py`` must report (a part of each name).
FAST_PATH_RATIOS = ("noise", "delay", "model error", "push", "TSLIP-VPPC", "tick",
                    "MuJoCo", "observer", "terrain, known", "terrain, unknown",
                    "stepping stones", "leg limits")  # fmt: skip

def run_smoke(name: str, *extra: str) -> str:
    """Run ``benchmarks/name --smoke`` as its own ``__main__``, in this process (the sources
    under test, already imported and compiled), and return what it printed. The process's
    CPU affinity, which a benchmark may pin, is restored."""
    out = io.StringIO()
    argv = sys.argv
    cpus = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    sys.argv = [str(BENCHMARKS / name), "--smoke", *extra]
    sys.path.insert(0, str(BENCHMARKS))  # as for a script: its siblings import
    code = 0
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
            runpy.run_path(str(BENCHMARKS / name), run_name="__main__")
    except SystemExit as done:
        code = done.code or 0
    finally:
        sys.argv = argv
        sys.path.remove(str(BENCHMARKS))
        if cpus is not None:
            os.sched_setaffinity(0, cpus)
    text = out.getvalue()
    assert code == 0, f"{name} --smoke exited {code}:\n{text[-3000:]}"
    return text


def test_every_benchmark_has_a_smoke_mode() -> None:
    unlisted = sorted(set(SCRIPTS) - set(PRINTS))
    assert not unlisted, f"list {unlisted} in PRINTS (what each prints once it has measured)"
    assert not sorted(set(PRINTS) - set(SCRIPTS)), "PRINTS names a benchmark that is gone"
    no_smoke = [n for n in SCRIPTS if "--smoke" not in (BENCHMARKS / n).read_text()]
    assert not no_smoke, f"{no_smoke} take no --smoke flag"


@pytest.mark.parametrize("name", [n for n in SCRIPTS if n != "bench_fast_path.py"])
def test_benchmark_smoke(name: str) -> None:
    out = run_smoke(name)
    missing = [m for m in PRINTS.get(name, ()) if m not in out]
    assert not missing, f"{name} did not print {missing}:\n{out[-3000:]}"


def test_fast_path_smoke_reports_every_ratio(tmp_path: Path) -> None:
    out = run_smoke("bench_fast_path.py", "--json", str(tmp_path / "ratios.json"))
    missing = [m for m in PRINTS["bench_fast_path.py"] if m not in out]
    assert not missing, f"bench_fast_path.py did not print {missing}:\n{out[-3000:]}"
    ratios = json.loads((tmp_path / "ratios.json").read_text())["ratios"]
    names = [r["name"] for r in ratios]
    for part in FAST_PATH_RATIOS:
        assert any(part in n for n in names), f"no ratio on {part!r} in {names}"
    for r in ratios:
        assert math.isfinite(r["value"]) and r["value"] > 0, r
        assert r["name"] in out and isinstance(r["holds"], bool), r

"""Cold-start times: the first runs in a copy of the sources with no compiled cache.

Run with ``.venv/bin/python benchmarks/bench_coldstart.py [--demo | --smoke]``. Copies
``src/`` into a temporary folder (numba caches its compiled kernels next to the sources, so
the copy starts cold), then times each command twice in fresh processes: cold, then with the
cache the first run filled. ``--demo`` adds ``runlab demo`` (the main job of ``make run``,
about a minute and a half cold on a 2-core machine); ``--smoke`` times ``runlab --help`` only
(no kernel to compile, for ``tests/test_benchmarks.py``). Prints seconds; asserts nothing.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def timed(cmd: list[str], env: dict, cwd: str) -> float:
    t0 = time.perf_counter()
    done = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if done.returncode not in (0, 1):
        sys.stderr.write(done.stderr[-2000:])
        raise SystemExit(f"{' '.join(cmd)} exited {done.returncode}")
    return wall


def main(demo: bool = False, smoke: bool = False) -> None:
    """Print cold and warm times of each command (``demo``: and ``runlab demo``; ``smoke``:
    ``runlab --help`` only)."""
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "src"
        shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("__pycache__"))
        env = {**os.environ, "PYTHONPATH": str(src), "TERM": "dumb"}
        env.pop("NUMBA_CACHE_DIR", None)
        runlab = [sys.executable, "-c", "import sys; from runlab.cli import main; "
                  "raise SystemExit(main(sys.argv[1:]))"]  # fmt: skip
        cases = [
            ("runlab --help", ["--help"]),
            ("runlab biped run --steps 2", ["biped", "run", "--steps", "2", "--out", tmp]),
            ("runlab bid run --scenario accelerate",
             ["bid", "run", "--scenario", "accelerate", "--out", tmp]),
            ("runlab slip run --steps 3", ["slip", "run", "--steps", "3", "--no-plot",
                                           "--out", tmp]),
        ]  # fmt: skip
        if demo:
            cases.append(("runlab demo (make run)", ["demo", "--out", tmp]))
        if smoke:
            cases = cases[:1]
        print(f"# cold start in a fresh copy of src/ ({os.cpu_count()} cores)")
        print(f"{'command':40s} {'cold [s]':>9s} {'warm [s]':>9s}")
        for name, args in cases:
            cold = timed(runlab + args, env, tmp)
            warm = timed(runlab + args, env, tmp)
            print(f"{name:40s} {cold:9.2f} {warm:9.2f}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--demo", action="store_true", help="also time runlab demo (make run)")
    ap.add_argument("--smoke", action="store_true", help="runlab --help only (seconds)")
    args = ap.parse_args()
    main(args.demo, args.smoke)

"""Check that a change kept every number: run the reference studies and compare their JSON.

Usage::

    python tools/equality.py capture DIR [--jobs N]   # run the studies, write DIR/*.json
    python tools/equality.py compare BASE NEW         # compare two capture folders

The studies are those the architecture issue names: ``runlab demo``, ``runlab biped sweep``
(the default grid), every ``runlab bid run --scenario ...`` and ``runlab bid max-down-force``.
They run through the installed ``runlab`` command, so a capture of an older commit is
``PYTHONPATH=<old checkout>/src python tools/equality.py capture DIR``.

Keys that hold timings (wall time, real-time factor) are left out of the comparison, and so
are keys that only the new summaries have (later features add keys). Every other number must
be equal; ``--tol`` (default 0) allows a relative difference, for a change
that has to reorder a floating-point formula (the issue's bound is 1e-12).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

SCENARIOS = ("accelerate", "cmp-deviation", "joystick", "lateral-10kN", "push-x", "push-y",
             "push-z", "speeds")  # fmt: skip
TIMING_KEYS = {"wall_time_s", "real_time_factor"}


def _runlab(*args: str, out: Path) -> None:
    cmd = [sys.executable, "-c", "from runlab.cli import main; raise SystemExit(main())", *args,
           "--out", str(out)]  # fmt: skip
    print("+ runlab", " ".join(cmd[3:]), flush=True)
    env = {**os.environ, "TERM": "dumb"}
    done = subprocess.run(cmd, env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True)
    if done.returncode not in (0, 1):
        sys.stderr.write(done.stderr)
        raise SystemExit(f"runlab {' '.join(args)} exited {done.returncode}")


def capture(folder: Path, jobs: int) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    _runlab("demo", out=folder / "demo")
    _runlab("biped", "sweep", "--jobs", str(jobs), out=folder / "sweep")
    for name in SCENARIOS:
        _runlab("bid", "run", "--scenario", name, out=folder / "bid")
    _runlab("bid", "max-down-force", out=folder / "bid")


def _walk(a, b, path: str, tol: float, diffs: list[str]) -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in TIMING_KEYS:
                continue
            if k not in a:  # a key that a later change added: no number of the base moved
                continue
            if k not in b:
                diffs.append(f"{path}.{k}: only in base")
                continue
            _walk(a[k], b[k], f"{path}.{k}", tol, diffs)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            diffs.append(f"{path}: length {len(a)} != {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _walk(x, y, f"{path}[{i}]", tol, diffs)
    elif isinstance(a, bool) or isinstance(b, bool) or not isinstance(a, int | float) or not (
        isinstance(b, int | float)
    ):
        if a != b:
            diffs.append(f"{path}: {a!r} != {b!r}")
    elif a != b and not (math.isnan(a) and math.isnan(b)):
        rel = abs(a - b) / max(abs(a), abs(b), 1e-300)
        if rel > tol:
            diffs.append(f"{path}: {a!r} != {b!r} (relative {rel:.3g})")


def compare(base: Path, new: Path, tol: float) -> int:
    files = sorted(p.relative_to(base) for p in base.rglob("*.json"))
    if not files:
        raise SystemExit(f"no JSON summaries under {base}")
    bad = 0
    for rel in files:
        other = new / rel
        if not other.exists():
            print(f"MISSING {rel}")
            bad += 1
            continue
        diffs: list[str] = []
        _walk(json.loads((base / rel).read_text()), json.loads(other.read_text()), "", tol,
              diffs)  # fmt: skip
        print(f"{'same' if not diffs else 'DIFFERENT'}  {rel}")
        for d in diffs[:20]:
            print(f"    {d}")
        if len(diffs) > 20:
            print(f"    ... {len(diffs) - 20} more")
        bad += bool(diffs)
    print(f"{len(files) - bad} of {len(files)} summaries equal (timings left out, tol {tol:g})")
    return 1 if bad else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("capture")
    c.add_argument("folder", type=Path)
    c.add_argument("--jobs", type=int, default=2)
    k = sub.add_parser("compare")
    k.add_argument("base", type=Path)
    k.add_argument("new", type=Path)
    k.add_argument("--tol", type=float, default=0.0)
    args = ap.parse_args()
    if args.cmd == "capture":
        capture(args.folder, args.jobs)
        return 0
    return compare(args.base, args.new, args.tol)


if __name__ == "__main__":
    raise SystemExit(main())

"""The layers of DESIGN.md hold: no import cycles, nothing lower imports anything higher."""

from __future__ import annotations

import ast
from pathlib import Path

import runlab

SRC = Path(runlab.__file__).parent


def _modules() -> dict[str, Path]:
    out = {}
    for path in SRC.rglob("*.py"):
        parts = ["runlab", *path.relative_to(SRC).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """runlab modules imported anywhere in the file (functions included)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            subs = [f"{node.module}.{a.name}" for a in node.names]
            # ``from pkg import module`` depends on the module, ``from pkg import name`` on pkg.
            names = [n if n in MODULES else node.module for n in subs]
        else:
            continue
        found.update(n for n in names if n in MODULES and n != name)
    return found


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _reaches(start: str, goal: str) -> bool:
    seen, todo = set(), [start]
    while todo:
        m = todo.pop()
        for nxt in GRAPH[m]:
            if nxt == goal:
                return True
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return False


def test_no_import_cycles():
    # A package __init__ that re-exports its submodules is not a cycle with them.
    cycles = [(a, b) for a in GRAPH for b in GRAPH[a]
              if not b.startswith(a + ".") and not a.startswith(b + ".") and _reaches(b, a)]
    assert not cycles, cycles


def _rank(name: str) -> int:
    parts = name.split(".")
    top = parts[1] if len(parts) > 1 else ""
    # tslip sits on slip: it shares its integrator options, Hermite interpolant and (as the
    # dead-beat's first guess) its dead-beat.
    ranks = {"errors": 0, "parameters": 0, "units": 0, "_jit": 0, "hybrid": 1, "slip": 2,
             "tslip": 3, "biped": 4, "bid": 4, "experiments": 5, "sweep": 6, "viz": 6, "warmup": 6,
             "reproduce": 7, "cli": 8}
    return ranks.get(top, 0)


def test_lower_layers_never_import_higher_ones():
    bad = []
    for a, deps in GRAPH.items():
        for b in deps:
            if a.startswith("runlab.experiments") and b.startswith(("runlab.viz", "runlab.sweep")):
                continue  # an experiment's plot() draws with viz; a study may sweep
            if _rank(b) > _rank(a) and a != "runlab":
                bad.append((a, b))
    assert not bad, bad


def test_controllers_do_not_import_simulators():
    for ctrl, sims in (("runlab.biped.controller", ("runlab.biped.simulate", "runlab.biped.run")),
                       ("runlab.biped.planners", ("runlab.biped.simulate", "runlab.biped.run")),
                       ("runlab.bid.controller", ("runlab.bid.simulate",))):  # fmt: skip
        for sim in sims:
            assert not _reaches(ctrl, sim), (ctrl, sim)

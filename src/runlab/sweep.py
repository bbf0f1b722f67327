"""Run any experiment over a grid of configs, in this process or in worker processes.

An experiment is a module with ``run(config) -> result`` whose result has a JSON-ready
``summary``; :func:`sweep` runs it for every config and returns the summaries in grid order,
whatever the number of workers (each point is deterministic and independent).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from types import ModuleType
from typing import Any

from runlab.errors import InvalidParameter


def _point(job: tuple[str, Any]) -> dict:
    module, config = job
    return importlib.import_module(module).run(config).summary


def sweep(experiment: ModuleType | str, configs: Sequence[Any], *, jobs: int = 1,
          progress: Callable[[int], None] | None = None) -> list[dict]:  # fmt: skip
    """The summaries of ``experiment.run(config)`` for each config, in order.

    Parameters
    ----------
    experiment
        The experiment module, or its import name.
    configs
        One config per grid point (validated by their own dataclasses).
    jobs
        Worker processes; 1 runs in this process.
    progress
        Called with the number of finished points.
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InvalidParameter("jobs", jobs, "an integer >= 1")
    name = experiment if isinstance(experiment, str) else experiment.__name__
    work = [(name, c) for c in configs]
    out: list[dict] = []
    if jobs == 1:
        for item in work:
            out.append(_point(item))
            if progress is not None:
                progress(len(out))
        return out
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for summary in pool.map(_point, work):
            out.append(summary)
            if progress is not None:
                progress(len(out))
    return out

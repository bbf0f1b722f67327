"""One sweep point of the report: run a registered experiment and draw its figures.

This is the experiment module that :func:`runlab.sweep.run_grid` runs for
``runlab reproduce``: :func:`run` takes a :class:`PointConfig` and returns a result whose
``summary`` is ``{"summary": <the experiment's summary>, "figures": [file names]}``. The
figures are written where the worker runs, into ``figure_dir``, so a Dask worker needs the
same file system as the client (the report's folder).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from runlab.experiments.result import Result


@dataclass(frozen=True)
class PointConfig:
    """A registered experiment's config, and where to draw its figures.

    Attributes
    ----------
    experiment : str
        Registry name (:data:`runlab.experiments.registry.STUDIES`).
    config : Any
        The experiment's config.
    figure_dir : str
        Folder of the figures; empty: draw none.
    stem : str
        File stem of the figures (``<stem>.png`` or ``<stem>_<name>.png``).
    """

    experiment: str
    config: Any
    figure_dir: str = ""
    stem: str = ""


def run(point: PointConfig) -> Result:
    """Run the point; write its figures when ``figure_dir`` is set."""
    from runlab.experiments.registry import study

    mod = study(point.experiment).load()
    res = mod.run(point.config)
    figures: list[str] = []
    if point.figure_dir:
        from runlab.viz.style import save

        figs = mod.plot(res)
        items = figs.items() if isinstance(figs, dict) else [("", figs)]
        for name, fig in items:
            file = f"{point.stem}_{name}.png" if name else f"{point.stem}.png"
            save(fig, Path(point.figure_dir) / file)
            figures.append(file)
    return Result(point, None, {"summary": res.summary, "figures": figures})

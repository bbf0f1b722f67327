"""``runlab reproduce``: every study of both papers through the sweep engine, into one report.

:func:`reproduce` expands the studies (:data:`STUDIES`) into sweep points
(:mod:`runlab.reproduce.point`), runs them with :func:`runlab.sweep.run_grid` (a local
process pool, or a Dask cluster), judges each study from its points' summaries and writes
``OUT/report/index.html`` and ``OUT/report/summary.json`` (:mod:`runlab.reproduce.report`).
The results store is ``OUT/store``; with ``resume`` a finished point is read, not rerun.
"""

from __future__ import annotations

import os
import re
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from runlab.errors import InvalidParameter
from runlab.reproduce import studies_beyond, studies_hardware, studies_s1, studies_s2
from runlab.reproduce.point import PointConfig, rerun_call
from runlab.reproduce.study import Part, ReportStudy, Verdict

#: Every study of the report, in its order.
STUDIES: tuple[ReportStudy, ...] = (studies_s1.STUDIES + studies_hardware.STUDIES
                                     + studies_s2.STUDIES + studies_beyond.STUDIES)
#: Their names (``data-study``).
NAMES: tuple[str, ...] = tuple(s.name for s in STUDIES)
POINT_MODULE = "runlab.reproduce.point"


@dataclass
class StudyOutcome:
    """A judged study: its verdict, figures (file names in the report folder), the
    configs of its points and the wall time of its points [s]."""

    study: ReportStudy
    verdict: Verdict
    figures: list[str] = field(default_factory=list)
    configs: dict[str, str] = field(default_factory=dict)
    cached: int = 0
    points: int = 0


@dataclass
class Report:
    """What :func:`reproduce` wrote and found."""

    outcomes: list[StudyOutcome]
    index: Path
    summary: Path
    seconds: float
    fast: bool

    def count(self, status: str, kind: str | None = None) -> int:
        """Studies with ``status`` (of ``kind``, when given)."""
        return sum(o.verdict.status == status and kind in (None, o.study.kind)
                   for o in self.outcomes)  # fmt: skip

    def counts(self) -> dict:
        """Studies per kind and status (:func:`runlab.reproduce.report.counts`)."""
        from runlab.reproduce.report import counts

        return counts(self.outcomes)


def select(only: Sequence[str] | None) -> list[ReportStudy]:
    """The studies named in ``only`` (all when empty), in report order."""
    if not only:
        return list(STUDIES)
    bad = [n for n in only if n not in NAMES]
    if bad:
        raise InvalidParameter("--only", bad[0], "one of " + ", ".join(NAMES))
    return [s for s in STUDIES if s.name in set(only)]


def _stem(study: str, label: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", f"{study}-{label}")


def _points(studies: list[ReportStudy], fast: bool,
            report_dir: Path) -> list[tuple[ReportStudy, Part, PointConfig]]:  # fmt: skip
    out = []
    for st in studies:
        parts = st.parts(fast)
        labels = [p.label for p in parts]
        if len(set(labels)) != len(labels):
            raise ValueError(f"study {st.name} has repeated part labels")
        for p in parts:
            out.append((st, p, PointConfig(p.experiment, p.config,
                                           str(report_dir) if p.figure else "",
                                           _stem(st.name, p.label), tuple(p.only))))
    return out


def _drop_stale(store: Path, keys: list[str], report_dir: Path) -> None:
    """Remove stored points whose figures are gone, so that a resume redraws them."""
    from runlab.sweep import _read

    for key in keys:
        rec = _read(store, key)
        figs = (rec.get("summary") or {}).get("figures", []) if rec else []
        if any(not (report_dir / f).is_file() for f in figs):
            (store / f"{key}.json").unlink(missing_ok=True)


def reproduce(out: str | Path, *, fast: bool = False, only: Sequence[str] | None = None,
              scheduler: Any = None, resume: bool = False, jobs: int | None = None,
              progress: Callable[[int], None] | None = None,
              on_total: Callable[[int], None] | None = None) -> Report:  # fmt: skip
    """Run the studies and write the report.

    Parameters
    ----------
    out
        Output folder: the report goes to ``out/report``, the results store to
        ``out/store``.
    fast
        Shorter settings (smaller grids, fewer seeds); the studies that are cheap at their
        full setting run in full.
    only
        Study names (:data:`NAMES`); empty: every study.
    scheduler
        A Dask scheduler address ``tcp://HOST:PORT`` (or a ``distributed.Client``); the
        workers must see ``out`` at the same path.
    resume
        Read the points already in the store.
    jobs
        Local worker processes (default: the CPU count); ignored with ``scheduler``.
    progress, on_total
        ``progress(n)`` after each finished point; ``on_total(N)`` once, with the number of
        points, before any runs.
    """
    from runlab.reproduce.report import write_report
    from runlab.sweep import point_key, run_grid

    t0 = time.perf_counter()
    studies = select(only)
    jobs = jobs if jobs is not None else max(1, min(os.cpu_count() or 1, 8))
    out = Path(out)
    report_dir, store = out / "report", out / "store"
    report_dir.mkdir(parents=True, exist_ok=True)
    points = _points(studies, fast, report_dir.resolve())  # workers may run elsewhere
    configs = [pc for _, _, pc in points]
    if resume:
        _drop_stale(store, [point_key(POINT_MODULE, c) for c in configs], report_dir)
    if on_total is not None:
        on_total(len(configs))
    results = run_grid(POINT_MODULE, configs, jobs=jobs, store=store, resume=resume,
                       scheduler=scheduler, progress=progress)  # fmt: skip
    outcomes = []
    for st in studies:
        mine = [(p, pc, r) for (s, p, pc), r in zip(points, results, strict=True) if s is st]
        outcomes.append(_judge(st, mine, fast, report_dir))
    seconds = time.perf_counter() - t0
    index, summary = write_report(outcomes, report_dir, seconds=seconds, fast=fast)
    return Report(outcomes, index, summary, seconds, fast)


def _judge(st: ReportStudy, mine: list, fast: bool, report_dir: Path) -> StudyOutcome:
    configs = {p.label: rerun_call(p.experiment, p.config) for p, _, _ in mine}
    cached = sum(r.cached for _, _, r in mine)
    failed = [(p, r) for p, _, r in mine if r.status != "ok"]
    if failed:
        p, r = failed[0]
        why = (f"{len(failed)} of {len(mine)} points failed; {p.label}: "
               f"{r.error['type']}: {r.error['message']}")  # fmt: skip
        return StudyOutcome(st, Verdict(missing=why), [], configs, cached, len(mine))
    summaries = {p.label: r.summary["summary"] for p, _, r in mine}
    figures = [f for _, _, r in mine for f in r.summary["figures"]]
    try:
        if st.draw is not None:
            from runlab.viz.style import save

            drawn = st.draw(summaries, fast)
            items = drawn.items() if isinstance(drawn, dict) else [("", drawn)]
            own = []
            for name, fig in items:
                file = f"{st.name}_{name}.png" if name else f"{st.name}.png"
                save(fig, report_dir / file)
                own.append(file)
            figures = own + figures
        verdict = st.judge(summaries, fast)
        kinds = {c.kind for c in verdict.claims}
        if kinds != {st.kind}:
            raise ValueError(f"study {st.name} is a {st.kind} study but judged claims of kind "
                             f"{sorted(kinds)}")  # fmt: skip
    except Exception as err:  # a bug in a judge: the study is missing, the report still written
        tb = traceback.format_exc(limit=3).strip().splitlines()[-1]
        verdict = Verdict(missing=f"the report could not judge it ({type(err).__name__}: "
                                  f"{err}; {tb})")  # fmt: skip
    return StudyOutcome(st, verdict, figures, configs, cached, len(mine))

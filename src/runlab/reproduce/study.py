"""What one study of the report is: its sweep points, the paper's words and a verdict.

A :class:`ReportStudy` names the paper's figure, quotes its caption and claim, and lists
its :class:`Part` objects, the sweep points (a registered experiment and a config). Once
the points have run, its ``judge`` turns their summaries into a :class:`Verdict`: runlab's
numbers beside the paper's, a status and the reason.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

#: The statuses a study can have (``data-status`` in the report).
STATUSES = ("reproduced", "differs", "missing")


@dataclass(frozen=True)
class Part:
    """One sweep point of a study.

    Attributes
    ----------
    label : str
        Its name inside the study (``"momentum-0.5kg"``).
    experiment : str
        Name of a registered experiment (:mod:`runlab.experiments.registry`).
    config : Any
        The experiment's config.
    figure : bool
        Draw the experiment's own figure(s) in the worker.
    """

    label: str
    experiment: str
    config: Any
    figure: bool = False


@dataclass(frozen=True)
class Number:
    """One compared quantity: runlab's value beside the paper's (``None``: not stated)."""

    label: str
    runlab: Any
    paper: Any = None
    unit: str = ""

    def as_dict(self) -> dict:
        return {"label": self.label, "runlab": self.runlab, "paper": self.paper,
                "unit": self.unit}  # fmt: skip


@dataclass(frozen=True)
class Verdict:
    """A study's outcome.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`.
    why : str
        The reason, in a sentence or two.
    numbers : dict
        ``key -> Number``.
    table : dict or None
        ``{"title", "columns", "rows"}``: a table of readings or cells.
    headline : str
        The finding in a few words, with its numbers (the report's overview table).
    """

    status: str
    why: str
    numbers: dict[str, Number] = field(default_factory=dict)
    table: dict | None = None
    headline: str = ""

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES}, got {self.status!r}")


@dataclass(frozen=True)
class ReportStudy:
    """One section of the report.

    Attributes
    ----------
    name : str
        The section's ``data-study`` name (``"s1-fig4"``).
    paper : str
        ``"Secer & Cinar"`` or ``"Englsberger et al."``.
    figure : str
        Where in the paper (``"Fig. 4"``, ``"Sec. IV"``), or "beyond the paper".
    caption : str
        The paper's caption, quoted.
    claim : str
        The paper's claim, quoted briefly.
    parts : callable
        ``fast -> [Part, ...]``.
    judge : callable
        ``({label: summary}, fast) -> Verdict``.
    draw : callable or None
        ``({label: summary}, fast) -> figure``: a figure drawn from the summaries (in this
        process), for studies split over several points.
    """

    name: str
    paper: str
    figure: str
    caption: str
    claim: str
    parts: Callable[[bool], list[Part]]
    judge: Callable[[dict[str, dict], bool], Verdict]
    draw: Callable[[dict[str, dict], bool], Any] | None = None


def fmt(value: Any, digits: int = 3) -> str:
    """A number for the report: ``digits`` significant figures, or the value as text."""
    if isinstance(value, bool) or value is None:
        return "-" if value is None else ("yes" if value else "no")
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return str(value)

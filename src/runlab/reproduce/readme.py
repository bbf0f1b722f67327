"""The README's results, written once: generated from a full run's ``summary.json``, and
checked against it.

- :func:`readme_block` is the Markdown between the README's ``<!-- results:begin -->`` and
  ``<!-- results:end -->`` markers: the overview of every study and the tables the README
  shows (:data:`README_TABLES`). ``python tools/readme_results.py RUN_DIR`` writes it, with
  ``docs/results.md`` and ``docs/results/summary.json``, from the run in ``RUN_DIR``.
- :func:`stray_numbers` lists the numbers of a Markdown text that a summary does not give:
  the test of the README runs it, so a number typed by hand that no full run gave fails.

What counts as a number (:func:`text_numbers`): a figure in prose or in a table. Code
(fenced blocks and inline code spans), link targets, HTML comments and references (``Fig.
4``, ``Eq. 27``, ``Sec. IV``, ``issue 14``, ``S1``) are not results and are left out.
"""

from __future__ import annotations

import math
import re
from typing import Any

BEGIN, END = "<!-- results:begin -->", "<!-- results:end -->"
#: ``study -> table titles (prefixes)`` that the README shows beside the overview.
README_TABLES = {
    "s1-fig5": ("The 50-step transient under each reading", "Less postural deviation?"),
    "s1-hardware": ("Survivors",),
    "s2-stepping-stones": ("Courses crossed",),
}

_CODE_BLOCK = re.compile(r"^```.*?^```", re.S | re.M)
_INLINE = re.compile(r"`[^`\n]*`")
_COMMENT = re.compile(r"<!--.*?-->", re.S)
_LINK = re.compile(r"\]\([^)]*\)")
_REFERENCE = re.compile(
    r"\b(?:[Ff]igs?\.|[Ee]qs?\.|[Ss]ecs?\.|[Ss]ections?|[Ii]ssues?|[Tt]able|[Aa]ppendix|"
    r"[Ss]top)\s*[\dIVX]+(?:\s*(?:[-,]|and|to)\s*[\dIVX]+\b)*")
_NUMBER = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)(?![\w]|\.\d|-[A-Za-z])")
_ANY_NUMBER = re.compile(r"\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


def _md(x: Any) -> str:
    return str(x).replace("|", "\\|").replace("\n", " ")


def readme_block(data: dict) -> str:
    """The README's results section (between :data:`BEGIN` and :data:`END`) from a
    ``summary.json``."""
    head = data["runlab"]
    lines = [
        BEGIN,
        f"From the last full run (`runlab reproduce`, commit `{head['commit']}`, "
        f"`{head['date']}`; every number below is generated from its `summary.json`, "
        f"`docs/results/summary.json`, by `tools/readme_results.py`).",
        "",
        "| study | where | kind | status | finding |",
        "| --- | --- | --- | --- | --- |",
    ]
    for s in data["studies"]:
        kind = "paper claim" if s["kind"] == "paper-claim" else "runlab target"
        lines.append(f"| `{s['name']}` | {s['paper']}, {_md(s['figure'])} | {kind} | "
                     f"{s['status']} | {_md(s['headline'] or s['why'])} |")
    by = {s["name"]: s for s in data["studies"]}
    for name, titles in README_TABLES.items():
        s = by.get(name)
        if s is None:
            continue
        for t in s["tables"]:
            if not any(t["title"].startswith(x) for x in titles):
                continue
            lines += ["", f"`{name}`: {t['title']}", "",
                      "| " + " | ".join(_md(c) for c in t["columns"]) + " |",
                      "|" + " --- |" * len(t["columns"])]
            lines += ["| " + " | ".join(_md(c) for c in row) + " |" for row in t["rows"]]
    lines.append(END)
    return "\n".join(lines)


def replace_block(text: str, block: str) -> str:
    """``text`` with its results block replaced by ``block``."""
    i, j = text.find(BEGIN), text.find(END)
    if i < 0 or j < i:
        raise ValueError(f"no {BEGIN} ... {END} block in the text")
    return text[:i] + block + text[j + len(END):]


def _walk(x: Any, out: list[float]) -> None:
    if isinstance(x, bool) or x is None:
        return
    if isinstance(x, int | float):
        if math.isfinite(x):
            out.append(float(x))
    elif isinstance(x, str):
        out.extend(float(m) for m in _ANY_NUMBER.findall(x))
    elif isinstance(x, dict):
        for k, v in x.items():
            _walk(k, out)
            _walk(v, out)
    elif isinstance(x, list | tuple):
        for v in x:
            _walk(v, out)


def number_pool(data: dict) -> list[float]:
    """Every number a summary gives: its values and the numbers inside its strings."""
    out: list[float] = []
    _walk(data, out)
    return out


def prose(text: str) -> str:
    """``text`` without code, comments, link targets and references (what is not a result)."""
    for pattern in (_CODE_BLOCK, _COMMENT, _INLINE, _LINK, _REFERENCE):
        text = pattern.sub(" ", text)
    return text


def text_numbers(text: str) -> list[str]:
    """The numbers written in the prose and tables of a Markdown ``text``, as written."""
    return _NUMBER.findall(prose(text))


def _given(token: str, pool: list[float]) -> bool:
    x = float(token)
    mant, _, exp = token.lower().partition("e")
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    half = 0.5 * 10.0 ** (-decimals) * (10.0 ** int(exp) if exp else 1.0)
    return any(abs(abs(p) - x) <= half * (1 + 1e-9) for p in pool)


def stray_numbers(text: str, data: dict) -> list[str]:
    """The numbers of ``text`` (:func:`text_numbers`) that no number of ``data`` gives at
    the precision written (``0.34`` is given by ``0.343``, not by ``0.35``)."""
    pool = number_pool(data)
    return [t for t in text_numbers(text) if not _given(t, pool)]

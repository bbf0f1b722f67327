"""The report's files: ``index.html`` (static, no server, no CDN, images by relative path)
and ``summary.json``.

Each study is a ``<section data-study="NAME" data-status="reproduced|differs|missing">``
with its figure(s), the paper's caption and claim, runlab's numbers beside the paper's, the
status with its reason and the configs of its points. A table at the top has one row per
study. The page embeds its ``summary.json`` as a JSON script block.
"""

from __future__ import annotations

import datetime as _dt
import json
import math
import os
import platform
import subprocess
from html import escape
from pathlib import Path
from typing import Any

from runlab.reproduce.study import fmt

_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:0 auto;
max-width:1100px;padding:1.5rem;color:#1d2330;line-height:1.45}
h1{margin-bottom:.2rem}header p{margin:.2rem 0;color:#556}
table{border-collapse:collapse;margin:.6rem 0;font-size:.92rem}
th,td{border:1px solid #d5d9e0;padding:.3rem .55rem;text-align:left;vertical-align:top}
th{background:#f1f3f7}
.status{font-weight:600;padding:.1rem .45rem;border-radius:.3rem;white-space:nowrap}
.reproduced{background:#d8f3dc;color:#1b5e20}.differs{background:#fff3cd;color:#7a5200}
.missing{background:#f8d7da;color:#7f1d1d}
section{border-top:2px solid #e3e6ec;margin-top:1.6rem;padding-top:.6rem}
blockquote{margin:.4rem 0 .4rem 1rem;padding-left:.8rem;border-left:3px solid #c9ced8;
color:#3b4252}
img{max-width:100%;height:auto;border:1px solid #e3e6ec;margin:.4rem 0}
pre{white-space:pre-wrap;word-break:break-word;font-size:.78rem;background:#f7f8fa;
padding:.5rem}
"""


def git_commit() -> str:
    """The commit of the runlab checkout (``+dirty`` with uncommitted changes), or
    ``"unknown"`` outside a git checkout."""
    here = Path(__file__).resolve().parent
    try:
        head = subprocess.run(["git", "-C", str(here), "rev-parse", "--short=12", "HEAD"],
                              capture_output=True, text=True, timeout=10, check=True)
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain",
                                "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def provenance(seconds: float, fast: bool, points: int = 0, cached: int = 0) -> dict:
    """Version, commit, machine, date (UTC), total time of the run and its points (how
    many were read from the store)."""
    from runlab import __version__

    return {
        "version": __version__, "commit": git_commit(),
        "machine": f"{platform.node()}: {platform.platform()}, {os.cpu_count()} CPUs, "
                   f"Python {platform.python_version()}",
        "date": _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC"),
        "total_time_s": round(seconds, 1), "mode": "fast" if fast else "full",
        "points": points, "points_from_store": cached,
    }  # fmt: skip


def _clean(x: Any) -> Any:
    """JSON-safe: non-finite floats become None (strict JSON has no NaN)."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    return x


def summary_dict(outcomes: list, head: dict) -> dict:
    """The content of ``summary.json``."""
    studies = []
    for o in outcomes:
        st, v = o.study, o.verdict
        studies.append({
            "name": st.name, "paper": st.paper, "figure": st.figure, "status": v.status,
            "why": v.why, "headline": v.headline, "figures": list(o.figures),
            "numbers": {k: n.as_dict() for k, n in v.numbers.items()},
            "table": v.table, "configs": o.configs, "points": o.points,
            "points_from_store": o.cached,
        })  # fmt: skip
    return _clean({"runlab": head, "studies": studies})


def _value(x: Any) -> str:
    return escape(fmt(x, 4))


def _section(o) -> str:
    st, v = o.study, o.verdict
    out = [f'<section id="{escape(st.name)}" data-study="{escape(st.name)}" '
           f'data-status="{v.status}">',
           f"<h2>{escape(st.name)} <small>({escape(st.paper)}, "
           f"{escape(st.figure)})</small></h2>",
           f'<p><span class="status {v.status}">{v.status}</span> {escape(v.why)}</p>',
           f"<p><b>Caption:</b></p><blockquote>{escape(st.caption)}</blockquote>",
           f"<p><b>Claim:</b></p><blockquote>{escape(st.claim)}</blockquote>"]
    for f in o.figures:
        out.append(f'<img src="{escape(f)}" alt="{escape(st.name)}: {escape(f)}">')
    if v.numbers:
        out.append("<table class=\"numbers\"><thead><tr><th>quantity</th><th>runlab</th>"
                   "<th>paper</th><th>unit</th></tr></thead><tbody>")
        for n in v.numbers.values():
            out.append(f"<tr><td>{escape(n.label)}</td><td>{_value(n.runlab)}</td>"
                       f"<td>{_value(n.paper)}</td><td>{escape(n.unit)}</td></tr>")
        out.append("</tbody></table>")
    if v.table:
        t = v.table
        out.append(f"<p><b>{escape(t['title'])}</b></p><table class=\"readings\"><thead><tr>"
                   + "".join(f"<th>{escape(c)}</th>" for c in t["columns"])
                   + "</tr></thead><tbody>")  # fmt: skip
        for row in t["rows"]:
            out.append("<tr>" + "".join(f"<td>{escape(str(c))}</td>" for c in row) + "</tr>")
        out.append("</tbody></table>")
    cfg = "\n".join(f"{k}: {c}" for k, c in o.configs.items())
    out.append(f"<details><summary>Config ({o.points} points, {o.cached} read from the "
               f"store)</summary><pre>{escape(cfg)}</pre></details></section>")
    return "\n".join(out)


def _first(text: str, limit: int = 150) -> str:
    """The first clause of ``text`` (up to ``limit`` characters), for the overview table."""
    cut = min((i for i in (text.find(": "), text.find("; "), text.find(". ")) if i > 0),
              default=len(text))  # fmt: skip
    short = text[:cut]
    return short if len(short) <= limit else short[: limit - 3].rsplit(" ", 1)[0] + "..."


def _headline(v) -> str:
    return v.headline or _first(v.why)


def render(outcomes: list, head: dict, data: dict) -> str:
    """The HTML page."""
    rows = "\n".join(
        f'<tr data-study="{escape(o.study.name)}"><td><a href="#{escape(o.study.name)}">'
        f"{escape(o.study.name)}</a></td><td>{escape(o.study.paper)}</td>"
        f"<td>{escape(o.study.figure)}</td><td><span class=\"status {o.verdict.status}\">"
        f"{o.verdict.status}</span></td><td>{escape(_headline(o.verdict))}</td></tr>"
        for o in outcomes)  # fmt: skip
    counts = {s: sum(o.verdict.status == s for o in outcomes)
              for s in ("reproduced", "differs", "missing")}  # fmt: skip
    payload = json.dumps(data).replace("</", "<\\/")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>runlab reproduce: Secer &amp; Cinar and Englsberger et al.</title>
<link rel="icon" href="data:,">
<style>{_CSS}</style></head><body>
<header><h1>runlab: the two papers, reproduced</h1>
<p>Secer &amp; Cinar, momentum-based foot placement for SLIP-like running of a planar biped
(S1); Englsberger et al., BID, 3D running of a point-mass biped (S2).</p>
<p>runlab {escape(head['version'])}, commit {escape(head['commit'])},
{escape(head['mode'])} run; {escape(head['machine'])}; {escape(head['date'])};
total time {head['total_time_s']:.1f} s for {head['points']} points
({head['points_from_store']} read from the store).</p>
<p>{counts['reproduced']} reproduced, {counts['differs']} differ, {counts['missing']}
missing. <i>reproduced</i>: the paper's claim holds in runlab's numbers (for a study beyond
the papers: the claim it tests); <i>differs</i>: it does not, and the section says by how
much and why; <i>missing</i>: the study did not run.</p></header>
<table id="studies"><thead><tr><th>study</th><th>paper</th><th>where</th><th>status</th>
<th>finding</th></tr></thead><tbody>
{rows}
</tbody></table>
{chr(10).join(_section(o) for o in outcomes)}
<script type="application/json" id="summary-json">{payload}</script>
</body></html>
"""


def write_report(outcomes: list, report_dir: Path, *, seconds: float,
                 fast: bool) -> tuple[Path, Path]:  # fmt: skip
    """Write ``index.html`` and ``summary.json`` into ``report_dir``; their paths."""
    head = provenance(seconds, fast, sum(o.points for o in outcomes),
                      sum(o.cached for o in outcomes))
    data = summary_dict(outcomes, head)
    summary = report_dir / "summary.json"
    summary.write_text(json.dumps(data, indent=2))
    index = report_dir / "index.html"
    index.write_text(render(outcomes, head, data), encoding="utf-8")
    return index, summary

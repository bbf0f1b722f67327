"""Writing an experiment's outputs: one figure and its JSON summary."""

from __future__ import annotations

import json
from pathlib import Path


def write_outputs(fig, summary: dict, out_dir: str | Path, stem: str,
                  plot_path: str | Path | None = None) -> dict:  # fmt: skip
    """Save the figure (``plot_path`` or ``out_dir/stem.png``) and ``out_dir/stem.json``.

    Returns ``{"figure": path, "summary": path}``.
    """
    from runlab.viz.style import save

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    fig_path = save(fig, plot_path if plot_path else out / f"{stem}.png")
    json_path = out / f"{stem}.json"
    json_path.write_text(json.dumps(summary, indent=2))
    return {"figure": str(fig_path), "summary": str(json_path)}

"""Writing an experiment's outputs: its figures and its JSON summary."""

from __future__ import annotations

import json
from pathlib import Path


def write_outputs(figs, summary: dict, out_dir: str | Path, stem: str,
                  plot_path: str | Path | None = None) -> dict:  # fmt: skip
    """Save the figure(s) and ``out_dir/stem.json``.

    ``figs`` is one figure, saved to ``plot_path`` or ``out_dir/stem.png`` (path key
    ``"figure"``), or a dict ``{name: figure}`` saved to ``out_dir/stem_name.png`` (path keys
    ``"name_figure"``). Returns the paths, with ``"summary"`` last.
    """
    from runlab.viz.style import save

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {}
    if isinstance(figs, dict):
        for name, fig in figs.items():
            paths[f"{name}_figure"] = str(save(fig, out / f"{stem}_{name}.png"))
    else:
        paths["figure"] = str(save(figs, plot_path if plot_path else out / f"{stem}.png"))
    json_path = out / f"{stem}.json"
    json_path.write_text(json.dumps(summary, indent=2))
    paths["summary"] = str(json_path)
    return paths

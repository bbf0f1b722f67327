"""The result of a single-run study: its config, the run and the JSON-ready summary."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass
class Result:
    """What ``run(config)`` of an experiment returns (for single-run studies).

    Attributes
    ----------
    config
        The config that was run.
    run
        The library's run object (e.g. :class:`~runlab.slip.SlipRun`, a BID run).
    summary : dict
        JSON-ready numbers, as written to ``<stem>.json``.
    """

    config: Any
    run: Any
    summary: dict

"""The registry covers every study, and every study follows the experiment contract."""

from __future__ import annotations

import json

import pytest

from runlab.errors import InvalidParameter
from runlab.experiments.registry import BID_SCENARIOS, STUDIES, study

# The biped studies are run (at their fast settings) by their own tests.
CHEAP = [name for name, s in STUDIES.items() if "secer_cinar" not in s.module]


def test_registry_names_every_study_of_both_papers():
    assert set(BID_SCENARIOS) < set(STUDIES)
    assert "max-down-force" in STUDIES and "max-down-force" not in BID_SCENARIOS
    papers = {s.paper for s in STUDIES.values()}
    assert len(papers) == 2
    for s in STUDIES.values():
        mod = s.load()
        assert callable(mod.run) and callable(mod.plot)
        assert s.config(fast=False) is not None and s.config(fast=True) is not None
    with pytest.raises(InvalidParameter, match="study"):
        study("fig99")


@pytest.mark.parametrize("name", ["max-down-force", "push-x", "speeds"])
def test_fast_studies_give_json_summaries(name):
    res = study(name).run(fast=True)
    assert json.loads(json.dumps(res.summary)) == res.summary
    assert "wall_time_s" in res.summary or "wall_time_s" in json.dumps(res.summary)

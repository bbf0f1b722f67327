"""Stance integrator options: schema validation."""

from __future__ import annotations

import pytest

from runlab.errors import InvalidParameter
from runlab.parameters import field_meta
from runlab.slip import StanceOptions


def test_allow_reversal_is_a_schema_bool() -> None:
    assert field_meta(StanceOptions, "allow_reversal")["kind"] == "bool"
    assert StanceOptions().allow_reversal is False
    assert StanceOptions(allow_reversal=True).allow_reversal is True
    for bad in (1, 0.0, "yes", None):
        with pytest.raises(InvalidParameter) as info:
            StanceOptions(allow_reversal=bad)
        assert info.value.name == "StanceOptions.allow_reversal"

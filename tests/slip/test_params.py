"""SLIP parameters and apex states: presets and validation."""

from __future__ import annotations

import math

import pytest

from runlab.errors import InvalidParameter, RunlabError
from runlab.slip import ApexState, SlipParams


@pytest.mark.parametrize(
    ("factory", "name"),
    [
        (lambda: SlipParams(mass=0), "SlipParams.mass"),
        (lambda: SlipParams(stiffness=-1), "SlipParams.stiffness"),
        (lambda: SlipParams(rest_length=0), "SlipParams.rest_length"),
        (lambda: SlipParams(mass=float("nan")), "SlipParams.mass"),
        (lambda: ApexState(height=float("inf"), speed=1.0), "ApexState.height"),
        (lambda: ApexState(height=1.0, speed=-float("inf")), "ApexState.speed"),
        (lambda: ApexState(height=0.0, speed=1.0), "ApexState.height"),
    ],
)
def test_invalid_values_name_the_field(factory, name: str) -> None:
    with pytest.raises(InvalidParameter) as info:
        factory()
    assert info.value.name == name and isinstance(info.value, RunlabError)


def test_robot_preset_fits_the_fig5_geometry() -> None:
    """Hopping in place at the lowest Fig. 5 apex (0.72 m) still leaves a flight phase."""
    p = SlipParams.robot()
    assert p.rest_length < 0.72
    assert p.stiffness * p.rest_length / (p.mass * p.gravity) == pytest.approx(26, abs=0.5)
    assert p.time_scale == pytest.approx(math.sqrt(64.0 / 25_000.0), rel=1e-15)
    assert SlipParams.human() == SlipParams()
    assert ApexState(0.8, 2.0).as_tuple() == (0.8, 2.0)

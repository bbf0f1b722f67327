"""BipedParams: paper defaults, the cylinder link inertia, and validation at construction."""

from __future__ import annotations

import math

import pytest

from runlab.biped import BipedParams, PlanarBiped, cylinder_link_inertia
from runlab.errors import InvalidParameter

MU = 2700.0  # aluminium [kg/m^3], Sec. V-A


def cylinder(m: float, d: float) -> float:
    """Solid cylinder of mass m, length d, density mu about its centre, across its axis.

    ``r^2 = m / (pi mu d)``, ``I = m (3 r^2 + d^2) / 12``.
    """
    r2 = m / (math.pi * MU * d)
    return m * (3 * r2 + d * d) / 12


def test_paper_defaults():
    p = BipedParams()
    assert (p.trunk_mass, p.trunk_inertia, p.trunk_com_offset) == (60.0, 4.5, 0.15)
    assert (p.link_length, p.link_mass) == (0.5, 0.5)
    assert p.gravity == pytest.approx(9.81)
    assert p.total_mass == pytest.approx(64.0)
    assert PlanarBiped().total_mass == pytest.approx(64.0)


def test_nominal_link_inertia_is_about_001():
    i_l = BipedParams(link_mass=0.5).link_inertia
    assert i_l == pytest.approx(0.0104, abs=5e-5)  # paper: ~0.01 kg m^2
    assert i_l == pytest.approx(0.5 * (3 * 0.5 / (math.pi * MU * 0.5) + 0.25) / 12, rel=1e-14)


@pytest.mark.parametrize("m", [0.25, 0.5, 1.0, 2.5])
@pytest.mark.parametrize("d", [0.3, 0.5, 0.8])
def test_cylinder_formula(m, d):
    assert cylinder_link_inertia(m, d) == pytest.approx(cylinder(m, d), rel=1e-14)
    assert BipedParams(link_mass=m, link_length=d).link_inertia == pytest.approx(
        cylinder(m, d), rel=1e-14
    )


def test_given_link_inertia_is_kept():
    p = BipedParams(link_mass=2.5, link_inertia=0.07)
    assert p.link_inertia == 0.07
    assert isinstance(BipedParams(link_inertia=1).link_inertia, float)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("trunk_mass", -60.0),
        ("trunk_mass", 0.0),
        ("trunk_mass", math.nan),
        ("trunk_inertia", -1.0),
        ("trunk_inertia", math.inf),
        ("trunk_com_offset", -0.1),
        ("link_length", 0.0),
        ("link_length", math.nan),
        ("link_mass", -0.5),
        ("link_mass", 0.0),
        ("link_mass", math.nan),
        ("gravity", -9.81),
        ("trunk_mass", "heavy"),
        ("link_mass", None),
    ],
)
def test_invalid_field_raises_naming_it(field, value):
    with pytest.raises(InvalidParameter, match=rf"BipedParams\.{field}") as info:
        BipedParams(**{field: value})
    assert info.value.name == f"BipedParams.{field}"


@pytest.mark.parametrize("value", [0.0, -0.01, math.nan, math.inf, -math.inf, "0.01", True])
def test_invalid_link_inertia_raises_naming_it(value):
    with pytest.raises(InvalidParameter, match=r"link_inertia") as info:
        BipedParams(link_inertia=value)
    assert "link_inertia" in info.value.name

"""Parameter schemas: runlab.parameters.param / validate / describe_range / check_value."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from runlab.errors import InvalidParameter, RunlabError
from runlab.parameters import check_value, describe_range, field_table, param, validate
from runlab.slip import ApexState, SlipParams, StanceOptions


@dataclasses.dataclass(frozen=True)
class _Demo:
    """A schema with every kind of bound."""

    free: float = param(0.0, unit="m", source="test", doc="unbounded")
    positive: float = param(1.0, unit="kg", lo=0.0, lo_open=True, doc="> 0")
    nonneg: float = param(0.0, unit="s", lo=0.0)
    unit_interval: float = param(0.5, unit="-", lo=0.0, hi=1.0)
    open_interval: float = param(0.5, unit="-", lo=0.0, hi=1.0, lo_open=True, hi_open=True)
    upper: float = param(-1.0, unit="N", hi=0.0, hi_open=True)
    untracked: object = None  # no unit metadata: not validated

    def __post_init__(self) -> None:
        validate(self)


def _meta(cls: type, name: str) -> dict:
    return next(f.metadata for f in dataclasses.fields(cls) if f.name == name)


# --- describe_range -------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("field", "text"),
    [
        ("free", "a finite number [m]"),
        ("positive", "a finite number > 0 [kg]"),
        ("nonneg", "a finite number >= 0 [s]"),
        ("unit_interval", "a finite number >= 0 and <= 1 [-]"),
        ("open_interval", "a finite number > 0 and < 1 [-]"),
        ("upper", "a finite number < 0 [N]"),
    ],
)
def test_describe_range_text(field: str, text: str) -> None:
    assert describe_range(_meta(_Demo, field)) == text


def test_describe_range_of_library_schemas() -> None:
    assert (describe_range(_meta(SlipParams, "mass"))
            == "a finite number >= 0.001 and <= 100000 [kg]")
    assert (describe_range(_meta(SlipParams, "stiffness"))
            == "a finite number >= 0.01 and <= 1e+09 [N/m]")
    assert describe_range(_meta(ApexState, "speed")) == "a finite number [m/s]"
    rtol = describe_range(_meta(StanceOptions, "rtol"))
    assert rtol == "a finite number >= 1e-14 and <= 0.001 [-]"
    step = describe_range(_meta(StanceOptions, "max_step_scale"))
    assert step == "a finite number > 0 and <= 1 [-]"


# --- check_value ----------------------------------------------------------------------------


def test_check_value_accepts_and_converts_to_float() -> None:
    meta = _meta(_Demo, "positive")
    v = check_value("x", 3, meta)
    assert v == 3.0 and type(v) is float
    assert type(check_value("x", np.float32(2.5), meta)) is float


@pytest.mark.parametrize(
    ("field", "value", "ok"),
    [
        ("positive", 0.0, False),
        ("positive", 1e-300, True),
        ("positive", -1.0, False),
        ("nonneg", 0.0, True),
        ("nonneg", -1e-300, False),
        ("unit_interval", 0.0, True),
        ("unit_interval", 1.0, True),
        ("unit_interval", 1.0 + 1e-15, False),
        ("open_interval", 0.0, False),
        ("open_interval", 1.0, False),
        ("open_interval", 0.999, True),
        ("upper", 0.0, False),
        ("upper", -1e-300, True),
        ("free", -1e300, True),
    ],
)
def test_check_value_bounds(field: str, value: float, ok: bool) -> None:
    meta = _meta(_Demo, field)
    if ok:
        assert check_value("x", value, meta) == value
    else:
        with pytest.raises(InvalidParameter) as info:
            check_value("x", value, meta)
        assert info.value.allowed == describe_range(meta)


@pytest.mark.parametrize(
    "value", [math.nan, math.inf, -math.inf, True, False, None, "abc", "1.5", b"2", [1.0]]
)
def test_check_value_rejects_non_finite_and_non_numbers(value: object) -> None:
    with pytest.raises(InvalidParameter) as info:
        check_value("Demo.free", value, _meta(_Demo, "free"))
    err = info.value
    assert err.name == "Demo.free"
    assert err.value is value
    assert "Demo.free" in str(err)


# --- validate on a dataclass ----------------------------------------------------------------


def test_validate_message_names_field_value_and_range() -> None:
    with pytest.raises(InvalidParameter) as info:
        _Demo(positive=-2.0)
    err = info.value
    assert isinstance(err, RunlabError) and isinstance(err, ValueError)
    assert err.name == "_Demo.positive"
    assert err.value == -2.0
    assert err.allowed == "a finite number > 0 [kg]"
    assert str(err) == "_Demo.positive = -2.0 is invalid: it must be a finite number > 0 [kg]"


def test_validate_converts_fields_in_place_and_skips_untracked() -> None:
    d = _Demo(free=3, untracked="anything")
    assert d.free == 3.0 and type(d.free) is float
    assert d.untracked == "anything"
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.free = 1.0  # type: ignore[misc]


def test_validate_reports_first_bad_field_in_declaration_order() -> None:
    with pytest.raises(InvalidParameter) as info:
        _Demo(positive=0.0, upper=1.0)
    assert info.value.name == "_Demo.positive"


@pytest.mark.parametrize(
    ("factory", "name"),
    [
        (lambda: SlipParams(mass=0.0), "SlipParams.mass"),
        (lambda: SlipParams(gravity=-9.81), "SlipParams.gravity"),
        (lambda: ApexState(height=0.0, speed=1.0), "ApexState.height"),
        (lambda: ApexState(height=1.0, speed=math.nan), "ApexState.speed"),
        (lambda: StanceOptions(rtol=0.0), "StanceOptions.rtol"),
        (lambda: StanceOptions(atol=1.0), "StanceOptions.atol"),
        (lambda: StanceOptions(max_step_scale=0.0), "StanceOptions.max_step_scale"),
        (lambda: StanceOptions(max_stance_scale=0.5), "StanceOptions.max_stance_scale"),
    ],
)
def test_library_schemas_validate(factory, name: str) -> None:
    with pytest.raises(InvalidParameter) as info:
        factory()
    assert info.value.name == name
    assert name in str(info.value)


# --- field_table ----------------------------------------------------------------------------


def test_field_table_rows() -> None:
    rows = field_table(_Demo)
    assert [r["name"] for r in rows] == [
        "free", "positive", "nonneg", "unit_interval", "open_interval", "upper",
    ]  # fmt: skip
    first = rows[0]
    assert first == {
        "name": "free",
        "kind": "float",
        "default": 0.0,
        "unit": "m",
        "range": "a finite number [m]",
        "source": "test",
        "doc": "unbounded",
    }
    slip = {r["name"]: r for r in field_table(SlipParams)}
    assert set(slip) == {"mass", "stiffness", "rest_length", "gravity"}
    assert slip["mass"]["default"] == 80.0
    assert slip["mass"]["unit"] == "kg"


def test_schema_kinds_int_bool_choice_tuple() -> None:
    import dataclasses

    from runlab.parameters import bool_param, choice_param, int_param, tuple_param

    @dataclasses.dataclass(frozen=True)
    class K:
        n: int = int_param(3, lo=1, hi=9)
        on: bool = bool_param(True)
        mode: str = choice_param("a", ("a", "b"))
        eig: tuple = tuple_param((0.1, 0.2), unit="-", length=2, lo=-1, hi=1, hi_open=True)

        def __post_init__(self) -> None:
            validate(self)

    k = K(n=4.0, on=np.True_, eig=[0.5, -1.0])
    assert (type(k.n), k.n, type(k.on), k.eig) == (int, 4, bool, (0.5, -1.0))
    for bad in ({"n": 0}, {"n": 2.5}, {"n": "3"}, {"on": 1}, {"mode": "c"},
                {"eig": (0.1, 1.0)}, {"eig": (0.1,)}, {"eig": "ab"}):  # fmt: skip
        name = next(iter(bad))
        with pytest.raises(InvalidParameter, match=f"K.{name}"):
            K(**bad)
    rows = {r["name"]: r for r in field_table(K)}
    assert rows["eig"]["range"] == "a tuple of 2 finite numbers, each >= -1 and < 1 [-]"
    assert rows["mode"]["range"] == "one of 'a', 'b'"

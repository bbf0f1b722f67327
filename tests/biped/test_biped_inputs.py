"""Bad inputs to PlanarBiped and standing_configuration raise InvalidParameter, naming them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from runlab.biped import BipedParams, standing_configuration
from runlab.errors import InvalidParameter
from support.biped_helpers import robot

Q = np.array([0.0, 1.0, 0.1, -1.2, -2.0, -1.0, -2.2])
V = np.linspace(-1.0, 1.0, 7)

# name of the state argument -> method taking (q) or (q, v), with leg 0 where needed
CALLS_Q = {
    "mass_matrix": lambda r, q: r.mass_matrix(q),
    "gravity_forces": lambda r, q: r.gravity_forces(q),
    "com": lambda r, q: r.com(q),
    "com_jacobian": lambda r, q: r.com_jacobian(q),
    "foot_position": lambda r, q: r.foot_position(q, 0),
    "foot_jacobian": lambda r, q: r.foot_jacobian(q, 1),
    "bias_forces": lambda r, q: r.bias_forces(q, V),
    "com_velocity": lambda r, q: r.com_velocity(q, V),
    "com_jacobian_dot_v": lambda r, q: r.com_jacobian_dot_v(q, V),
    "foot_jacobian_dot_v": lambda r, q: r.foot_jacobian_dot_v(q, V, 0),
    "centroidal_angular_momentum": lambda r, q: r.centroidal_angular_momentum(q, V),
    "energy": lambda r, q: r.energy(q, V),
}
CALLS_V = {
    "bias_forces": lambda r, v: r.bias_forces(Q, v),
    "com_velocity": lambda r, v: r.com_velocity(Q, v),
    "com_jacobian_dot_v": lambda r, v: r.com_jacobian_dot_v(Q, v),
    "foot_jacobian_dot_v": lambda r, v: r.foot_jacobian_dot_v(Q, v, 1),
    "centroidal_angular_momentum": lambda r, v: r.centroidal_angular_momentum(Q, v),
}

BAD_SHAPES = [np.zeros(6), np.zeros(8), np.zeros((7, 1)), np.zeros((1, 7)), np.float64(1.0)]
BAD_VALUES = [math.nan, math.inf, -math.inf]


def bad_value(base: np.ndarray, index: int, value: float) -> np.ndarray:
    a = base.copy()
    a[index] = value
    return a


def test_valid_inputs_pass():
    r = robot("paper")
    for f in CALLS_Q.values():
        f(r, Q)
        f(r, list(Q))  # any array-like of the right shape


@pytest.mark.parametrize("method", list(CALLS_Q))
@pytest.mark.parametrize("shape_index", range(len(BAD_SHAPES)))
def test_wrong_shape_q(method, shape_index):
    with pytest.raises(InvalidParameter, match=r"^q ") as info:
        CALLS_Q[method](robot("paper"), BAD_SHAPES[shape_index])
    assert info.value.name == "q"
    assert "(7,)" in str(info.value)


@pytest.mark.parametrize("method", list(CALLS_Q))
@pytest.mark.parametrize("value", BAD_VALUES)
@pytest.mark.parametrize("index", [0, 2, 6])
def test_non_finite_q(method, value, index):
    with pytest.raises(InvalidParameter, match=r"^q ") as info:
        CALLS_Q[method](robot("paper"), bad_value(Q, index, value))
    assert info.value.name == "q"
    assert "finite" in str(info.value)


@pytest.mark.parametrize("method", list(CALLS_V))
@pytest.mark.parametrize("shape_index", range(len(BAD_SHAPES)))
def test_wrong_shape_v(method, shape_index):
    with pytest.raises(InvalidParameter, match=r"^v ") as info:
        CALLS_V[method](robot("paper"), BAD_SHAPES[shape_index])
    assert info.value.name == "v"


@pytest.mark.parametrize("method", list(CALLS_V))
@pytest.mark.parametrize("value", BAD_VALUES)
@pytest.mark.parametrize("index", [1, 4])
def test_non_finite_v(method, value, index):
    with pytest.raises(InvalidParameter, match=r"^v ") as info:
        CALLS_V[method](robot("paper"), bad_value(V, index, value))
    assert info.value.name == "v"


@pytest.mark.parametrize("v", [np.zeros(6), bad_value(V, 3, math.nan)], ids=["shape", "nan"])
def test_energy_validates_v(v):
    """energy(q, v) checks q but not v: a NaN v gives a NaN energy silently (src bug)."""
    with pytest.raises(InvalidParameter, match=r"^v ") as info:
        robot("paper").energy(Q, v)
    assert info.value.name == "v"


def test_non_numeric_state():
    with pytest.raises((InvalidParameter, ValueError)):
        robot("paper").com(["a"] * 7)


LEG_CALLS = {
    "foot_position": lambda r, leg: r.foot_position(Q, leg),
    "foot_jacobian": lambda r, leg: r.foot_jacobian(Q, leg),
    "foot_jacobian_dot_v": lambda r, leg: r.foot_jacobian_dot_v(Q, V, leg),
}


@pytest.mark.parametrize("method", list(LEG_CALLS))
@pytest.mark.parametrize("leg", [-1, 2, 3, 0.5, "0", None])
def test_bad_leg(method, leg):
    with pytest.raises(InvalidParameter, match=r"^leg ") as info:
        LEG_CALLS[method](robot("paper"), leg)
    assert info.value.name == "leg"


@pytest.mark.parametrize("method", list(LEG_CALLS))
def test_numpy_integer_leg_is_accepted(method):
    r = robot("paper")
    np.testing.assert_array_equal(LEG_CALLS[method](r, np.int64(1)), LEG_CALLS[method](r, 1))


@pytest.mark.parametrize("length", [0.0, -0.2, 1.0, 1.5, math.nan, math.inf])
def test_standing_configuration_bad_leg_length(length):
    with pytest.raises(InvalidParameter, match=r"^leg_length ") as info:
        standing_configuration(BipedParams(), hip_height=1.0, leg_length=length)
    assert info.value.name == "leg_length"


@pytest.mark.parametrize("arg", ["hip_height", "x", "pitch"])
def test_standing_configuration_non_finite_pose(arg):
    """A NaN pose must not come back as a NaN configuration (DESIGN: no silent NaN; src bug)."""
    kwargs = {"hip_height": 1.0, "leg_length": 0.9, "x": 0.0, "pitch": 0.0, arg: math.nan}
    with pytest.raises(InvalidParameter, match=arg):
        standing_configuration(BipedParams(), **kwargs)

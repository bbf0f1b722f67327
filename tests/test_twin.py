"""runlab._jit.python_twin: a compiled call tree run as Python, a leaf swapped."""

from __future__ import annotations

import types

import pytest
from numba import njit

from runlab._jit import python_twin


@njit
def leaf(x):
    return 2.0 * x


@njit
def other(x):
    return x + 1.0


@njit
def middle(x):
    return leaf(x) + other(x)


@njit
def top(x):
    return middle(x) * other(x)


def test_the_twin_is_the_compiled_tree_as_python():
    twin = python_twin(top, {leaf: leaf.py_func})
    assert isinstance(twin, types.FunctionType)
    assert twin(3.0) == top(3.0) == (6.0 + 4.0) * 4.0


def test_a_swapped_leaf_is_called_wherever_the_tree_reaches_it():
    calls = []

    def my_leaf(x):
        calls.append(x)
        return 10.0 * x

    twin = python_twin(top, {leaf: my_leaf})
    assert twin(3.0) == (30.0 + 4.0) * 4.0
    assert calls == [3.0]
    # the branch that does not reach the leaf stays compiled; the one that does is Python
    env = twin.__globals__
    assert env["other"] is other
    assert isinstance(env["middle"], types.FunctionType)
    assert env["middle"].__globals__["leaf"] is my_leaf
    assert top(3.0) == 40.0  # the compiled tree itself is untouched


def test_only_compiled_functions_have_twins():
    with pytest.raises(TypeError, match="compiled function"):
        python_twin(leaf.py_func, {})

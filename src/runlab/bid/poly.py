"""The one polynomial evaluation of BID: a plan's value and derivatives at a time (Horner).

The stance plans of Eq. (2) are polynomials in ascending coefficients,
``chi(t) = sum_k c[k] t^k``; the time-mapping rows ``t^T``, ``tdot^T``, ``tddot^T`` of the
paper are their value, velocity and acceleration. :func:`poly` evaluates the ``d``-th
derivative as

    f_d c_d + t (f_{d+1} c_{d+1} + t (... + t (f_{n-1} c_{n-1} + t f_n c_n)))

with ``f_k = k! / (k - d)!``. The floating-point order is part of the contract: every product
is ``f_k * c_k`` except the innermost, ``(t * f_n) * c_n``, and :func:`poly_plus` adds its
constant to the lowest-order term before the rest (``f_d c_d + a + t (...)``). The planner's
numbers depend on that order to the last bit (``tests/bid/test_poly.py`` pins it).
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit


@jit
def _factor(k: int, d: int) -> float:
    """Falling factorial ``k! / (k - d)!``: the factor of ``c_k t^(k-d)`` in the d-th derivative."""
    f = 1
    for j in range(d):
        f *= k - j
    return float(f)


@jit
def _horner(c: np.ndarray, t: float, d: int, a: float, plus: bool) -> float:
    n = c.size - 1
    if d > n:
        return a if plus else 0.0
    low = _factor(d, d) * c[d]
    if plus:
        low = low + a
    if d == n:
        return low
    if d == n - 1:
        return low + t * _factor(n, d) * c[n]
    acc = _factor(n - 1, d) * c[n - 1] + t * _factor(n, d) * c[n]
    for k in range(n - 2, d, -1):
        acc = _factor(k, d) * c[k] + t * acc
    return low + t * acc


@jit
def poly(c: np.ndarray, t: float, d: int) -> float:
    """The ``d``-th time derivative of ``sum_k c[k] t^k`` at ``t``.

    Parameters
    ----------
    c
        Coefficients in ascending powers (units of the plan per ``s^k``).
    t
        Time [s] (the stance time ``t_s`` for a stance plan).
    d
        Derivative order: 0 value, 1 velocity, 2 acceleration (the rows ``t``, ``tdot``,
        ``tddot`` of Eq. 2).

    Returns
    -------
    float
        ``d^d/dt^d sum_k c[k] t^k``; 0 if ``d`` exceeds the degree.
    """
    return _horner(c, t, d, 0.0, False)


@jit
def poly_plus(c: np.ndarray, t: float, d: int, a: float) -> float:
    """:func:`poly` plus the constant ``a``, added to the lowest-order term first.

    ``f_d c_d + a + t (...)``: e.g. the vertical leg force per unit mass ``zddot(t) + g`` of
    Eqs. (21) and (28) with ``d = 2``, ``a = g``.
    """
    return _horner(c, t, d, a, True)

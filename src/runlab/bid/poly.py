"""The one polynomial evaluation of BID: a plan's value and derivatives at a time (Horner).

The stance plans of Eq. (2) are polynomials in ascending coefficients,
``chi(t) = sum_k c[k] t^k``; the time-mapping rows ``t^T``, ``tdot^T``, ``tddot^T`` of the
paper are their value, velocity and acceleration. :func:`poly` evaluates the ``d``-th
derivative (plus an optional constant ``a``) as

    f_d c_d [+ a] + t (f_{d+1} c_{d+1} + t (... + t (f_{n-1} c_{n-1} + t f_n c_n)))

with ``f_k = k! / (k - d)!``. The floating-point order is part of the contract: every product
is ``f_k * c_k`` except the innermost, ``(t * f_n) * c_n``, and ``a`` is added to the
lowest-order term before the rest. The planner's numbers depend on that order to the last bit
(``tests/bid/test_poly.py`` pins it).

:func:`poly` is one flat function (the short-polynomial cases aside) because numba does not
inline calls between compiled functions reliably, and the planner evaluates ~90 of them per
re-plan.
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
def _short(c, t, d, a):
    """:func:`poly` of a polynomial of degree ``n < d + 2`` (at most one term after ``c_d``)."""
    n = len(c) - 1
    if d > n:
        low = 0.0
    else:
        low = _factor(d, d) * c[d]
    if a is not None:
        low = low + a
    if d >= n:
        return low
    return low + t * _factor(n, d) * c[n]


@jit
def poly(c: np.ndarray, t: float, d: int, a: float | None = None) -> float:
    """The ``d``-th time derivative of ``sum_k c[k] t^k`` at ``t``, plus ``a`` if given.

    Parameters
    ----------
    c
        Coefficients in ascending powers (units of the plan per ``s^k``).
    t
        Time [s] (the stance time ``t_s`` for a stance plan).
    d
        Derivative order: 0 value, 1 velocity, 2 acceleration (the rows ``t``, ``tdot``,
        ``tddot`` of Eq. 2).
    a
        A constant added to the lowest-order term first, ``f_d c_d + a + t (...)``: e.g. the
        vertical leg force per unit mass ``zddot(t) + g`` of Eq. (21) with ``d = 2``,
        ``a = g``.

    Returns
    -------
    float
        ``d^d/dt^d sum_k c[k] t^k`` (0 if ``d`` exceeds the degree), plus ``a``.
    """
    n = len(c) - 1
    if n < d + 2:
        return _short(c, t, d, a)
    acc = _factor(n - 1, d) * c[n - 1] + t * _factor(n, d) * c[n]
    for k in range(n - 2, d, -1):
        acc = _factor(k, d) * c[k] + t * acc
    low = _factor(d, d) * c[d]
    if a is not None:
        low = low + a
    return low + t * acc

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

:func:`poly` is kept small so that LLVM inlines it: an out-of-line call that passes an array
costs a reference-count increment and decrement, and the planner evaluates ~90 polynomials
per re-plan.
"""

from __future__ import annotations

import numpy as np

from runlab._jit import jit_inline


@jit_inline
def _factor(k: int, d: int) -> float:
    """Falling factorial ``k! / (k - d)!``: the factor of ``c_k t^(k-d)`` in the d-th derivative."""
    f = 1
    for j in range(d):
        f *= k - j
    return float(f)


@jit_inline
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
    return _horner(c, t, d, a, len(c) - 1)


@jit_inline
def quartic(c: np.ndarray, t: float, d: int, a: float | None = None) -> float:
    """:func:`poly` of a quartic (``c`` of length 5, the vertical plans), with the same
    operations: the degree known to the compiler lets it unroll the loop, for hot loops."""
    return _horner(c, t, d, a, 4)


@jit_inline
def _horner(c, t, d, a, n):
    """:func:`poly` for the degree ``n``."""
    if d >= n:  # a constant (or nothing) is left after d derivatives
        low = _factor(n, d) * c[n] if d == n else 0.0
        return low if a is None else low + a
    p = t * _factor(n, d) * c[n]  # t (f_{k+1} c_{k+1} + ...), starting at (t f_n) c_n
    for k in range(n - 1, d, -1):
        p = t * (_factor(k, d) * c[k] + p)
    low = _factor(d, d) * c[d]
    if a is not None:
        low = low + a
    return low + p

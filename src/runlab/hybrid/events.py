"""Event location shared by the hybrid simulations.

An event is a scalar function of the step length ``g(h)`` that goes from ``g(0) > 0`` to
``g(h1) <= 0``. The Illinois variant of regula falsi halves the retained end's value when
the same end is kept twice, which keeps superlinear convergence without the one-sided
stall of plain regula falsi.

The iteration is split into :func:`trial_point` and :func:`bracket_update`, compiled, so
that the compiled loops (``runlab.slip._stance``, ``runlab.biped.kernel``), which evaluate
their event inline, and the Python loop of :func:`illinois` share one implementation.
"""

from __future__ import annotations

from collections.abc import Callable

from runlab._jit import jit


@jit
def trial_point(lo: float, hi: float, flo: float, fhi: float) -> float:
    """The regula falsi point of the bracket, or its midpoint if that falls outside."""
    hm = (lo * fhi - hi * flo) / (fhi - flo)
    if not (lo < hm < hi):
        hm = 0.5 * (lo + hi)
    return hm


@jit
def bracket_update(lo, hi, flo, fhi, side, hm, fm):
    """New bracket ``(lo, hi, flo, fhi, side)`` after evaluating ``g(hm) = fm``."""
    if fm > 0.0:
        lo, flo = hm, fm
        if side == 1:
            fhi *= 0.5
        side = 1
    else:
        hi, fhi = hm, fm
        if side == -1:
            flo *= 0.5
        side = -1
    return lo, hi, flo, fhi, side


def illinois(g: Callable[[float], float], h1: float, g0: float, g1: float,
             tol: float = 1e-10, max_iter: int = 60) -> float:  # fmt: skip
    """A step length in ``(0, h1]`` with ``g(h) <= 0``, within ``tol`` of the crossing.

    Parameters
    ----------
    g
        Event function of the step length.
    h1
        Step length with ``g(h1) = g1 <= 0``.
    g0, g1
        ``g(0) > 0`` and ``g(h1) <= 0``.
    tol, max_iter
        Bracket width to stop at, and the iteration limit.
    """
    lo, hi, flo, fhi, side = 0.0, h1, g0, g1, 0
    for _ in range(max_iter):
        hm = trial_point(lo, hi, flo, fhi)
        lo, hi, flo, fhi, side = bracket_update(lo, hi, flo, fhi, side, hm, g(hm))
        if hi - lo < tol:
            break
    return hi

"""The one place that decides how the BID kernels are compiled (numba, cached on disk)."""

from __future__ import annotations

from numba import njit

#: Decorator for the scalar kernels: compiled once, cached next to the sources.
jit = njit(cache=True, fastmath=False, nogil=True)

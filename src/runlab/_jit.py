"""The one place that decides how runlab's kernels are compiled.

Every compiled function in runlab is decorated with :data:`jit`: numba in nopython mode,
cached on disk next to the sources (so a second process skips the compilation), releasing
the GIL, and without ``fastmath`` (IEEE semantics: the compiled and the numpy paths give the
same numbers).
"""

from __future__ import annotations

from numba import njit

#: Decorator for the compiled kernels.
jit = njit(cache=True, nogil=True)

#: The same, inlined into its callers at the numba IR level: for tiny helpers called in hot
#: loops (a polynomial evaluation), where a real call costs reference counting on its array
#: arguments. Inlining changes no operation, so no number moves.
jit_inline = njit(cache=True, nogil=True, inline="always")

"""The one place that decides how runlab's kernels are compiled.

Every compiled function in runlab is decorated with :data:`jit`: numba in nopython mode,
cached on disk next to the sources (so a second process skips the compilation), releasing
the GIL, and without ``fastmath`` (IEEE semantics: the compiled and the numpy paths give the
same numbers).
"""

from __future__ import annotations

import types

from numba import njit

#: Decorator for the compiled kernels.
jit = njit(cache=True, nogil=True)

#: The same, inlined into its callers at the numba IR level: for tiny helpers called in hot
#: loops (a polynomial evaluation), where a real call costs reference counting on its array
#: arguments. Inlining changes no operation, so no number moves.
jit_inline = njit(cache=True, nogil=True, inline="always")


def _is_compiled(obj) -> bool:
    return hasattr(obj, "py_func") and isinstance(obj.py_func, types.FunctionType)


def _names(code: types.CodeType) -> set[str]:
    """Global names a function's code (and any code nested in it) may load."""
    out = set(code.co_names)
    for c in code.co_consts:
        if isinstance(c, types.CodeType):
            out |= _names(c)
    return out


def python_twin(func, replace: dict) -> types.FunctionType:
    """``func`` as plain Python from its compiled function's own code, with each compiled
    function in ``replace`` swapped for its value, wherever in the call tree it is called.

    Every compiled function on a path from ``func`` to a replaced one is rebuilt the same
    way (its code, over a copy of its module's globals in which its callees are the
    rebuilt ones); the compiled functions off those paths stay compiled. So a loop runs
    with, say, a user's Python ground in place of a ground table's kernels, and still
    every other operation is the compiled loop's own.

    Parameters
    ----------
    func
        A compiled function (a numba dispatcher, with ``py_func``).
    replace
        ``{compiled function: Python callable}``.
    """
    if not _is_compiled(func):
        raise TypeError(f"python_twin takes a compiled function, got {func!r}")
    reach: dict[int, bool] = {}
    built: dict[int, object] = {}

    def reaches(d) -> bool:
        key = id(d)
        if key not in reach:
            reach[key] = False  # a call cycle reaches nothing new through itself
            py = d.py_func
            reach[key] = any(
                (obj := py.__globals__.get(n)) is not None and _is_compiled(obj)
                and (any(obj is r for r in replace) or reaches(obj))
                for n in _names(py.__code__)
            )  # fmt: skip
        return reach[key]

    def build(d):
        for r, v in replace.items():
            if d is r:
                return v
        key = id(d)
        if key not in built:
            py = d.py_func
            env = dict(py.__globals__)
            built[key] = types.FunctionType(py.__code__, env, py.__name__, py.__defaults__)
            for n in _names(py.__code__):
                obj = env.get(n)
                if obj is not None and _is_compiled(obj) and (
                        any(obj is r for r in replace) or reaches(obj)):  # fmt: skip
                    env[n] = build(obj)
        return built[key]

    return build(func)

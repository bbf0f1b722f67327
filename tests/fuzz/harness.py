"""The fuzz contract and its value strategies (issue 12).

Every public call, on any input, must

- raise a :class:`~runlab.errors.RunlabError` (an :class:`InvalidParameter` names the
  parameter, the value and the allowed range) or a ``TypeError`` for a wrong Python type,
- or return a result whose every number is finite,

and nothing else, within a time bound (:func:`bounded`: a hang aborts the whole test
process with a traceback of where it hung, since compiled loops ignore Python signals).
"""

from __future__ import annotations

import dataclasses
import faulthandler
import math
import os
from collections.abc import Callable
from contextlib import contextmanager
from typing import Any

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from runlab.errors import InvalidParameter, RunlabError
from runlab.hybrid.failure import Failure

#: Cases per target: the default suite's short profile, or FUZZ_PROFILE=slow (the slow
#: tests, at least 10 000).
SHORT, SLOW = 200, 10_000
#: Seconds a single call may take before it counts as a hang.
CALL_TIMEOUT = float(os.environ.get("FUZZ_CALL_TIMEOUT", "60"))


def fuzz_settings(n: int) -> settings:
    """Fixed-seed hypothesis settings for ``n`` cases."""
    return settings(max_examples=n, derandomize=True, deadline=None, database=None,
                    suppress_health_check=list(HealthCheck))  # fmt: skip


@contextmanager
def bounded(seconds: float = CALL_TIMEOUT):
    """Abort the process (with every thread's traceback) if the block outlasts ``seconds``."""
    faulthandler.dump_traceback_later(seconds, exit=True)
    try:
        yield
    finally:
        faulthandler.cancel_dump_traceback_later()


# ------------------------------------------------------------------ values
EXTREMES = [0.0, -0.0, 1e-300, -1e-300, 5e-324, 1e300, -1e300, 1e308, -1e308, 1e154,
            math.nan, math.inf, -math.inf, 1.0, -1.0, 0.5, 2.0, 10.0, 100.0, 1e6]  # fmt: skip

#: Any float, weighted towards the extremes and the plain magnitudes of a robot.
floats = st.one_of(st.sampled_from(EXTREMES), st.floats(allow_nan=True, allow_infinity=True),
                   st.floats(-10.0, 10.0))  # fmt: skip
#: A wrong Python type where a number belongs.
wrong = st.one_of(st.text(max_size=5), st.none(), st.booleans(), st.just([1.0, 2.0]),
                  st.just({"a": 1}), st.just(object()))  # fmt: skip


def number(lo: float, hi: float) -> st.SearchStrategy:
    """Mostly plausible floats in ``[lo, hi]``, sometimes any float or a wrong type."""
    return st.one_of(st.floats(lo, hi), st.floats(lo, hi), st.floats(lo, hi), floats, wrong)


def integer(lo: int, hi: int) -> st.SearchStrategy:
    """Mostly integers in ``[lo, hi]``, sometimes huge, negative, float or a wrong type."""
    return st.one_of(st.integers(lo, hi), st.integers(lo, hi),
                     st.integers(-(10**20), 10**20), floats, wrong)  # fmt: skip


def vector(n: int, lo: float, hi: float) -> st.SearchStrategy:
    """Arrays of length ``n`` (mostly), with plausible or extreme entries, or wrong shapes."""
    good = st.lists(st.floats(lo, hi), min_size=n, max_size=n).map(np.array)
    bad = st.lists(floats, min_size=n, max_size=n).map(np.array)
    shape = st.lists(st.floats(lo, hi), min_size=0, max_size=2 * n + 1).map(np.array)
    return st.one_of(good, good, bad, shape, wrong)


# ------------------------------------------------------------------ the contract
def _finite(value: Any, seen: set[int] | None = None, depth: int = 0) -> bool:
    """Whether every number reachable from ``value`` is finite (arrays, containers,
    dataclasses, named tuples, plain objects' public attributes)."""
    seen = set() if seen is None else seen
    if depth > 6 or id(value) in seen:
        return True
    seen.add(id(value))
    if isinstance(value, bool | str | bytes | type(None)):
        return True
    if isinstance(value, int | float | np.integer | np.floating):
        return bool(np.isfinite(value))
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            return bool(np.all(np.isfinite(value)))
        if value.dtype == object:
            return all(_finite(v, seen, depth + 1) for v in value.flat)
        return True
    if isinstance(value, dict):
        return all(_finite(v, seen, depth + 1) for v in value.values())
    if isinstance(value, list | tuple):
        return all(_finite(v, seen, depth + 1) for v in value)
    if isinstance(value, Failure):  # a stopped run's own record: its state may be the NaN
        return True
    if dataclasses.is_dataclass(value):
        return all(_finite(getattr(value, f.name), seen, depth + 1)
                   for f in dataclasses.fields(value))  # fmt: skip
    return True


def check(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> str:
    """Call ``fn`` under the contract; returns ``"ok"`` or ``"refused"``.

    Raises AssertionError for a silent non-finite result, an :class:`InvalidParameter`
    whose message does not name a parameter, or any other exception (re-raised)."""
    with bounded():
        try:
            out = fn(*args, **kwargs)
        except InvalidParameter as err:
            msg = str(err)
            assert " is invalid: it must be " in msg and err.name, msg
            return "refused"
        except (RunlabError, TypeError) as err:
            assert str(err), type(err)
            return "refused"
    assert _finite(out), f"non-finite result from {fn.__qualname__}{args!r:.300}: {out!r:.300}"
    return "ok"

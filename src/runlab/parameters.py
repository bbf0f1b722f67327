"""Parameter schemas: frozen dataclasses whose fields carry a unit, a source and bounds.

A field is declared with one of

- :func:`param`: a bounded, finite float;
- :func:`int_param`: a bounded integer;
- :func:`bool_param`: ``True`` or ``False``;
- :func:`choice_param`: one of a fixed set of strings;
- :func:`tuple_param`: a tuple of bounded finite floats, of a fixed or a least length;

and the dataclass calls :func:`validate` in its ``__post_init__``. A bad value fails at
construction with :class:`~runlab.errors.InvalidParameter`, naming the field, the value and
the allowed range. :func:`field_table` lists the fields (name, default, unit, range, source),
which the CLI uses for its defaults and help.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from runlab.errors import InvalidParameter


def _field(default: Any, meta: dict[str, Any]) -> Any:
    if isinstance(default, list | dict | set):
        raise TypeError("parameter defaults must be immutable")
    return dataclasses.field(default=default, metadata=meta)


def param(
    default: float,
    *,
    unit: str,
    lo: float = -math.inf,
    hi: float = math.inf,
    lo_open: bool = False,
    hi_open: bool = False,
    source: str = "",
    doc: str = "",
) -> Any:
    """Declare a bounded, finite float field of a parameter dataclass.

    Parameters
    ----------
    default
        Default value, in SI units.
    unit
        Unit string, e.g. ``"kg"`` or ``"N/m"``.
    lo, hi
        Bounds of the allowed range.
    lo_open, hi_open
        Whether the bound itself is excluded.
    source
        Where the default comes from (paper section, issue, design choice).
    doc
        One-line description.
    """
    return _field(default, _float_meta("float", unit, lo, hi, lo_open, hi_open, source, doc))


def _float_meta(kind: str, unit: str, lo: float, hi: float, lo_open: bool, hi_open: bool,
                source: str, doc: str, **extra: Any) -> dict[str, Any]:  # fmt: skip
    return {"kind": kind, "unit": unit, "lo": lo, "hi": hi, "lo_open": lo_open,
            "hi_open": hi_open, "source": source, "doc": doc, **extra}  # fmt: skip


def int_param(default: int, *, lo: int | None = None, hi: int | None = None, unit: str = "1",
              source: str = "", doc: str = "") -> Any:  # fmt: skip
    """Declare an integer field in ``[lo, hi]``; integral floats (``10.0``) are accepted."""
    meta = {"kind": "int", "unit": unit, "lo": -math.inf if lo is None else lo,
            "hi": math.inf if hi is None else hi, "lo_open": False, "hi_open": False,
            "source": source, "doc": doc}  # fmt: skip
    return _field(default, meta)


def bool_param(default: bool, *, source: str = "", doc: str = "") -> Any:
    """Declare a ``True``/``False`` field (numbers and strings are refused)."""
    return _field(default, {"kind": "bool", "unit": "", "source": source, "doc": doc})


def choice_param(default: str, choices: Sequence[str], *, source: str = "",
                 doc: str = "") -> Any:  # fmt: skip
    """Declare a field that holds one of ``choices`` (strings)."""
    meta = {"kind": "choice", "unit": "", "choices": tuple(choices), "source": source,
            "doc": doc}  # fmt: skip
    return _field(default, meta)


def tuple_param(default: tuple[float, ...], *, unit: str, length: int | None = None,
                min_length: int = 1, lo: float = -math.inf, hi: float = math.inf,
                lo_open: bool = False, hi_open: bool = False, source: str = "",
                doc: str = "") -> Any:  # fmt: skip
    """Declare a tuple of bounded finite floats: exactly ``length`` of them, or at least
    ``min_length`` when ``length`` is None. Lists are accepted and stored as tuples."""
    meta = _float_meta("tuple", unit, lo, hi, lo_open, hi_open, source, doc, length=length,
                       min_length=min_length)  # fmt: skip
    return _field(tuple(default), meta)


def _bounds_text(meta: dict[str, Any]) -> str:
    lo, hi = meta["lo"], meta["hi"]
    parts = []
    if lo > -math.inf:
        parts.append(("> " if meta["lo_open"] else ">= ") + f"{lo:g}")
    if hi < math.inf:
        parts.append(("< " if meta["hi_open"] else "<= ") + f"{hi:g}")
    return " and ".join(parts)


def describe_range(meta: dict[str, Any]) -> str:
    """Human-readable allowed range of a field, e.g. ``"a finite number > 0 [kg]"``."""
    kind = meta.get("kind", "float")
    if kind == "bool":
        return "True or False"
    if kind == "choice":
        return "one of " + ", ".join(repr(c) for c in meta["choices"])
    rng = _bounds_text(meta)
    if kind == "int":
        return "an integer" + (f" {rng}" if rng else "")
    if kind == "tuple":
        n = meta["length"]
        count = f"{n}" if n is not None else f"at least {meta['min_length']}"
        each = f", each {rng}" if rng else ""
        return f"a tuple of {count} finite numbers{each} [{meta['unit']}]"
    return "a finite number" + (f" {rng}" if rng else "") + f" [{meta['unit']}]"


def _in_bounds(v: float, meta: dict[str, Any]) -> bool:
    lo, hi = meta["lo"], meta["hi"]
    bad_lo = v <= lo if meta["lo_open"] else v < lo
    bad_hi = v >= hi if meta["hi_open"] else v > hi
    return not (bad_lo or bad_hi)


def _number(value: Any) -> float | None:
    """``value`` as a finite float, or None for strings, booleans, non-numbers, non-finite."""
    if isinstance(value, str | bytes | bool):
        return None
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        return None
    return v if math.isfinite(v) else None


def check_value(name: str, value: Any, meta: dict[str, Any]) -> Any:
    """Check one value against a field's metadata and return it in its canonical type.

    Floats: numbers (numpy scalars too) are accepted and returned as ``float``; strings,
    booleans and non-finite values are not, even when ``float()`` would convert them.
    Integers are returned as ``int``, tuples as a ``tuple`` of ``float``.
    """
    kind = meta.get("kind", "float")

    def bad() -> InvalidParameter:
        return InvalidParameter(name, value, describe_range(meta))

    if kind == "bool":
        if isinstance(value, bool):
            return value
        if isinstance(value, np.bool_):
            return bool(value)
        raise bad()
    if kind == "choice":
        if isinstance(value, str) and value in meta["choices"]:
            return value
        raise bad()
    if kind == "tuple":
        if isinstance(value, str | bytes) or not hasattr(value, "__len__"):
            raise bad()
        items = list(value)
        n = meta["length"]
        if (n is not None and len(items) != n) or len(items) < meta["min_length"]:
            raise bad()
        out = []
        for x in items:
            v = _number(x)
            if v is None or not _in_bounds(v, meta):
                raise bad()
            out.append(v)
        return tuple(out)
    v = _number(value)
    if v is None or not _in_bounds(v, meta):
        raise bad()
    if kind == "int":
        if v != int(v):
            raise bad()
        return int(v)
    return v


def validate(obj: Any) -> None:
    """Validate every schema field of a frozen dataclass instance, in place."""
    cls = type(obj).__name__
    for f in dataclasses.fields(obj):
        if "kind" not in f.metadata:
            continue
        v = check_value(f"{cls}.{f.name}", getattr(obj, f.name), f.metadata)
        object.__setattr__(obj, f.name, v)


def field_table(cls: type) -> list[dict[str, Any]]:
    """Rows (name, kind, default, unit, range, source, doc) describing a parameter dataclass."""
    rows = []
    for f in dataclasses.fields(cls):
        if "kind" not in f.metadata:
            continue
        m = f.metadata
        rows.append({"name": f.name, "kind": m["kind"], "default": f.default,
                     "unit": m["unit"], "range": describe_range(m), "source": m["source"],
                     "doc": m["doc"]})  # fmt: skip
    return rows


def field_meta(cls: type, name: str) -> dict[str, Any]:
    """The schema metadata of field ``name`` of ``cls``."""
    for f in dataclasses.fields(cls):
        if f.name == name:
            return dict(f.metadata)
    raise KeyError(name)


def default(cls: type, name: str) -> Any:
    """The default of field ``name`` of a parameter dataclass (for CLI defaults)."""
    for f in dataclasses.fields(cls):
        if f.name == name:
            if f.default is not dataclasses.MISSING:
                return f.default
            if f.default_factory is not dataclasses.MISSING:
                return f.default_factory()
    raise KeyError(name)


def real(name: str, value: Any, lo: float = -math.inf, hi: float = math.inf) -> float:
    """``value`` as a finite float in ``[lo, hi]``: ``TypeError`` when it is not a number
    (a bool, a string, an array), :class:`InvalidParameter` naming ``name`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise TypeError(f"{name} must be a number, got {type(value).__name__}")
    v = float(value)
    if not (math.isfinite(v) and lo <= v <= hi):
        if lo == -math.inf and hi == math.inf:
            allowed = "a finite number"
        else:
            allowed = f"a finite number in [{lo:g}, {hi:g}]"
        raise InvalidParameter(name, value, allowed)
    return v

"""Parameter schemas: frozen dataclasses whose fields carry a unit, a source and bounds.

A field is declared with :func:`param`; the dataclass calls :func:`validate` in its
``__post_init__``. A bad value fails at construction with
:class:`~runlab.errors.InvalidParameter`, naming the field, the value and the allowed range.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from runlab.errors import InvalidParameter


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
    meta = {
        "unit": unit,
        "lo": lo,
        "hi": hi,
        "lo_open": lo_open,
        "hi_open": hi_open,
        "source": source,
        "doc": doc,
    }
    return dataclasses.field(default=default, metadata=meta)


def describe_range(meta: dict[str, Any]) -> str:
    """Human-readable allowed range of a field, e.g. ``"a finite number > 0 [kg]"``."""
    lo, hi = meta["lo"], meta["hi"]
    parts = []
    if lo > -math.inf:
        parts.append(("> " if meta["lo_open"] else ">= ") + f"{lo:g}")
    if hi < math.inf:
        parts.append(("< " if meta["hi_open"] else "<= ") + f"{hi:g}")
    rng = " and ".join(parts)
    text = "a finite number" + (f" {rng}" if rng else "")
    return text + f" [{meta['unit']}]"


def check_value(name: str, value: Any, meta: dict[str, Any]) -> float:
    """Check one value against a field's metadata and return it as a float.

    Numbers (including numpy scalars) are accepted; strings, booleans and non-finite values
    are not, even when ``float()`` would convert them.
    """
    if isinstance(value, str | bytes | bool):
        raise InvalidParameter(name, value, describe_range(meta))
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidParameter(name, value, describe_range(meta)) from None
    if not math.isfinite(v):
        raise InvalidParameter(name, value, describe_range(meta))
    lo, hi = meta["lo"], meta["hi"]
    bad_lo = v <= lo if meta["lo_open"] else v < lo
    bad_hi = v >= hi if meta["hi_open"] else v > hi
    if bad_lo or bad_hi:
        raise InvalidParameter(name, value, describe_range(meta))
    return v


def validate(obj: Any) -> None:
    """Validate every :func:`param` field of a frozen dataclass instance in place."""
    cls = type(obj).__name__
    for f in dataclasses.fields(obj):
        if "unit" not in f.metadata:
            continue
        v = check_value(f"{cls}.{f.name}", getattr(obj, f.name), f.metadata)
        object.__setattr__(obj, f.name, v)


def field_table(cls: type) -> list[dict[str, Any]]:
    """Rows (name, default, unit, range, source, doc) describing a parameter dataclass."""
    rows = []
    for f in dataclasses.fields(cls):
        if "unit" not in f.metadata:
            continue
        m = f.metadata
        rows.append(
            {
                "name": f.name,
                "default": f.default,
                "unit": m["unit"],
                "range": describe_range(m),
                "source": m["source"],
                "doc": m["doc"],
            }
        )
    return rows

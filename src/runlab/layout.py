"""Named layouts of the flat arrays that compiled code shares: each field declared once.

A compiled path that needs a flat float array (numba passes those fastest) declares its
layout here, field by field with its size, and reads it by name::

    STATE = layout("LoopState", t=1, mode=1, anchor=2)
    S[STATE.anchor + 1]  # the anchor's y

The indices are generated in declaration order, so adding a field never renumbers by hand.
A layout is a named tuple of ints, which numba freezes as a compile-time constant: reading
``STATE.anchor`` in compiled code costs nothing. ``size`` is the array's length.
"""

from __future__ import annotations

from typing import Any, NamedTuple


def layout(name: str, **sizes: int) -> Any:
    """The layout ``name`` with the given fields and their sizes, in order.

    Returns a named tuple of each field's first index, and ``size``, the total length.
    """
    fields: dict[str, int] = {}
    offset = 0
    for field, n in sizes.items():
        if not isinstance(n, int) or n < 1:
            raise ValueError(f"layout {name}: field {field!r} has size {n!r}, need an int >= 1")
        fields[field] = offset
        offset += n
    if "size" in fields:
        raise ValueError(f"layout {name}: 'size' is the layout's length, not a field name")
    fields["size"] = offset
    cls = NamedTuple(name, [(k, int) for k in fields])
    return cls(**fields)


def codes(name: str, *names: str) -> Any:
    """Named integer codes ``0, 1, ...`` (a layout of one-wide fields, without ``size``)."""
    cls = NamedTuple(name, [(k, int) for k in names])
    return cls(*range(len(names)))

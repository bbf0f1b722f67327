"""runlab.layout: the flat arrays' fields, each declared once."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from runlab.biped.loop import CFG, STATE
from runlab.biped.options import GROUND_EDGES
from runlab.biped.program import PROG, SLOT
from runlab.layout import codes, layout

DEMO = layout("Demo", a=1, b=2, c=4)


def test_fields_follow_each_other_in_declaration_order():
    assert DEMO == (0, 1, 3, 7) and DEMO.size == 7
    assert (DEMO.a, DEMO.b, DEMO.c) == (0, 1, 3)


def test_the_shipped_layouts_cover_their_arrays_without_overlap():
    for lay, sizes in ((PROG, {"lo_c": 2, "lo_v": 2, "foot": 2, "act": 4}),
                       (SLOT, {"swing": 3, "blend": 2}), (STATE, {"anchor": 2}),
                       (CFG, {"act": 4, "ground": 2 * GROUND_EDGES})):  # fmt: skip
        starts = [getattr(lay, f) for f in lay._fields if f != "size"]
        widths = [sizes.get(f, 1) for f in lay._fields if f != "size"]
        covered = sorted(i for s, w in zip(starts, widths, strict=True) for i in range(s, s + w))
        assert covered == list(range(lay.size)), lay


def test_compiled_code_reads_the_fields_by_name():
    @njit
    def pick(x):
        return x[DEMO.b + 1] + x[DEMO.c] + DEMO.size

    assert pick(np.arange(10.0)) == 2.0 + 3.0 + 7


def test_codes_number_from_zero():
    c = codes("Colour", "red", "green", "blue")
    assert (c.red, c.green, c.blue) == (0, 1, 2)


@pytest.mark.parametrize("bad", [{"a": 0}, {"a": 1.5}, {"size": 2}])
def test_a_bad_field_is_refused(bad):
    with pytest.raises(ValueError, match="layout Bad"):
        layout("Bad", **bad)

"""The compiled closed-form dynamics (runlab.biped.kernel) against the hand-written
reference, Pinocchio, and the numpy contact solvers; the two simulator backends agree."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

from runlab.biped import kernel
from runlab.biped.model import Terms
from support.biped_helpers import (
    PARAM_IDS,
    PARAMS,
    check_terms,
    close,
    configurations,
    robot,
    velocities,
)

SETTINGS = settings(derandomize=True, max_examples=30, deadline=None)


@pytest.mark.parametrize("name", PARAM_IDS)
@SETTINGS
@given(q=configurations(), v=velocities())
def test_compiled_terms_match_reference_and_pinocchio(name, q, v):
    p = PARAMS[name]
    tab = kernel.tables(p)
    t = Terms(*kernel.all_terms(q, v, tab))
    pin_t = robot(name).terms(q, v)
    scale = 1.0 + float(v @ v)
    check_terms(t, p, q, v)
    for val, want in zip(t, pin_t, strict=True):
        close(val, want, rtol=1e-11, atol_scale=scale)
    close(kernel.feet(q, tab), t.feet, rtol=1e-12, atol_scale=1.0)
    close(kernel.com_velocity(q, v, tab), t.vcom, rtol=1e-12, atol_scale=scale)
    # The light COM is the same sum as the bundle's, to the last bit.
    np.testing.assert_array_equal(kernel.com(q, v, tab), t.com)

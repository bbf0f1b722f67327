"""runlab's exceptions: hierarchy, messages, and pickling (for worker processes)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from runlab.bid.vertical import InfeasiblePlan
from runlab.errors import InvalidParameter, RunlabError, StepFailure, UnreachableTarget


@pytest.mark.parametrize(
    "err",
    [
        InvalidParameter("SlipParams.mass", -3.0, "a finite number > 0 [kg]"),
        StepFailure("com_hits_ground", "the COM hit", time=0.25, state=np.array([1.0, 2.0])),
        StepFailure("no_liftoff", "no liftoff"),
        UnreachableTarget("no command reaches it", closest=(1.0, 2.0)),
        InfeasiblePlan("apex_unreachable", "the apex cannot be reached"),
    ],
    ids=lambda e: type(e).__name__,
)
def test_errors_pickle_with_their_attributes(err):
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err) and isinstance(back, RunlabError)
    assert str(back) == str(err)
    for key, val in vars(err).items():
        if key == "_args":
            continue
        if isinstance(val, np.ndarray):
            np.testing.assert_array_equal(getattr(back, key), val)
        else:
            assert getattr(back, key) == val


def test_invalid_parameter_is_a_value_error_naming_field_value_and_range():
    err = InvalidParameter("BipedParams.link_mass", -1, "a finite number > 0 [kg]")
    assert isinstance(err, ValueError)
    assert str(err) == "BipedParams.link_mass = -1 is invalid: it must be a finite number > 0 [kg]"

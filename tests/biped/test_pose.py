"""The pose checks both biped loops run (runlab.biped.pose)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, seed, settings
from hypothesis import strategies as st

from runlab.biped import SimOptions
from runlab.biped.coordinates import LEG_JOINTS, TH, Y
from runlab.biped.pose import POSE, pose_check, pose_failure

OPT = SimOptions()
GROUND = np.array([0.3, 0.05])


def _reference(q, feet, mode):
    """The checks in their documented order, written plainly."""
    if abs(q[TH]) > OPT.max_pitch:
        return POSE.pitch
    if q[Y] < OPT.min_hip_height:
        return POSE.hip
    for leg in (0, 1):
        floor = 0.05 if feet[leg, 0] >= 0.3 else 0.0
        if leg != mode and feet[leg, 1] < floor - 1e-6:
            return POSE.foot
    for ia, ib in LEG_JOINTS:
        if not OPT.leg_margin <= q[ia] - q[ib] <= math.pi - OPT.leg_margin:
            return POSE.leg
    return POSE.ok


@seed(22)
@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-4.0, 4.0), min_size=7, max_size=7),
       st.lists(st.floats(-0.2, 0.6), min_size=4, max_size=4), st.sampled_from([-1, 0, 1]))
def test_the_first_failed_check_in_order(qs, fs, mode):
    q, feet = np.array(qs), np.array(fs).reshape(2, 2)
    got = pose_check(q, feet, mode, GROUND, OPT.max_pitch, OPT.min_hip_height, OPT.leg_margin,
                     True)[0]  # fmt: skip
    assert got == _reference(q, feet, mode)


def test_the_messages_name_the_values():
    q = np.array([0.0, 0.9, 0.0, 0.5, -0.9, 0.5, -0.9])
    assert pose_failure(q, OPT) is None
    q[TH] = math.radians(50.0)
    assert pose_failure(q, OPT) == ("pitch_limit", "|pitch| = 50.0 deg > 45 deg")
    q[TH], q[Y] = 0.0, 0.1
    assert pose_failure(q, OPT) == ("hip_too_low", "hip height 0.100 m < 0.15 m")
    q[Y] = 0.9
    feet = np.array([[0.0, -0.01], [0.0, 0.2]])
    assert pose_failure(q, OPT, feet, 1)[0] == "foot_below_ground"
    assert pose_failure(q, OPT, feet, 0) is None  # the stance foot may be on the ground
    q[4] = 0.49
    assert pose_failure(q, OPT) == ("leg_singular", "leg 0 extended (a - b = 0.010 rad)")

# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Shared field fillers: exact values, float64 arrays rclpy accepts as they are."""
import array

from geometry_msgs.msg import Vector3
from hypothesis import given
from hypothesis import strategies as st
from msg_adapters.fields import doubles, set_xyz
import numpy as np
from sensor_msgs.msg import JointState


@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), min_size=3,
                max_size=3))
def test_set_xyz_copies_the_three_values(values):
    v = Vector3()
    set_xyz(v, np.array(values))
    assert (v.x, v.y, v.z) == tuple(values)


def test_doubles_flattens_in_c_order_and_a_message_takes_it():
    a = np.arange(6, dtype=np.float32).reshape(2, 3).T     # not contiguous, not float64
    out = doubles(a)
    assert isinstance(out, array.array) and out.typecode == 'd'
    assert list(out) == [0.0, 3.0, 1.0, 4.0, 2.0, 5.0]
    msg = JointState()
    msg.position = out
    assert list(msg.position) == list(out)

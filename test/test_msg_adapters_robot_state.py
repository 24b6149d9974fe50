# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""RobotStateMessages: reused messages carry exactly what the one-shot adapters do."""
import math

from footstep_planner.types import ComState, ImuSample, JointStateSample, WrenchSample, ZmpSample
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
import msg_adapters as ma
import numpy as np
import pytest

NAMES = tuple(f'j{i}' for i in range(12))
vec = lambda n: arrays(np.float64, n, elements=st.floats(-1e3, 1e3))  # noqa: E731


@given(vec(12), vec(12), vec(3), vec(3), vec(3), st.floats(0, 1e5))
def test_each_refill_equals_a_fresh_message(q, dq, a, b, c, t):
    msgs = ma.RobotStateMessages(NAMES, 'odom')
    js = JointStateSample(t, NAMES, q, dq)
    assert msgs.joint_state(js) == ma.joint_state_sample_to_msg(js)
    w = WrenchSample(t, 'lfsensor', a, b)
    assert msgs.wrench(w) == ma.wrench_sample_to_msg(w)
    imu = ImuSample(t, 'imu_link', np.array([0.0, 0.0, 0.0, 1.0]), a, b)
    assert msgs.imu(imu) == ma.imu_sample_to_msg(imu)
    com = ComState(t, a, c)
    assert msgs.com_state(com) == ma.com_state_to_odometry(com, 'odom')
    z = ZmpSample(t, c)
    assert msgs.zmp(z) == ma.zmp_to_point(z, 'odom')


def test_messages_are_reused_and_separate_per_sensor():
    msgs = ma.RobotStateMessages(NAMES)
    left = msgs.wrench(WrenchSample(0.0, 'lfsensor', np.zeros(3), np.zeros(3)))
    right = msgs.wrench(WrenchSample(0.0, 'rfsensor', np.ones(3), np.zeros(3)))
    assert left is not right and left.header.frame_id == 'lfsensor'
    again = msgs.wrench(WrenchSample(1.0, 'lfsensor', np.ones(3), np.zeros(3)))
    assert again is left and again.wrench.force.x == 1.0


def test_non_finite_or_mismatched_samples_are_refused():
    msgs = ma.RobotStateMessages(NAMES)
    with pytest.raises(ma.AdapterError, match='non-finite'):
        msgs.com_state(ComState(0.0, np.array([0.0, math.nan, 0.0]), np.zeros(3)))
    with pytest.raises(ma.AdapterError, match='names'):
        msgs.joint_state(JointStateSample(0.0, NAMES[::-1], np.zeros(12), np.zeros(12)))
    with pytest.raises(ma.AdapterError):
        msgs.joint_state(JointStateSample(0.0, NAMES, np.zeros(12), np.full(12, math.inf)))

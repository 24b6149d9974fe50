# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Start-up sole positions from joints and COM: geometry of the standing robot."""
from footstep_planner.runtime.sole_estimator import SoleEstimator
from footstep_planner.types import JointStateSample
import hrp3l_description as hrp
from hypothesis import given, settings
from hypothesis import strategies as st
import numpy as np

EST = SoleEstimator()


def _joints(q=None, order=None):
    names = list(hrp.JOINT_NAMES)
    q = hrp.standing_leg_angles() if q is None else q
    order = range(len(names)) if order is None else order
    return JointStateSample(0.0, tuple(names[i] for i in order),
                            np.array([q[i] for i in order]), np.zeros(len(names)))


def test_standing_soles_are_hip_width_apart_and_symmetric_about_the_com():
    left, right = EST.soles_xy(_joints(), np.array([0.0, 0.0, 0.62]))
    assert abs(left[1] - right[1] - 2 * hrp.HIP_OFFSET_Y_M) < 1e-9
    assert abs(left[1] + right[1]) < 1e-9          # the COM midway between the feet
    assert abs(left[0] - right[0]) < 1e-9 and abs(left[0]) < 0.05


@settings(max_examples=30, deadline=None)
@given(x=st.floats(-5, 5), y=st.floats(-5, 5), seed=st.integers(0, 1000))
def test_soles_move_with_the_com_and_ignore_the_joint_order(x, y, seed):
    base = EST.soles_xy(_joints(), np.array([0.0, 0.0, 0.62]))
    order = np.random.default_rng(seed).permutation(len(hrp.JOINT_NAMES))
    moved = EST.soles_xy(_joints(order=order), np.array([x, y, 0.62]))
    for a, b in zip(base, moved):
        np.testing.assert_allclose(b - a, (x, y), atol=1e-9)


def test_a_leg_swung_forward_puts_its_sole_ahead():
    q = hrp.standing_leg_angles().copy()
    names = list(hrp.JOINT_NAMES)
    q[names.index('l_hip_pitch')] -= 0.3            # y-axis pitch: negative swings forward
    left, right = EST.soles_xy(_joints(q), np.zeros(3))
    # about thigh + shank times 0.3 rad ahead of the stance sole, the COM between them
    assert 0.12 < left[0] - right[0] < 0.18 and right[0] < 0.0 < left[0]

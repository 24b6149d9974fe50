# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""sim/ground_truth: the MuJoCo driver's truth of the waist through Odometry and back."""
from dataclasses import replace
import math

import msg_adapters as ma
import numpy as np
import pytest


@pytest.fixture(scope='module')
def pushed(model):
    """Return a MuJoCo robot 0.15 s into a sideways-and-forward push: the waist moves and turns."""
    from footstep_planner.bridge.drivers.mujoco.driver import MujocoDriver
    d = MujocoDriver(model=model)
    d.enable()
    d.apply_push([250.0, 200.0, 0.0], 0.1)
    for _ in range(150):
        d.step(0.001)
    return d


def test_round_trip_gives_back_the_drivers_truth(pushed):
    truth = pushed.ground_truth()
    assert np.linalg.norm(truth.base_linear_velocity) > 0.01    # a state worth the test
    assert np.linalg.norm(truth.base_angular_velocity) > 0.01
    msg = ma.ground_truth_to_odometry(truth, 12.345, 'odom')
    assert msg.header.frame_id == 'odom' and msg.child_frame_id == 'base_link'
    back = ma.odometry_to_base_truth(msg, 'odom')
    assert back.stamp_s == pytest.approx(12.345, abs=1e-9)
    np.testing.assert_allclose(back.position, truth.base_position, atol=1e-12)
    np.testing.assert_allclose(back.orientation_xyzw, truth.base_quat_xyzw, atol=1e-12)
    np.testing.assert_allclose(back.linear_velocity, truth.base_linear_velocity, atol=1e-12)
    np.testing.assert_allclose(back.angular_velocity, truth.base_angular_velocity, atol=1e-12)
    np.testing.assert_allclose(back.rotation(), pushed.data.xmat[pushed._base].reshape(3, 3),
                               atol=1e-12)


def test_the_twist_is_expressed_in_base_link_as_mujoco_reports_it(pushed):
    import mujoco
    msg = ma.ground_truth_to_odometry(pushed.ground_truth(), 1.0)
    local = np.zeros(6)   # MuJoCo's own: (angular, linear) at the body frame, in that frame
    mujoco.mj_objectVelocity(pushed.model, pushed.data, mujoco.mjtObj.mjOBJ_XBODY,
                             pushed._base, local, 1)
    t = msg.twist.twist
    np.testing.assert_allclose([t.linear.x, t.linear.y, t.linear.z], local[3:], atol=1e-9)
    np.testing.assert_allclose([t.angular.x, t.angular.y, t.angular.z], local[:3], atol=1e-9)


def test_filling_in_place_reuses_the_message(pushed):
    from nav_msgs.msg import Odometry
    msg = Odometry()
    assert ma.fill_ground_truth_odometry(msg, pushed.ground_truth(), 2.0) is msg
    assert msg.header.stamp.sec == 2


@pytest.mark.parametrize('field, value, match', [
    ('base_position', np.array([math.nan, 0.0, 0.6]), 'position'),
    ('base_quat_xyzw', np.array([0.0, 0.0, 0.0, 2.0]), 'unit quaternion'),
    ('base_linear_velocity', np.zeros(2), 'expected 3'),
    ('base_angular_velocity', np.array([0.0, math.inf, 0.0]), 'angular')])
def test_bad_truth_never_goes_on_the_wire(pushed, field, value, match):
    with pytest.raises(ma.AdapterError, match=match):
        ma.ground_truth_to_odometry(replace(pushed.ground_truth(), **{field: value}), 1.0)


def test_a_message_of_another_frame_is_refused(pushed):
    msg = ma.ground_truth_to_odometry(pushed.ground_truth(), 1.0, 'odom')
    with pytest.raises(ma.AdapterError, match='header.frame_id'):
        ma.odometry_to_base_truth(msg, 'map')
    msg.child_frame_id = 'com'
    with pytest.raises(ma.AdapterError, match='child_frame_id'):
        ma.odometry_to_base_truth(msg)
    msg.child_frame_id = 'base_link'
    msg.pose.pose.orientation.w = 0.5
    with pytest.raises(ma.AdapterError, match='unit quaternion'):
        ma.odometry_to_base_truth(msg)

# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Mock force sensors and IMU: the wrenches reproduce the ZMP and the load."""
from footstep_planner.bridge.drivers.mock.sensors import (imu_reading, split_ground_reaction,
                                                          wrench_in_sensor_frame,
                                                          zmp_from_wrenches)
from hypothesis import given
from hypothesis import strategies as st
import numpy as np
import pinocchio as pin
import pytest

small = st.floats(-0.1, 0.1)


def sensor(x, y, yaw, z=0.055):
    return pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.array([x, y, z]))


@given(small, small, st.floats(-0.05, 0.05), st.floats(-0.5, 0.5), st.floats(-100, 100),
       st.floats(-100, 100))
def test_double_support_split_reproduces_the_zmp_and_the_total(px, py, dx, yaw, fx, fy):
    centres = {'left': np.array([0.02 + dx, 0.09]), 'right': np.array([0.02, -0.09])}
    total = np.array([fx, fy, 519.75])
    shares = split_ground_reaction([px, py], total, centres)
    np.testing.assert_allclose(shares['left'][0] + shares['right'][0], total, atol=1e-9)
    assert shares['left'][0][2] >= 0 and shares['right'][0][2] >= 0
    poses = {'left': sensor(centres['left'][0], 0.09, yaw),
             'right': sensor(0.02, -0.09, -yaw)}
    wrenches = [(*wrench_in_sensor_frame(f, cop, poses[s]), poses[s])
                for s, (f, cop) in shares.items()]
    np.testing.assert_allclose(zmp_from_wrenches(wrenches), [px, py], atol=1e-9)


def test_single_support_takes_everything_at_the_zmp():
    shares = split_ground_reaction([0.03, 0.1], [1.0, 2.0, 500.0], {'left': [0.0, 0.09]})
    f, cop = shares['left']
    np.testing.assert_array_equal(f, [1.0, 2.0, 500.0])
    np.testing.assert_array_equal(cop, [0.03, 0.1, 0.0])


def test_torque_is_the_moment_about_the_sensor():
    # 100 N straight up, 0.05 m ahead of an unrotated sensor: tau_y = -0.05 * 100
    f, tau = wrench_in_sensor_frame(np.array([0.0, 0.0, 100.0]), np.array([0.05, 0.0, 0.0]),
                                    sensor(0.0, 0.0, 0.0))
    np.testing.assert_allclose(tau, [0.0, -5.0, 0.0], atol=1e-12)
    with pytest.raises(ValueError):
        zmp_from_wrenches([(np.zeros(3), np.zeros(3), sensor(0, 0, 0))])


def test_imu_reading_standing_and_turning():
    rot0 = np.eye(3)
    rot1 = pin.rpy.rpyToMatrix(0.0, 0.0, 0.001)
    quat, gyro, acc = imu_reading(rot0, rot1, [0.5, 0.0, 0.0], 0.001, 9.81)
    np.testing.assert_allclose(gyro, [0.0, 0.0, 1.0], atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(quat), 1.0)
    np.testing.assert_allclose(acc, rot1.T @ [0.5, 0.0, 9.81])

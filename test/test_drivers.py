# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""Driver selection, the MotorDriver contract and the real-robot placeholder."""
from footstep_planner.bridge.drivers import (DriverError, DRIVERS, DriverUnavailableError,
                                             make_driver, MotorDriver)
from footstep_planner.bridge.drivers.hrp3l import Hrp3lDriver
import numpy as np
import pytest


def test_the_real_driver_says_what_is_missing():
    with pytest.raises(DriverUnavailableError, match='SDK') as info:
        make_driver('hrp3l')
    assert 'driver: mock' in str(info.value)
    with pytest.raises(DriverUnavailableError):
        Hrp3lDriver()


def test_known_drivers_and_unknown_names():
    assert set(DRIVERS) == {'mock', 'hrp3l', 'mujoco'}
    with pytest.raises(DriverError, match='known: mock, hrp3l, mujoco'):
        make_driver('gazebo')


class Minimal(MotorDriver):
    joint_names = ('a', 'b')

    def __init__(self):
        self._on = False

    def enable(self):
        self._on = True

    def disable(self):
        self._on = False

    @property
    def enabled(self):
        return self._on

    def write_positions(self, positions_rad):
        self.last = self._checked_command(positions_rad)

    def step(self, dt_s):
        pass

    def read_joints(self):
        return None

    def read_wrenches(self):
        return None, None

    def read_imu(self):
        return None


def test_base_class_defaults_and_command_check():
    d = Minimal()
    assert d.read_estimate() is None and d.status() == {}
    with pytest.raises(DriverError, match='pushes'):
        d.apply_push([1.0, 0.0, 0.0], 0.1)
    d.write_positions([0.1, 0.2])
    np.testing.assert_array_equal(d.last, [0.1, 0.2])
    for bad in ([0.1], [0.1, np.nan]):
        with pytest.raises(DriverError):
            d.write_positions(bad)
    d.enable()
    d.close()
    assert not d.enabled
    with pytest.raises(TypeError):
        MotorDriver()  # abstract

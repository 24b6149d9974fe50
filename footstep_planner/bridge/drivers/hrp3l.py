# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Placeholder for the real HRP3L-JSK driver (``driver: hrp3l``).

The robot is driven through its vendor control software (the JSK/Kawada real-time
controller: servo power, 1 kHz joint position references, 6-axis force sensors at the
ankles, accelerometer and fibre-optic gyro in the waist; paper section V). That SDK is not
available on this machine, so constructing this driver fails immediately with a message
naming what is missing, rather than starting a bridge that would silently do nothing.

To implement it: subclass :class:`~footstep_planner.bridge.drivers.base.MotorDriver`, open the SDK
connection in ``__init__``, map ``write_positions``/``step`` onto the SDK's reference write
and cycle, and the reads onto its sensor buffers (units as documented in ``base.py``).
"""
from __future__ import annotations

from footstep_planner.bridge.drivers.base import DriverUnavailableError, MotorDriver

SDK_MODULE = 'hrp3l_sdk'


class Hrp3lDriver(MotorDriver):
    """The real robot. Not available here: the constructor always raises."""

    def __init__(self, **_params):
        try:
            __import__(SDK_MODULE)
            found = True
        except ImportError:
            found = False
        if not found:
            raise DriverUnavailableError(
                f"driver 'hrp3l' needs the HRP3L-JSK robot SDK (Python module '{SDK_MODULE}' "
                'and the real-time controller it talks to), which is not installed on this '
                "machine; use 'driver: mock' for the simulated robot")
        raise DriverUnavailableError(  # an SDK was found but no binding is written yet
            f"driver 'hrp3l': the SDK module '{SDK_MODULE}' was found but this package has no "
            'binding for it yet (see footstep_planner/bridge/drivers/hrp3l.py)')

    # The abstract methods are never reached (construction fails); defined for completeness.
    def enable(self):  # pragma: no cover
        raise DriverUnavailableError('hrp3l driver not available')

    def disable(self):  # pragma: no cover
        pass

    @property
    def enabled(self):  # pragma: no cover
        return False

    def write_positions(self, positions_rad):  # pragma: no cover
        raise DriverUnavailableError('hrp3l driver not available')

    def step(self, dt_s):  # pragma: no cover
        raise DriverUnavailableError('hrp3l driver not available')

    def read_joints(self):  # pragma: no cover
        raise DriverUnavailableError('hrp3l driver not available')

    def read_wrenches(self):  # pragma: no cover
        raise DriverUnavailableError('hrp3l driver not available')

    def read_imu(self):  # pragma: no cover
        raise DriverUnavailableError('hrp3l driver not available')

# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The motor-driver interface the hardware bridge talks to (numpy only, no rclpy).

Shaped like upkie's ``Backend``: the bridge owns the loop and, once per control period,
writes the joint position targets, advances the driver by the elapsed time and reads the
sensors back. A driver is either a simulation
(:class:`~footstep_planner.bridge.drivers.mock.driver.MockDriver`) or real hardware behind a
vendor SDK; the bridge cannot tell them apart.

Conventions: joints in ``joint_names`` order (rad, rad/s); force sensors report the wrench
the ground exerts on each foot, expressed in the sensor frame (N, N m); the IMU reports the
waist orientation (x, y, z, w), angular velocity (rad/s, IMU frame) and specific force
(m/s^2, IMU frame: +g upwards when standing still). Reads return our own dataclasses
(``footstep_planner.types``) stamped with the driver's clock (s).
"""
from __future__ import annotations

from abc import ABC, abstractmethod

from footstep_planner.exceptions import FootstepPlannerError
from footstep_planner.types import ComState, ImuSample, JointStateSample, WrenchSample, ZmpSample
import numpy as np

PUSH_PROFILES = ('half_sine', 'constant')


class DriverError(FootstepPlannerError, RuntimeError):
    """The driver cannot do what was asked (hardware fault, bad command, wrong state)."""


class DriverUnavailableError(DriverError):
    """The driver cannot be constructed here (e.g. the robot's SDK is not installed)."""


class MotorDriver(ABC):
    """
    Servo enable/disable, joint position commands, joint/force/IMU readings.

    Subclasses must never move a joint while disabled, and must refuse (DriverError) a
    command that is not finite or has the wrong length, whatever the caller checked before.
    Every joint array is in ``joint_names`` order; every reading is stamped with the
    driver's clock (s).
    """

    #: joint names (tuple of str), the order of every joint array
    joint_names: tuple = ()

    # --- servo power --------------------------------------------------------------------
    @abstractmethod
    def enable(self) -> None:
        """
        Power the servos; they hold the current measured position until commanded.

        Raises:
            DriverError: the hardware refuses (fault, e-stop pressed).

        """

    @abstractmethod
    def disable(self) -> None:
        """Cut servo power (the joints go limp on a real robot)."""

    @property
    @abstractmethod
    def enabled(self) -> bool:
        """Whether the servos are powered."""

    # --- the control period --------------------------------------------------------------
    @abstractmethod
    def write_positions(self, positions_rad: np.ndarray) -> None:
        """
        Set the joint position targets; ignored while disabled.

        Args:
            positions_rad: targets (rad), shape ``(len(joint_names),)``.

        Raises:
            DriverError: a target is not finite or the shape is wrong.

        """

    @abstractmethod
    def step(self, dt_s: float) -> None:
        """
        Advance by ``dt_s``: a simulation integrates, hardware exchanges one cycle.

        Args:
            dt_s: time since the last step (s), > 0.

        Raises:
            DriverError: a hardware fault during the cycle.

        """

    # --- sensors ------------------------------------------------------------------------
    @abstractmethod
    def read_joints(self) -> JointStateSample:
        """
        Read the joints.

        Returns:
            JointStateSample: measured positions (rad) and velocities (rad/s).

        """

    @abstractmethod
    def read_wrenches(self) -> tuple:
        """
        Read the ankle force sensors.

        Returns:
            ``(left, right)`` WrenchSample: the ground's wrench on each foot (N, N m),
            in the sensor frames.

        """

    @abstractmethod
    def read_imu(self) -> ImuSample:
        """
        Read the waist IMU.

        Returns:
            ImuSample: orientation (x, y, z, w), angular velocity (rad/s) and specific
            force (m/s^2), both in the IMU frame.

        """

    def read_estimate(self) -> tuple | None:
        """
        Read the robot's state estimator, if it has one.

        Returns:
            ``(ComState, ZmpSample)`` (m, m/s, world frame), or None without an estimator:
            then the bridge does not publish ``com_state`` / ``zmp``.

        """
        return None

    def apply_push(self, force_n, duration_s: float, profile: str = 'half_sine') -> None:
        """
        Apply an external push on the COM (simulations only; real drivers refuse it).

        Args:
            force_n: force (N, world frame): the peak for ``half_sine``, else the value.
            duration_s: how long the push lasts (s).
            profile: one of ``PUSH_PROFILES``.

        Raises:
            DriverError: always, unless the driver simulates pushes.

        """
        raise DriverError(f'{type(self).__name__} cannot apply simulated pushes')

    def status(self) -> dict:
        """Return driver-specific figures for diagnostics ({key: number or str})."""
        return {}

    def close(self) -> None:
        """Release the hardware (disables the servos by default)."""
        self.disable()

    # --- helpers for subclasses ---------------------------------------------------------
    def _checked_command(self, positions_rad) -> np.ndarray:
        q = np.asarray(positions_rad, dtype=np.float64)
        if q.shape != (len(self.joint_names),):
            raise DriverError(f'position command of shape {q.shape}, expected '
                              f'({len(self.joint_names)},)')
        if not np.isfinite(q).all():
            raise DriverError('non-finite position command refused')
        return q


__all__ = ['ComState', 'DriverError', 'DriverUnavailableError', 'ImuSample', 'JointStateSample',
           'MotorDriver', 'PUSH_PROFILES', 'WrenchSample', 'ZmpSample']

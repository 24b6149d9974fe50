# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Preallocated state messages for a publisher running at the control rate.

Building a fresh ``Odometry`` or ``Imu`` is costly in rclpy (covariance arrays, nested
sub-messages), and a 1 kHz publisher of six topics would spend a good part of its period on
it (figures in the design note doc/design/bags_demo.md).
:class:`RobotStateMessages` builds each message once and rewrites its fields in place from
our sample types (rclpy serialises on ``publish``, so reuse after publishing is safe).
Every value is checked finite first: a diverged simulation raises AdapterError instead of
publishing NaN. Units as in :mod:`msg_adapters.inputs`.
"""
from __future__ import annotations

import math

from geometry_msgs.msg import PointStamped, WrenchStamped
from msg_adapters.errors import AdapterError
from msg_adapters.fields import doubles, set_xyz
from msg_adapters.inputs import COM_CHILD_FRAME
from msg_adapters.stamps import fill_stamp
from nav_msgs.msg import Odometry
import numpy as np
from sensor_msgs.msg import Imu, JointState


def _finite(what: str, *arrays_) -> None:
    for a in arrays_:
        if not np.isfinite(a).all():
            raise AdapterError(f'{what}: non-finite value(s) {np.asarray(a).tolist()}')


class RobotStateMessages:
    """One reusable message per state topic; each method refills and returns it."""

    def __init__(self, joint_names, frame_id: str = 'odom'):
        self.frame_id = frame_id
        self._joints = JointState()
        self._joints.name = list(joint_names)
        self._n = len(self._joints.name)
        self._wrenches: dict = {}   # frame id -> its WrenchStamped
        self._imu = Imu()
        self._odom = Odometry()
        self._odom.header.frame_id = frame_id
        self._odom.child_frame_id = COM_CHILD_FRAME
        self._odom.pose.pose.orientation.w = 1.0
        self._zmp = PointStamped()
        self._zmp.header.frame_id = frame_id

    def joint_state(self, s) -> JointState:
        """
        Return the JointState of a JointStateSample whose names are this object's, in order.

        Raises:
            AdapterError: other names, arrays of another length, or a non-finite value.

        """
        if tuple(s.names) != tuple(self._joints.name):
            raise AdapterError('joint_state: names differ from the preallocated message')
        _finite('joint_state', s.positions, s.velocities)
        if len(s.positions) != self._n or len(s.velocities) != self._n:
            raise AdapterError(f'joint_state: expected {self._n} positions and velocities')
        msg = self._joints
        fill_stamp(msg.header.stamp, s.stamp_s)
        msg.position = doubles(s.positions)
        msg.velocity = doubles(s.velocities)
        return msg

    def wrench(self, s) -> WrenchStamped:
        """
        Return the WrenchStamped of a WrenchSample (one reusable message per sensor frame).

        Raises:
            AdapterError: a non-finite value.

        """
        _finite(f'wrench {s.frame_id}', s.force, s.torque)
        msg = self._wrenches.get(s.frame_id)
        if msg is None:
            msg = self._wrenches[s.frame_id] = WrenchStamped()
            msg.header.frame_id = s.frame_id
        fill_stamp(msg.header.stamp, s.stamp_s)
        set_xyz(msg.wrench.force, s.force)
        set_xyz(msg.wrench.torque, s.torque)
        return msg

    def imu(self, s) -> Imu:
        """
        Return the Imu of an ImuSample (covariances zero: unknown).

        Raises:
            AdapterError: a non-finite value.

        """
        _finite('imu', s.orientation_xyzw, s.angular_velocity, s.linear_acceleration)
        msg = self._imu
        fill_stamp(msg.header.stamp, s.stamp_s)
        msg.header.frame_id = s.frame_id
        o = msg.orientation
        q = s.orientation_xyzw
        o.x, o.y, o.z, o.w = float(q[0]), float(q[1]), float(q[2]), float(q[3])
        set_xyz(msg.angular_velocity, s.angular_velocity)
        set_xyz(msg.linear_acceleration, s.linear_acceleration)
        return msg

    def com_state(self, s) -> Odometry:
        """
        Return the Odometry (child frame ``com``) of a ComState, in ``frame_id``.

        Raises:
            AdapterError: a non-finite value.

        """
        _finite('com_state', s.position, s.velocity)
        msg = self._odom
        fill_stamp(msg.header.stamp, s.stamp_s)
        set_xyz(msg.pose.pose.position, s.position)
        set_xyz(msg.twist.twist.linear, s.velocity)
        return msg

    def zmp(self, s) -> PointStamped:
        """
        Return the PointStamped of a ZmpSample, in ``frame_id``.

        Raises:
            AdapterError: a non-finite value or stamp.

        """
        _finite('zmp', s.position)
        if not math.isfinite(s.stamp_s):
            raise AdapterError('zmp: non-finite stamp')
        msg = self._zmp
        fill_stamp(msg.header.stamp, s.stamp_s)
        set_xyz(msg.point, s.position)
        return msg

# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
The simulator's truth of the waist on ``sim/ground_truth``: nav_msgs/Odometry <-> BaseTruth.

Kept apart from the robot's own estimate (``com_state``): it is published by the bridge only
when its driver is a simulation with a ``ground_truth()`` (MuJoCo), recorded, and used only
to judge a run, never by the planner or the stabiliser.

Convention (nav_msgs/Odometry as its definition says): ``header.frame_id`` is the world
frame (``odom``), ``child_frame_id`` is ``base_link``; the pose is ``base_link`` in the
world (m, unit quaternion), the twist is ``base_link``'s linear (m/s) and angular (rad/s)
velocity relative to the world, *expressed in ``base_link``* (the child frame; Pinocchio's
free-flyer velocity convention too). ``footstep_planner.types.BaseTruth`` carries both
velocities expressed in the world frame; the adapters rotate between the two.
"""
from __future__ import annotations

from footstep_planner.types import BaseTruth, quat_xyzw_to_matrix
from msg_adapters.errors import AdapterError
from msg_adapters.fields import set_xyz
from msg_adapters.stamps import fill_stamp, time_to_s
from nav_msgs.msg import Odometry
import numpy as np

BASE_FRAME = 'base_link'
#: a quaternion whose norm differs from 1 by more than this is refused
QUAT_NORM_TOLERANCE = 1e-6


def _checked(position, quat, linear, angular) -> tuple:
    arrays = tuple(np.asarray(a, dtype=np.float64).reshape(-1) for a in
                   (position, quat, linear, angular))
    for what, a, n in zip(('position', 'orientation', 'linear velocity', 'angular velocity'),
                          arrays, (3, 4, 3, 3)):
        if a.shape != (n,):
            raise AdapterError(f'ground truth {what}: expected {n} values, got {a.shape}')
        if not np.isfinite(a).all():
            raise AdapterError(f'ground truth {what}: non-finite value(s) {a.tolist()}')
    if abs(float(np.linalg.norm(arrays[1])) - 1.0) > QUAT_NORM_TOLERANCE:
        raise AdapterError(f'ground truth orientation: not a unit quaternion {arrays[1].tolist()}')
    return arrays


def fill_ground_truth_odometry(msg: Odometry, truth, stamp_s: float,
                               frame_id: str = 'odom') -> Odometry:
    """
    Write the simulator's truth of the waist into ``msg`` in place (no allocation) and return it.

    Args:
        msg: the Odometry to fill (reused at the publishing rate).
        truth: a ``GroundTruth`` of ``MujocoDriver.ground_truth()`` (or anything with its
            ``base_position`` m, ``base_quat_xyzw``, ``base_linear_velocity`` m/s and
            ``base_angular_velocity`` rad/s, velocities in the world frame).
        stamp_s: the header stamp (s, the bridge clock: the other state topics' stamp).
        frame_id: the world frame of the header.

    Raises:
        AdapterError: a non-finite value, arrays of the wrong length, or a quaternion that
            is not of unit norm.

    """
    p, q, v, w = _checked(truth.base_position, truth.base_quat_xyzw,
                          truth.base_linear_velocity, truth.base_angular_velocity)
    rot_t = quat_xyzw_to_matrix(q).T
    fill_stamp(msg.header.stamp, stamp_s)
    msg.header.frame_id = frame_id
    msg.child_frame_id = BASE_FRAME
    set_xyz(msg.pose.pose.position, p)
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = float(q[0]), float(q[1]), float(q[2]), float(q[3])
    set_xyz(msg.twist.twist.linear, rot_t @ v)     # expressed in base_link (the child)
    set_xyz(msg.twist.twist.angular, rot_t @ w)
    return msg


def ground_truth_to_odometry(truth, stamp_s: float, frame_id: str = 'odom') -> Odometry:
    """
    Return a new Odometry of the simulator's truth of the waist (see the module's convention).

    Args:
        truth: as for :func:`fill_ground_truth_odometry`.
        stamp_s: the header stamp (s).
        frame_id: the world frame of the header.

    Raises:
        AdapterError: as :func:`fill_ground_truth_odometry`.

    """
    return fill_ground_truth_odometry(Odometry(), truth, stamp_s, frame_id)


def odometry_to_base_truth(msg: Odometry, frame_id: str | None = None) -> BaseTruth:
    """
    Read the simulator's truth of the waist from an Odometry of child frame ``base_link``.

    Args:
        msg: the ``nav_msgs/Odometry`` of ``sim/ground_truth``.
        frame_id: the header frame it must have (None: any).

    Returns:
        The :class:`BaseTruth` (velocities rotated into the world frame).

    Raises:
        AdapterError: another child or header frame, a non-finite value or a quaternion
            that is not of unit norm.

    """
    if msg.child_frame_id != BASE_FRAME:
        raise AdapterError(f"ground truth: child_frame_id is '{msg.child_frame_id}', "
                           f"expected '{BASE_FRAME}'")
    if frame_id is not None and msg.header.frame_id != frame_id:
        raise AdapterError(f"ground truth: header.frame_id is '{msg.header.frame_id}', "
                           f"expected '{frame_id}'")
    pose, twist = msg.pose.pose, msg.twist.twist
    o = pose.orientation
    p, q, v, w = _checked(_xyz(pose.position), (o.x, o.y, o.z, o.w), _xyz(twist.linear),
                          _xyz(twist.angular))
    rot = quat_xyzw_to_matrix(q)
    return BaseTruth(time_to_s(msg.header.stamp), p, q, rot @ v, rot @ w)


def _xyz(v) -> tuple:
    return (v.x, v.y, v.z)

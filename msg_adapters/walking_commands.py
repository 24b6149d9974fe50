# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Walking commands from ROS messages: ``cmd_vel`` (Twist) and ``footstep_goal`` (Path).

* ``geometry_msgs/Twist`` -> ``(vx m/s, vy m/s, yaw rate rad/s)``: ``linear.x``,
  ``linear.y``, ``angular.z`` (REP-103: x forward, y left, counter-clockwise yaw), the
  fields of ``walking.VelocityCommand`` in its order; the other three components are not
  a biped's to follow and must be zero.
* ``nav_msgs/Path`` -> ``[(side, (x m, y m, yaw rad))]``: one goal sole pose per pose,
  the side from the pose's ``header.frame_id`` (``l_sole`` / ``r_sole``, as
  ``planned_footsteps`` writes them), the position in the path's frame (the planner's
  world frame), the yaw from the quaternion (which must be a rotation about z: a sole
  stands flat on the floor).

Plain tuples, not ``footstep_planner.walking`` types: the adapters import our types
only (the import contracts, setup.cfg); ``Walker.start`` and ``goal_poses`` take them as
they are. A zero Twist means stop, a non-zero one start (or a new command); an empty
Path means stop (``is_stop``).
"""
from __future__ import annotations

import math

from geometry_msgs.msg import Twist
from msg_adapters.errors import AdapterError
from msg_adapters.paths import pose_side
from nav_msgs.msg import Path

#: a unit quaternion's x, y beyond this (about 0.1 deg of tilt) is not a flat sole
_TILT_TOLERANCE = 1e-3
#: |q| - 1 beyond this is not a rotation
_NORM_TOLERANCE = 1e-3


def twist_to_velocity_command(msg: Twist) -> tuple:
    """
    Return the walking command ``(vx m/s, vy m/s, yaw rate rad/s)`` of a ``cmd_vel``.

    Args:
        msg: the Twist, in the robot's walking frame (x forward, y left).

    Returns:
        ``(linear.x, linear.y, angular.z)`` as floats.

    Raises:
        AdapterError: a non-finite component, or a non-zero ``linear.z``,
            ``angular.x`` or ``angular.y`` (a biped walks on the floor).

    """
    values = (msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y,
              msg.angular.z)
    if not all(math.isfinite(v) for v in values):
        raise AdapterError(f'cmd_vel: non-finite component in {values}')
    if msg.linear.z != 0.0 or msg.angular.x != 0.0 or msg.angular.y != 0.0:
        raise AdapterError('cmd_vel: linear.z, angular.x and angular.y must be 0 for walking, '
                           f'got {msg.linear.z}, {msg.angular.x}, {msg.angular.y}')
    return float(msg.linear.x), float(msg.linear.y), float(msg.angular.z)


def is_stop(command: tuple) -> bool:
    """Return True for a zero walking command (a stop request)."""
    return all(v == 0.0 for v in command)


def quaternion_to_yaw(x: float, y: float, z: float, w: float) -> float:
    """
    Return the yaw (rad, in (-pi, pi]) of a rotation about z given as a quaternion.

    Raises:
        AdapterError: not finite, not of unit norm, or tilted (x, y not zero).

    """
    if not all(math.isfinite(v) for v in (x, y, z, w)):
        raise AdapterError(f'orientation is not finite: {(x, y, z, w)}')
    if abs(math.sqrt(x * x + y * y + z * z + w * w) - 1.0) > _NORM_TOLERANCE:
        raise AdapterError(f'orientation is not a unit quaternion: {(x, y, z, w)}')
    if abs(x) > _TILT_TOLERANCE or abs(y) > _TILT_TOLERANCE:
        raise AdapterError(f'orientation is tilted (a goal sole must be flat): {(x, y, z, w)}')
    return math.atan2(2.0 * w * z, 1.0 - 2.0 * z * z)


def path_to_sole_goals(msg: Path, frame_id: str | None = None) -> list:
    """
    Return the goal sole poses ``[(side, (x m, y m, yaw rad))]`` of a ``footstep_goal``.

    Args:
        msg: the Path; each pose's ``header.frame_id`` names the sole.
        frame_id: the planner's world frame; the path's must be it (or empty). None: any.

    Returns:
        The goals in order ('left' / 'right', pose in the path's frame); empty for an
        empty path (a stop request).

    Raises:
        AdapterError: a pose whose frame is not a sole, a non-finite or lifted position
            (z not 0), a tilted orientation, or a path in another frame.

    """
    if frame_id is not None and msg.header.frame_id not in ('', frame_id):
        raise AdapterError(f"footstep_goal: frame '{msg.header.frame_id}' is not the "
                           f"planner's '{frame_id}' (no transform here)")
    goals = []
    for i, ps in enumerate(msg.poses):
        side = pose_side(ps, i, 'footstep_goal')
        p, q = ps.pose.position, ps.pose.orientation
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z)):
            raise AdapterError(f'footstep_goal pose #{i}: non-finite position')
        if p.z != 0.0:
            raise AdapterError(f'footstep_goal pose #{i}: z = {p.z} m, a sole lands on the '
                               'floor (z = 0)')
        try:
            yaw = quaternion_to_yaw(q.x, q.y, q.z, q.w)
        except AdapterError as exc:
            raise AdapterError(f'footstep_goal pose #{i}: {exc}') from None
        goals.append((side, (float(p.x), float(p.y), yaw)))
    return goals

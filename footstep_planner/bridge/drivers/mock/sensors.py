# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
What the mock robot's sensors read: force sensors consistent with the ZMP, and the IMU.

Force sensors: the ground reaction on the robot is ``F = (m omega^2 (c - p), m g)`` (N) for
a LIPM at constant height with ZMP ``p`` (paper eq. 1 times the mass: the horizontal part is
what bends the pendulum, ``m c'' = F_xy + F_ext``). In double support it is shared so that
the two feet's centres of pressure average to ``p`` exactly: the share follows where ``p``
projects on the segment between the sole centres, and the remainder perpendicular to it
shifts both feet's CoPs alike. Each foot's wrench is then moved to its sensor frame:
``tau = (cop - o) x f``. :func:`zmp_from_wrenches` inverts this the way an estimator would,
as a check.
"""
from __future__ import annotations

import numpy as np


def _cross(a, b) -> np.ndarray:
    # np.cross is slow on 3-vectors (its axis handling): the design note has the figures
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def split_ground_reaction(zmp_xy, force_xyz, centres_xy: dict) -> dict:
    """
    ``{side: (force (3,) N, cop (3,) m)}`` for the soles in ``centres_xy`` (side -> (2,)).

    ``zmp_xy`` (2,) m must lie in the support polygon; ``force_xyz`` (3,) N is the total
    ground reaction. One sole takes it all; two share it so the combined CoP is ``zmp_xy``.
    """
    p = np.asarray(zmp_xy, dtype=np.float64)
    force = np.asarray(force_xyz, dtype=np.float64)
    sides = list(centres_xy)
    if len(sides) == 1:
        return {sides[0]: (force.copy(), np.array([p[0], p[1], 0.0]))}
    if len(sides) != 2:
        raise ValueError(f'split_ground_reaction needs 1 or 2 soles, got {sides}')
    c0 = np.asarray(centres_xy[sides[0]], dtype=np.float64)
    c1 = np.asarray(centres_xy[sides[1]], dtype=np.float64)
    ax, ay = c0[0] - c1[0], c0[1] - c1[1]
    share0 = ((p[0] - c1[0]) * ax + (p[1] - c1[1]) * ay) / max(ax * ax + ay * ay, 1e-12)
    share0 = min(max(share0, 0.0), 1.0)
    ox = p[0] - (share0 * c0[0] + (1.0 - share0) * c1[0])
    oy = p[1] - (share0 * c0[1] + (1.0 - share0) * c1[1])
    return {sides[0]: (share0 * force, np.array([c0[0] + ox, c0[1] + oy, 0.0])),
            sides[1]: ((1.0 - share0) * force, np.array([c1[0] + ox, c1[1] + oy, 0.0]))}


def wrench_in_sensor_frame(force_w, cop_w, sensor_pose) -> tuple:
    """
    Return ``(force (3,) N, torque (3,) N m)`` in the sensor frame of a world force.

    ``force_w`` (world, N) is applied at ``cop_w`` (world, m); ``sensor_pose`` is the
    sensor's world pinocchio.SE3.
    """
    rot_t = sensor_pose.rotation.T
    torque_w = _cross(np.asarray(cop_w) - sensor_pose.translation, force_w)
    return rot_t @ force_w, rot_t @ torque_w


def zmp_from_wrenches(wrenches) -> np.ndarray:
    """
    ZMP (2,) m on the floor z = 0 from ``[(force_s, torque_s, sensor_pose), ...]``.

    Each wrench is brought to the world and its moment about the floor point under the
    sensor is taken; the ZMP is where the total horizontal moment vanishes. Raises
    ValueError if nothing pushes on the floor.
    """
    total_f = np.zeros(3)
    moment_origin = np.zeros(3)  # moment of all contact forces about the world origin
    for force_s, torque_s, pose in wrenches:
        rot = pose.rotation
        f = rot @ np.asarray(force_s)
        tau = rot @ np.asarray(torque_s)
        total_f += f
        moment_origin += tau + _cross(pose.translation, f)
    if total_f[2] <= 1e-6:
        raise ValueError('no vertical contact force: the ZMP is undefined')
    # a force F at (px, py, 0) has moment (py Fz, -px Fz, px Fy - py Fx) about the origin
    return np.array([-moment_origin[1] / total_f[2], moment_origin[0] / total_f[2]])


def imu_reading(rotation_prev, rotation, com_acc_w, dt_s: float, gravity_mps2: float) -> tuple:
    """
    Return an IMU sample: ``(quaternion xyzw (4,), gyro (3,) rad/s, specific force (3,) m/s^2)``.

    The IMU has the world rotation ``rotation`` (3x3), ``rotation_prev`` one ``dt_s`` (s)
    earlier, and the waist moves with the COM acceleration ``com_acc_w`` (3,) m/s^2.
    """
    import pinocchio as pin
    quat = pin.Quaternion(rotation).coeffs().copy()  # x, y, z, w
    if dt_s > 0.0:
        gyro = pin.log3(rotation_prev.T @ rotation) / dt_s
    else:
        gyro = np.zeros(3)
    specific_force = rotation.T @ (np.asarray(com_acc_w) + np.array([0.0, 0.0, gravity_mps2]))
    return quat, np.asarray(gyro), specific_force

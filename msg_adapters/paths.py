# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Plans as ``nav_msgs/Path``: planned COM, planned ZMP and the footsteps.

COM and ZMP paths hold one pose per plan sample (optionally every ``stride``-th, since a 5 s
plan at 5 ms has 1000 samples and each ``PoseStamped`` costs a few us to build), stamped
with the sample's time. The COM sits at the plan's constant height (LIPM), the ZMP on the
floor (z = 0).

The footstep path holds one pose per step, stamped with the landing time, and — by this
package's convention — each pose's ``header.frame_id`` names the sole that lands there
(``l_sole`` / ``r_sole``, REP-120) while the position is in the path's frame (the world).
"""
from __future__ import annotations

import math

from footstep_planner.types import Footstep, RecoveryPlan
from geometry_msgs.msg import PoseStamped
from msg_adapters.errors import AdapterError
from msg_adapters.stamps import fill_stamp, time_to_s
from nav_msgs.msg import Path
import numpy as np

SOLE_FRAMES = {'left': 'l_sole', 'right': 'r_sole'}
SIDE_OF_FRAME = {v: k for k, v in SOLE_FRAMES.items()}


def pose_side(pose_stamped, index: int, what: str) -> str:
    """
    Return 'left'/'right' for a sole pose by its ``frame_id`` (``l_sole``/``r_sole``).

    Raises:
        AdapterError: naming ``what`` and the pose's ``index`` when the frame is no sole.

    """
    side = SIDE_OF_FRAME.get(pose_stamped.header.frame_id)
    if side is None:
        raise AdapterError(f"{what} pose #{index}: frame '{pose_stamped.header.frame_id}' is "
                           f'not a sole ({sorted(SIDE_OF_FRAME)})')
    return side


def _xy_path_pieces(times_s: np.ndarray, xy: np.ndarray, z_m: float, frame_id: str,
                    what: str, stride: int, chunk_poses: int):
    """
    Build the Path ``chunk_poses`` poses at a time.

    Yields None after each chunk and the finished Path last, so a 1 ms tick can spread a
    long path over several ticks.
    """
    if stride < 1:
        raise AdapterError(f'{what}: stride must be >= 1, got {stride}')
    if xy.ndim != 2 or xy.shape[1] != 2 or xy.shape[0] != times_s.shape[0]:
        raise AdapterError(f'{what}: expected ({times_s.shape[0]}, 2) samples, got {xy.shape}')
    idx = np.arange(0, xy.shape[0], stride)
    if xy.shape[0] and idx[-1] != xy.shape[0] - 1:
        idx = np.append(idx, xy.shape[0] - 1)  # keep the final sample: where the plan settles
    pts = xy[idx]
    ts = times_s[idx]
    if not (np.isfinite(pts).all() and np.isfinite(ts).all() and np.isfinite(z_m)):
        raise AdapterError(f'{what}: non-finite samples')
    msg = Path()
    msg.header.frame_id = frame_id
    if ts.size:
        fill_stamp(msg.header.stamp, ts[0])
    poses = []
    z = float(z_m)
    for k, (t, (x, y)) in enumerate(zip(ts.tolist(), pts.tolist())):
        ps = PoseStamped()
        fill_stamp(ps.header.stamp, t)
        ps.header.frame_id = frame_id
        p = ps.pose.position
        p.x, p.y, p.z = x, y, z
        ps.pose.orientation.w = 1.0
        poses.append(ps)
        if (k + 1) % chunk_poses == 0 and k + 1 < ts.size:
            yield None
    msg.poses = poses
    yield msg


def _xy_path(times_s, xy, z_m, frame_id, what, stride) -> Path:
    *_, msg = _xy_path_pieces(times_s, xy, z_m, frame_id, what, stride, chunk_poses=1 << 30)
    return msg


def plan_path_pieces(plan: RecoveryPlan, which: str, frame_id: str = 'odom', stride: int = 1,
                     chunk_poses: int = 40):
    """
    Build ``plan_to_com_path`` or ``plan_to_zmp_path`` ``chunk_poses`` poses per ``next()``.

    Args:
        plan: the recovery plan.
        which: 'com' (``plan_to_com_path``) or 'zmp' (``plan_to_zmp_path``).
        frame_id: the path's frame (the world).
        stride: one pose every ``stride`` plan samples.
        chunk_poses: poses built per ``next()``.

    Returns:
        A generator yielding None until its last item, the Path.

    Raises:
        AdapterError: ``which`` is neither, or a stride below 1 (on the first ``next()``).

    """
    if which == 'com':
        return _xy_path_pieces(plan.times_s, np.asarray(plan.com, dtype=np.float64),
                               plan.com_height_m, frame_id, 'planned COM', stride, chunk_poses)
    if which == 'zmp':
        return _xy_path_pieces(plan.times_s, np.asarray(plan.zmp_ref, dtype=np.float64), 0.0,
                               frame_id, 'planned ZMP', stride, chunk_poses)
    raise AdapterError(f"plan_path_pieces: which must be 'com' or 'zmp', got {which!r}")


def plan_to_com_path(plan: RecoveryPlan, frame_id: str = 'odom', stride: int = 1) -> Path:
    """
    Build the Path of the planned COM (m) at the plan's COM height, one pose per ``stride``.

    Raises:
        AdapterError: a stride below 1, or samples not shaped (n, 2) with n times.

    """
    return _xy_path(plan.times_s, np.asarray(plan.com, dtype=np.float64), plan.com_height_m,
                    frame_id, 'planned COM', stride)


def plan_to_zmp_path(plan: RecoveryPlan, frame_id: str = 'odom', stride: int = 1) -> Path:
    """
    Build the Path of the planned (reference) ZMP (m) on the floor, one pose per ``stride``.

    Raises:
        AdapterError: a stride below 1, or samples not shaped (n, 2) with n times.

    """
    return _xy_path(plan.times_s, np.asarray(plan.zmp_ref, dtype=np.float64), 0.0, frame_id,
                    'planned ZMP', stride)


def _steps_of(plan_or_steps) -> tuple:
    if isinstance(plan_or_steps, RecoveryPlan):
        return tuple(plan_or_steps.footsteps)
    return tuple(plan_or_steps)


def footsteps_to_path(plan_or_steps, frame_id: str = 'odom') -> Path:
    """
    Build a Path of one pose per footstep.

    Each pose: position on the floor (m) in ``frame_id``, orientation the step's yaw
    about z, stamp = landing time, pose ``header.frame_id`` = the sole.

    Args:
        plan_or_steps: a RecoveryPlan or a sequence of Footstep.
        frame_id: the path's frame (the world).

    Raises:
        AdapterError: a side that is not 'left' or 'right', or a non-finite step.

    """
    msg = Path()
    msg.header.frame_id = frame_id
    poses = []
    for i, step in enumerate(_steps_of(plan_or_steps)):
        if step.side not in SOLE_FRAMES:
            raise AdapterError(f"footstep #{i}: side '{step.side}' is not 'left' or 'right'")
        if not np.isfinite([step.x, step.y, step.t_land_s]).all():
            raise AdapterError(f'footstep #{i}: non-finite {step}')
        ps = PoseStamped()
        fill_stamp(ps.header.stamp, step.t_land_s)
        ps.header.frame_id = SOLE_FRAMES[step.side]
        ps.pose.position.x = float(step.x)
        ps.pose.position.y = float(step.y)
        yaw = float(step.yaw_rad)   # 0 for a recovery step; about z (REP-103)
        ps.pose.orientation.z, ps.pose.orientation.w = math.sin(0.5 * yaw), math.cos(0.5 * yaw)
        poses.append(ps)
    if poses:
        msg.header.stamp = poses[0].header.stamp
    msg.poses = poses
    return msg


def path_to_footsteps(msg: Path) -> tuple:
    """
    Read the footsteps back from a path written by :func:`footsteps_to_path` (bags, tests).

    Returns:
        A tuple of Footstep.

    Raises:
        AdapterError: a pose whose frame is not a sole, or a non-finite position.

    """
    steps = []
    for i, ps in enumerate(msg.poses):
        side = pose_side(ps, i, 'footstep')
        x, y = ps.pose.position.x, ps.pose.position.y
        t = time_to_s(ps.header.stamp)
        if not np.isfinite([x, y]).all():
            raise AdapterError(f'footstep pose #{i}: non-finite position')
        q = ps.pose.orientation
        yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
        steps.append(Footstep(side=side, x=float(x), y=float(y), t_land_s=t, yaw_rad=yaw))
    return tuple(steps)


def path_to_arrays(msg: Path) -> tuple:
    """
    Read any Path, e.g. a planned COM or ZMP, as arrays.

    Returns:
        ``(times_s (n,), positions (n, 3) m)``.

    Raises:
        AdapterError: non-finite positions.

    """
    n = len(msg.poses)
    times = np.empty(n)
    xyz = np.empty((n, 3))
    for i, ps in enumerate(msg.poses):
        times[i] = time_to_s(ps.header.stamp)
        p = ps.pose.position
        xyz[i] = (p.x, p.y, p.z)
    if not np.isfinite(xyz).all():
        raise AdapterError('path: non-finite positions')
    return times, xyz

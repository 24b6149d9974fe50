# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Joint trajectories: ``JointPlan`` -> ``trajectory_msgs/JointTrajectory`` and back, validated.

Outgoing messages obey ros2_control's JointTrajectoryController (JTC) rules so they can drive
one directly: every joint named once, ``time_from_start`` strictly increasing, positions and
velocities of the right length, zero velocity at the last point (JTC's
``allow_nonzero_velocity_at_trajectory_end: false``), and ``header.stamp`` either 0 ("start
when received") or an absolute start time. A streamed window of a longer plan therefore ends
at rest; the next window replaces it before that last segment is reached.

Incoming messages are checked the way JTC's ``validate_trajectory_msg`` does, plus NaN/Inf and
position/velocity limits, and any failure raises :class:`AdapterError` with the reason.

Speed: constructing ``JointTrajectoryPoint`` objects dominates a build, so
:class:`TrajectoryBuilder` keeps a pool of messages and rewrites them in place;
:func:`joint_plan_to_trajectory` builds fresh ones (figures in doc/design/bags_demo.md).
"""
from __future__ import annotations

from dataclasses import dataclass

from footstep_planner.types import JointPlan
from msg_adapters.errors import AdapterError
from msg_adapters.fields import doubles
from msg_adapters.stamps import fill_stamp, time_to_s
import numpy as np
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

# JTC compares the last velocity against float epsilon, not zero.
END_VELOCITY_TOLERANCE = float(np.finfo(np.float32).eps)
_NS_PER_S = 1_000_000_000


@dataclass(frozen=True)
class TrajectoryArrays:
    """
    A validated trajectory with columns in the receiver's joint order.

    ``start_s``: header stamp (s), 0.0 meaning "start on receipt" (JTC convention).
    ``times_s`` (n,) time_from_start (s), strictly increasing, >= 0.
    ``positions`` (n, J) rad; ``velocities`` (n, J) rad/s, or None when the message carried
    none (then interpolate linearly). ``order`` (J,): message column of each expected joint.
    """

    start_s: float
    times_s: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray | None
    order: np.ndarray


# --- outgoing ----------------------------------------------------------------------------

def _window(plan: JointPlan, start: int, stop: int | None, stamp_s: float):
    """Check slice bounds, time_from_start split into (sec, nanosec) lists, and data."""
    n_frames = plan.n_frames
    n_joints = len(plan.joint_names)
    if plan.positions.shape != (n_frames, n_joints) or plan.velocities.shape != (n_frames,
                                                                                 n_joints):
        raise AdapterError(f'JointPlan: positions {plan.positions.shape} / velocities '
                           f'{plan.velocities.shape} do not match {n_joints} joint names')
    if len(set(plan.joint_names)) != n_joints or n_joints == 0:
        raise AdapterError(f'JointPlan: joint names empty or duplicated: {plan.joint_names}')
    stop = n_frames if stop is None else int(stop)
    start = int(start)
    if not 0 <= start < stop <= n_frames:
        raise AdapterError(f'JointPlan window [{start}, {stop}) outside 0..{n_frames} frames')
    if not (np.isfinite(plan.dt_s) and plan.dt_s > 0.0 and np.isfinite(plan.t0_s)
            and np.isfinite(stamp_s)):
        raise AdapterError(f'JointPlan: bad timing t0_s={plan.t0_s} dt_s={plan.dt_s} '
                           f'stamp_s={stamp_s}')
    positions = plan.positions[start:stop]
    velocities = np.array(plan.velocities[start:stop], dtype=np.float64)  # copy: end is zeroed
    if not (np.isfinite(positions).all() and np.isfinite(velocities).all()):
        raise AdapterError(f'JointPlan: non-finite positions or velocities in frames '
                           f'[{start}, {stop})')
    velocities[-1] = 0.0
    sec, nsec = _times(plan, start, stop, stamp_s)
    return (n_joints, stop - start, sec, nsec, doubles(positions), doubles(velocities))


#: (start, stop, dt_s, stamp_s == 0, t0_s - stamp_s) -> (sec, nanosec) lists, the last few
_TIMES: dict = {}


def _times(plan: JointPlan, start: int, stop: int, stamp_s: float) -> tuple:
    """
    Return ``time_from_start`` of frames ``[start, stop)`` as (sec, nanosec) lists.

    They depend only on the key of ``_TIMES``, so a window asked for again (every trigger
    tick's first window, every streamed window of a period) reuses its lists: do not
    change them. Raises AdapterError for a window starting before ``stamp_s``.
    """
    key = (start, stop, plan.dt_s, stamp_s == 0.0, plan.t0_s - stamp_s)
    hit = _TIMES.get(key)
    if hit is not None:
        return hit
    frames = np.arange(start, stop)
    if stamp_s == 0.0:
        # "start on receipt": the window's first frame is "now"
        tfs_ns = (frames - start) * round(plan.dt_s * 1e9)
    else:
        tfs_ns = np.round((plan.t0_s - stamp_s) * 1e9 + frames * (plan.dt_s * 1e9))
        if tfs_ns[0] < 0:
            raise AdapterError(f'JointPlan window starts {-tfs_ns[0] * 1e-9:.6f} s before '
                               f'stamp_s={stamp_s}')
    tfs_ns = np.asarray(tfs_ns, dtype=np.int64)
    sec, nsec = np.divmod(tfs_ns, _NS_PER_S)
    if len(_TIMES) >= 16:
        _TIMES.clear()
    hit = _TIMES[key] = (sec.tolist(), nsec.tolist())
    return hit


def _fill(msg: JointTrajectory, points: list, plan: JointPlan, window, stamp_s: float,
          held: tuple = ((), [], [])) -> tuple:
    """
    Write ``window`` into ``msg`` and its ``points``; return the new ``held``.

    ``held``: what this (pooled) message holds besides the samples, ``(joint names, sec,
    nanosec)`` of its first points, as the last fill returned it; names and times equal to
    those are not rewritten (a plan's first window always starts at its own stamp, so its
    times never change).
    """
    n_joints, n, sec, nsec, pos_flat, vel_flat = window
    fill_stamp(msg.header.stamp, stamp_s)
    names = tuple(plan.joint_names)
    if names != held[0]:
        msg.joint_names = list(names)
    same_times = held[1][:n] == sec and held[2][:n] == nsec
    for i in range(n):
        pt = points[i]
        lo = i * n_joints
        pt.positions = pos_flat[lo:lo + n_joints]   # array slices: one C copy, no per-float work
        pt.velocities = vel_flat[lo:lo + n_joints]
        if not same_times:
            d = pt.time_from_start
            d.sec = sec[i]
            d.nanosec = nsec[i]
    msg.points = points if len(points) == n else points[:n]
    if same_times:
        return names, held[1], held[2]
    return names, sec + held[1][n:], nsec + held[2][n:]   # later points keep their times


def joint_plan_to_trajectory(plan: JointPlan, start: int = 0, stop: int | None = None,
                             stamp_s: float = 0.0) -> JointTrajectory:
    """
    Return a new JointTrajectory of frames ``[start, stop)`` of ``plan``.

    The last point's velocities are set to zero (JTC rule).

    Args:
        plan: the joint plan (rad, rad/s, frames ``dt_s`` apart from ``t0_s``).
        start: the first frame.
        stop: one past the last frame (None: the plan's end).
        stamp_s: 0: header stamp 0 and ``time_from_start`` counted from frame ``start``
            (publish it at that frame's time); else the header stamp (s, e.g. the plan's
            ``t0_s``), with ``time_from_start = t0_s + k dt_s - stamp_s``.

    Raises:
        AdapterError: a plan whose shapes or names do not match, an empty or out-of-range
            window, bad timing, a non-finite value, or a negative ``time_from_start``.

    """
    window = _window(plan, start, stop, stamp_s)
    msg = JointTrajectory()
    _fill(msg, [JointTrajectoryPoint() for _ in range(window[1])], plan, window, stamp_s)
    return msg


class TrajectoryBuilder:
    """
    Builds JointTrajectory messages into a pool of preallocated messages.

    The message returned by :meth:`build` is overwritten ``n_buffers`` calls later: publish
    (rclpy serialises synchronously) or copy it before then. Windows longer than
    ``max_points`` are refused, so the hot path never allocates points.
    """

    def __init__(self, max_points: int, n_buffers: int = 2):
        if max_points < 1 or n_buffers < 1:
            raise AdapterError('TrajectoryBuilder: max_points and n_buffers must be >= 1')
        self.max_points = int(max_points)
        # the pooled messages skip rclpy's per-assignment type checks: _fill assigns only
        # array('d') samples, ints and the joint names' list (figures: tick_budget.md)
        self._msgs = [JointTrajectory(check_fields=False) for _ in range(n_buffers)]
        self._points = [[JointTrajectoryPoint(check_fields=False)
                         for _ in range(self.max_points)] for _ in range(n_buffers)]
        self._held: list[tuple] = [((), [], [])] * n_buffers   # per message, see _fill
        self._next = 0

    def build(self, plan: JointPlan, start: int = 0, stop: int | None = None,
              stamp_s: float = 0.0) -> JointTrajectory:
        """
        Return what :func:`joint_plan_to_trajectory` returns, built into a pooled message.

        Raises:
            AdapterError: as :func:`joint_plan_to_trajectory`, or a window longer than
                ``max_points``.

        """
        window = _window(plan, start, stop, stamp_s)
        if window[1] > self.max_points:
            raise AdapterError(f'TrajectoryBuilder: {window[1]} points > max_points '
                               f'{self.max_points}')
        k = self._next
        self._next = (k + 1) % len(self._msgs)
        msg = self._msgs[k]
        self._held[k] = _fill(msg, self._points[k], plan, window, stamp_s, self._held[k])
        return msg


# --- incoming ----------------------------------------------------------------------------

def _duration_ns(d) -> int:
    return d.sec * _NS_PER_S + d.nanosec


def _stack(points, field: str, n_joints: int) -> np.ndarray:
    try:
        raw = b''.join([getattr(p, field).tobytes() for p in points])
        flat = np.frombuffer(raw, dtype=np.float64)
    except AttributeError:  # plain lists (a message built without rclpy's array fields)
        flat = np.array([v for p in points for v in getattr(p, field)], dtype=np.float64)
    return flat.reshape(len(points), n_joints)


def _check_names(names: list, expected: tuple) -> np.ndarray:
    if not names:
        raise AdapterError('empty joint_names')
    index = {}
    for i, name in enumerate(names):
        if name in index:
            raise AdapterError(f"duplicate joint name '{name}'")
        index[name] = i
    unknown = [n for n in names if n not in expected]
    if unknown:
        raise AdapterError(f"incoming joint(s) {unknown} do not match the controller's joints")
    missing = [n for n in expected if n not in index]
    if missing:
        raise AdapterError(f'joint(s) {missing} missing from the trajectory (partial goals '
                           'are not allowed)')
    return np.array([index[n] for n in expected], dtype=np.intp)


def trajectory_to_arrays(msg: JointTrajectory, expected_names, position_limits=None,
                         velocity_limits=None, now_s: float | None = None,
                         allow_nonzero_end_velocity: bool = False,
                         ) -> TrajectoryArrays:
    """
    Validate ``msg`` like JointTrajectoryController and return it in our joint order.

    JTC's ``validate_trajectory_msg`` checks, plus NaN/Inf and the joint limits; the first
    problem found raises.

    Args:
        msg: the incoming trajectory.
        expected_names: (J,) the receiver's joints, in the order of the result's columns.
        position_limits: (J, 2) lower and upper position limits (rad), or None.
        velocity_limits: (J,) absolute velocity limits (rad/s), or None.
        now_s: receiver clock (s); enables the check that a non-zero-stamped trajectory
            does not end in the past.
        allow_nonzero_end_velocity: accept a last point that is not at rest.

    Returns:
        The :class:`TrajectoryArrays` (s, rad, rad/s).

    Raises:
        AdapterError: naming the first problem (point, joint, value).

    """
    expected = tuple(expected_names)
    n_joints = len(expected)
    order = _check_names(list(msg.joint_names), expected)
    points = msg.points
    if len(points) == 0:
        raise AdapterError('empty trajectory (no points)')
    start_s = time_to_s(msg.header.stamp)
    times_ns = _check_times(points, start_s, now_s)
    n_vel = _check_point_sizes(points, n_joints)
    positions = _stack(points, 'positions', n_joints)[:, order]
    velocities = _stack(points, 'velocities', n_joints)[:, order] if n_vel else None
    _check_values('positions', positions, expected)
    if velocities is not None:
        _check_values('velocities', velocities, expected)
    for i, p in enumerate(points):
        if len(p.accelerations) and not np.isfinite(np.asarray(p.accelerations)).all():
            raise AdapterError(f'non-finite accelerations at point #{i}')
    _check_limits(positions, velocities, expected, position_limits, velocity_limits)
    if velocities is not None and not allow_nonzero_end_velocity:
        _check_end_at_rest(velocities, expected)
    return TrajectoryArrays(start_s=start_s, times_s=np.array(times_ns, dtype=np.float64) * 1e-9,
                            positions=positions, velocities=velocities, order=order)


def _check_times(points, start_s: float, now_s: float | None) -> list:
    """Return ``time_from_start`` of every point (ns), checked >= 0, increasing, not stale."""
    times_ns = [_duration_ns(p.time_from_start) for p in points]
    if start_s != 0.0 and now_s is not None and start_s + times_ns[-1] * 1e-9 < now_s:
        raise AdapterError(f'trajectory with non-zero start time {start_s:.6f} s ends in the '
                           f'past ({start_s + times_ns[-1] * 1e-9:.6f} s < now {now_s:.6f} s)')
    if times_ns[0] < 0:
        raise AdapterError(f'negative time_from_start {times_ns[0] * 1e-9} s at point 0')
    for i in range(1, len(times_ns)):
        if times_ns[i] <= times_ns[i - 1]:
            raise AdapterError(f'time between points {i - 1} and {i} is not strictly increasing '
                               f'({times_ns[i - 1] * 1e-9:.9f} s, {times_ns[i] * 1e-9:.9f} s)')
    return times_ns


def _check_point_sizes(points, n_joints: int) -> int:
    """Check every point's field lengths against the joints; return the velocities' (0 or J)."""
    n_vel = len(points[0].velocities)
    for i, p in enumerate(points):
        if len(p.positions) != n_joints:
            raise AdapterError(f'mismatch between joint_names ({n_joints}) and positions '
                               f'({len(p.positions)}) at point #{i}')
        if len(p.velocities) != n_vel or n_vel not in (0, n_joints):
            raise AdapterError(f'mismatch between joint_names ({n_joints}) and velocities '
                               f'({len(p.velocities)}) at point #{i}')
        if len(p.accelerations) not in (0, n_joints):
            raise AdapterError(f'mismatch between joint_names ({n_joints}) and accelerations '
                               f'({len(p.accelerations)}) at point #{i}')
        if len(p.effort) != 0:
            raise AdapterError('trajectories with effort fields are not supported')
    return n_vel


def _check_limits(positions: np.ndarray, velocities, names: tuple, position_limits,
                  velocity_limits) -> None:
    """Check positions (rad) and velocities (rad/s) against the limits given (None: none)."""
    n_joints = len(names)
    if position_limits is not None:
        lim = np.asarray(position_limits, dtype=np.float64).reshape(n_joints, 2)
        bad = (positions < lim[:, 0]) | (positions > lim[:, 1])
        if bad.any():
            k, j = np.argwhere(bad)[0]
            raise AdapterError(f"position {positions[k, j]:.6g} rad of joint '{names[j]}' "
                               f'at point #{k} outside [{lim[j, 0]:.6g}, {lim[j, 1]:.6g}]')
    if velocity_limits is not None and velocities is not None:
        vmax = np.asarray(velocity_limits, dtype=np.float64).reshape(n_joints)
        bad = np.abs(velocities) > vmax
        if bad.any():
            k, j = np.argwhere(bad)[0]
            raise AdapterError(f"velocity {velocities[k, j]:.6g} rad/s of joint '{names[j]}' "
                               f'at point #{k} exceeds the limit {vmax[j]:.6g}')


def _check_end_at_rest(velocities: np.ndarray, names: tuple) -> None:
    """Check the last point's velocities are zero, within JTC's float epsilon."""
    end = np.abs(velocities[-1]) > END_VELOCITY_TOLERANCE
    if end.any():
        j = int(np.flatnonzero(end)[0])
        raise AdapterError(f"velocity of the last point of joint '{names[j]}' is not "
                           f'zero: {velocities[-1, j]:.15g}')


def _check_values(field: str, values: np.ndarray, names: tuple) -> None:
    finite = np.isfinite(values)
    if not finite.all():
        k, j = np.argwhere(~finite)[0]
        raise AdapterError(f"non-finite {field} ({values[k, j]}) of joint '{names[j]}' at "
                           f'point #{k}')

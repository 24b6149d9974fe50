# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Measurements: ROS messages <-> our sample types (``footstep_planner.types``).

Forward direction (planner side) validates: every number finite, arrays of consistent
length, the expected frame where the convention fixes one (COM odometry has
``child_frame_id: com``). The reverse direction (mock robot, bridge, bag tests) builds the
message from our types and refuses non-finite values too, so garbage never goes on the wire.
Units are SI throughout: m, m/s, rad, rad/s, N, N m, m/s^2, s.
"""
from __future__ import annotations

from footstep_planner.types import (CommandEcho, ComState, DecisionRecord, ECHO_PROBE,
                                    ECHO_SOURCES, ImuSample, JointStateSample, OutputProbe,
                                    WrenchSample, ZmpSample)
from geometry_msgs.msg import PointStamped, WrenchStamped
from msg_adapters.errors import AdapterError, require_finite, require_shape
from msg_adapters.fields import set_xyz
from msg_adapters.stamps import fill_stamp, time_to_s
from nav_msgs.msg import Odometry
import numpy as np
from sensor_msgs.msg import Imu, JointState, TimeReference

COM_CHILD_FRAME = 'com'


def _xyz(v) -> tuple:
    return (v.x, v.y, v.z)


def _vec3(what: str, values) -> np.ndarray:
    return require_shape(what, require_finite(what, values), (3,))


# --- COM state: nav_msgs/Odometry -------------------------------------------------------

def odometry_to_com_state(msg: Odometry, frame_id: str | None = None) -> ComState:
    """
    Read the COM position (m) and linear velocity (m/s) from an Odometry of child frame ``com``.

    The twist is read as expressed in the header frame (the world), because the estimator
    reports the COM velocity there.

    Args:
        msg: the ``nav_msgs/Odometry``.
        frame_id: the header frame it must have (None: any).

    Returns:
        The :class:`ComState` (stamp s, position m, velocity m/s).

    Raises:
        AdapterError: another child or header frame, or a non-finite value.

    """
    if msg.child_frame_id != COM_CHILD_FRAME:
        raise AdapterError(f"com_state: child_frame_id is '{msg.child_frame_id}', "
                           f"expected '{COM_CHILD_FRAME}'")
    if frame_id is not None and msg.header.frame_id != frame_id:
        raise AdapterError(f"com_state: header.frame_id is '{msg.header.frame_id}', "
                           f"expected '{frame_id}'")
    position = _vec3('com_state.pose.position', _xyz(msg.pose.pose.position))
    velocity = _vec3('com_state.twist.linear', _xyz(msg.twist.twist.linear))
    return ComState(stamp_s=time_to_s(msg.header.stamp), position=position, velocity=velocity)


def com_state_to_odometry(s: ComState, frame_id: str = 'odom') -> Odometry:
    """
    Build an Odometry (child frame ``com``) carrying the COM position and velocity of ``s``.

    Args:
        s: the COM state (s, m, m/s).
        frame_id: the header frame (the world).

    Returns:
        A new ``nav_msgs/Odometry``.

    Raises:
        AdapterError: a non-finite value or a vector not of shape (3,).

    """
    position = _vec3('ComState.position', s.position)
    velocity = _vec3('ComState.velocity', s.velocity)
    msg = Odometry()
    fill_stamp(msg.header.stamp, s.stamp_s)
    msg.header.frame_id = frame_id
    msg.child_frame_id = COM_CHILD_FRAME
    set_xyz(msg.pose.pose.position, position)
    msg.pose.pose.orientation.w = 1.0
    set_xyz(msg.twist.twist.linear, velocity)
    return msg


# --- ZMP: geometry_msgs/PointStamped ----------------------------------------------------

def point_to_zmp(msg: PointStamped) -> ZmpSample:
    """
    Read the measured ZMP (m, header frame) from a PointStamped.

    Returns:
        The :class:`ZmpSample` (stamp s, position m).

    Raises:
        AdapterError: a non-finite value.

    """
    return ZmpSample(stamp_s=time_to_s(msg.header.stamp),
                     position=_vec3('zmp.point', _xyz(msg.point)))


def zmp_to_point(s: ZmpSample, frame_id: str = 'odom') -> PointStamped:
    """
    Build the PointStamped of a ZMP sample in ``frame_id``.

    Raises:
        AdapterError: a non-finite value or a position not of shape (3,).

    """
    position = _vec3('ZmpSample.position', s.position)
    msg = PointStamped()
    fill_stamp(msg.header.stamp, s.stamp_s)
    msg.header.frame_id = frame_id
    set_xyz(msg.point, position)
    return msg


# --- force sensors: geometry_msgs/WrenchStamped -----------------------------------------

def wrench_to_sample(msg: WrenchStamped) -> WrenchSample:
    """
    Read the force (N) and torque (N m) in the sensor's frame (``header.frame_id``).

    Returns:
        The :class:`WrenchSample`.

    Raises:
        AdapterError: a non-finite value.

    """
    return WrenchSample(stamp_s=time_to_s(msg.header.stamp), frame_id=msg.header.frame_id,
                        force=_vec3('wrench.force', _xyz(msg.wrench.force)),
                        torque=_vec3('wrench.torque', _xyz(msg.wrench.torque)))


def wrench_sample_to_msg(s: WrenchSample) -> WrenchStamped:
    """
    Build the WrenchStamped of a force-sensor sample (frame ``s.frame_id``; N, N m).

    Raises:
        AdapterError: a non-finite value or a vector not of shape (3,).

    """
    force = _vec3('WrenchSample.force', s.force)
    torque = _vec3('WrenchSample.torque', s.torque)
    msg = WrenchStamped()
    fill_stamp(msg.header.stamp, s.stamp_s)
    msg.header.frame_id = s.frame_id
    set_xyz(msg.wrench.force, force)
    set_xyz(msg.wrench.torque, torque)
    return msg


# --- joints: sensor_msgs/JointState -----------------------------------------------------

def joint_state_to_sample(msg: JointState, require_velocity: bool = True) -> JointStateSample:
    """
    Read the joint positions (rad) and velocities (rad/s) by name.

    ``effort`` is ignored. Duplicate names are refused because a by-name lookup would
    silently pick one of them.

    Args:
        msg: the ``sensor_msgs/JointState``.
        require_velocity: if False, an empty ``velocity`` reads as zeros (which the caller
            asked for knowingly).

    Returns:
        The :class:`JointStateSample`.

    Raises:
        AdapterError: duplicate names, lengths that differ, or a non-finite value.

    """
    names = tuple(msg.name)
    n = len(names)
    if len(set(names)) != n:
        raise AdapterError(f'joint_states: duplicate joint names in {list(names)}')
    if len(msg.position) != n:
        raise AdapterError(f'joint_states: {n} names but {len(msg.position)} positions')
    positions = require_finite('joint_states.position', msg.position)
    if len(msg.velocity) == 0 and not require_velocity:
        velocities = np.zeros(n)
    elif len(msg.velocity) != n:
        raise AdapterError(f'joint_states: {n} names but {len(msg.velocity)} velocities')
    else:
        velocities = require_finite('joint_states.velocity', msg.velocity)
    return JointStateSample(stamp_s=time_to_s(msg.header.stamp), names=names,
                            positions=positions.reshape(n), velocities=velocities.reshape(n))


def joint_state_sample_to_msg(s: JointStateSample) -> JointState:
    """
    Build the JointState with the names, positions and velocities (no effort) of ``s``.

    Raises:
        AdapterError: a non-finite value or arrays not as long as the names.

    """
    n = len(s.names)
    positions = require_shape('JointStateSample.positions',
                              require_finite('JointStateSample.positions', s.positions), (n,))
    velocities = require_shape('JointStateSample.velocities',
                               require_finite('JointStateSample.velocities', s.velocities), (n,))
    msg = JointState()
    fill_stamp(msg.header.stamp, s.stamp_s)
    msg.name = list(s.names)
    msg.position = positions.tolist()
    msg.velocity = velocities.tolist()
    return msg


# --- IMU: sensor_msgs/Imu ---------------------------------------------------------------

def imu_to_sample(msg: Imu) -> ImuSample:
    """
    Read the orientation, angular velocity (rad/s) and linear acceleration (m/s^2) of an Imu.

    REP-145: ``orientation_covariance[0] == -1`` means "no orientation estimate"; the
    quaternion is then returned as given (identity by convention) and the caller must not use
    it.

    Returns:
        The :class:`ImuSample` (orientation as a unit quaternion x, y, z, w).

    Raises:
        AdapterError: a non-finite value, or a quaternion far from unit norm.

    """
    quat = require_finite('imu.orientation', (msg.orientation.x, msg.orientation.y,
                                              msg.orientation.z, msg.orientation.w))
    has_orientation = msg.orientation_covariance[0] != -1.0
    norm = float(np.linalg.norm(quat))
    if has_orientation and abs(norm - 1.0) > 1e-3:
        raise AdapterError(f'imu.orientation: quaternion norm {norm:.6g}, expected 1')
    return ImuSample(stamp_s=time_to_s(msg.header.stamp), frame_id=msg.header.frame_id,
                     orientation_xyzw=quat,
                     angular_velocity=_vec3('imu.angular_velocity', _xyz(msg.angular_velocity)),
                     linear_acceleration=_vec3('imu.linear_acceleration',
                                               _xyz(msg.linear_acceleration)))


def imu_sample_to_msg(s: ImuSample) -> Imu:
    """
    Build the Imu message of ``s``; covariances are left at zero ("unknown", REP-145).

    Raises:
        AdapterError: a non-finite value or an array of the wrong shape.

    """
    quat = require_shape('ImuSample.orientation_xyzw',
                         require_finite('ImuSample.orientation_xyzw', s.orientation_xyzw), (4,))
    gyro = _vec3('ImuSample.angular_velocity', s.angular_velocity)
    acc = _vec3('ImuSample.linear_acceleration', s.linear_acceleration)
    msg = Imu()
    fill_stamp(msg.header.stamp, s.stamp_s)
    msg.header.frame_id = s.frame_id
    o = msg.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in quat)
    set_xyz(msg.angular_velocity, gyro)
    set_xyz(msg.linear_acceleration, acc)
    return msg


# --- the bridge's command echo: sensor_msgs/TimeReference -------------------------------

def time_reference_to_echo(msg: TimeReference) -> CommandEcho:
    """
    Read the bridge's CommandEcho from its TimeReference.

    ``header.stamp`` is when the bridge took the trajectory (or received the output probe,
    as ``source`` says) stamped ``time_ref`` (s, both on the bridge's clock).

    Raises:
        AdapterError: a non-finite time, or a ``source`` not in ``ECHO_SOURCES``.

    """
    stamp_s, ref_s = time_to_s(msg.header.stamp), time_to_s(msg.time_ref)
    require_finite('command_echo', np.array([stamp_s, ref_s]))
    if msg.source not in ECHO_SOURCES:
        raise AdapterError(f"command_echo: source '{msg.source}' is not one of "
                           f'{list(ECHO_SOURCES)}')
    return CommandEcho(stamp_s=stamp_s, trajectory_stamp_s=ref_s, source=msg.source)


def echo_to_time_reference(e: CommandEcho) -> TimeReference:
    """
    Build the TimeReference of a CommandEcho (its ``source`` names what is echoed).

    Raises:
        AdapterError: a ``source`` not in ``ECHO_SOURCES``.

    """
    if e.source not in ECHO_SOURCES:
        raise AdapterError(f"CommandEcho.source '{e.source}' is not one of "
                           f'{list(ECHO_SOURCES)}')
    msg = TimeReference()
    fill_stamp(msg.header.stamp, e.stamp_s)
    fill_stamp(msg.time_ref, e.trajectory_stamp_s)
    msg.source = e.source
    return msg


# --- the planner's output probe: sensor_msgs/TimeReference ------------------------------

def probe_to_time_reference(p: OutputProbe) -> TimeReference:
    """
    Build the TimeReference of an OutputProbe.

    ``header.stamp`` = ``time_ref`` = when it was published (s, robot clock), ``source`` =
    ``output_probe``.

    Raises:
        AdapterError: a non-finite stamp.

    """
    msg = TimeReference()
    fill_stamp(msg.header.stamp, p.stamp_s)
    fill_stamp(msg.time_ref, p.stamp_s)
    msg.source = ECHO_PROBE
    return msg


def time_reference_to_probe(msg: TimeReference) -> OutputProbe:
    """
    Read an OutputProbe from its TimeReference (see ``probe_to_time_reference``).

    Its ``header.stamp`` identifies it.

    Raises:
        AdapterError: another ``source``, or stamps the two fields disagree on (not a probe).

    """
    if msg.source != ECHO_PROBE:
        raise AdapterError(f"output_probe: source '{msg.source}', expected '{ECHO_PROBE}'")
    stamp, ref = msg.header.stamp, msg.time_ref
    if (stamp.sec, stamp.nanosec) != (ref.sec, ref.nanosec) or stamp.nanosec >= 1_000_000_000:
        raise AdapterError(f'output_probe: header.stamp {stamp.sec}.{stamp.nanosec:09d} and '
                           f'time_ref {ref.sec}.{ref.nanosec:09d} must be the same valid time')
    return OutputProbe(stamp_s=time_to_s(stamp))


# --- the planner's decision record: sensor_msgs/TimeReference ---------------------------

def decision_to_time_reference(d: DecisionRecord) -> TimeReference:
    """
    Build the TimeReference of a DecisionRecord.

    ``header.stamp`` = act time, ``time_ref`` = the stamp of the sample planned from,
    ``source`` = what was decided.
    """
    msg = TimeReference()
    fill_stamp(msg.header.stamp, d.act_time_s)
    fill_stamp(msg.time_ref, d.sample_stamp_s)
    msg.source = d.what
    return msg


def time_reference_to_decision(msg: TimeReference) -> DecisionRecord:
    """
    Read a DecisionRecord from its TimeReference (see ``decision_to_time_reference``).

    Raises:
        AdapterError: a non-finite time.

    """
    act_s, sample_s = time_to_s(msg.header.stamp), time_to_s(msg.time_ref)
    require_finite('planner_decision', np.array([act_s, sample_s]))
    return DecisionRecord(sample_stamp_s=sample_s, act_time_s=act_s, what=msg.source)

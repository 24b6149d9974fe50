# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
msg_adapters.cdr_inputs agrees exactly with rclpy deserialisation and the message adapters.

rclpy and the adapters are the independent reference: same samples bit for bit, or the same
AdapterError text; anything unusual falls back (None).
"""
import math

from geometry_msgs.msg import PointStamped, WrenchStamped
from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st
import msg_adapters as ma
from msg_adapters import cdr_inputs as cdr
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

# every float64 including NaN, inf, -0.0 and subnormals: the adapters must refuse the same
any_float = st.floats(allow_nan=True, allow_infinity=True)
mostly_finite = st.one_of(st.floats(-1e3, 1e3), any_float)
text = st.text(st.characters(blacklist_categories=('Cs',), blacklist_characters='\x00'),
               max_size=12)
frame = st.one_of(st.sampled_from(['com', 'odom', 'l_sole', '']), text)
stamp = st.tuples(st.integers(-2 ** 31, 2 ** 31 - 1), st.integers(0, 999_999_999))
SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def _header(msg, t, frame_id):
    msg.header.stamp.sec, msg.header.stamp.nanosec = t
    msg.header.frame_id = frame_id


def _reference(msg, convert):
    """Return what the node's path gives: rclpy bytes -> rclpy message -> adapter."""
    data = serialize_message(msg)
    try:
        return data, ('ok', convert(deserialize_message(data, type(msg))))
    except ma.AdapterError as exc:
        return data, ('error', str(exc))


def _fast(reader, data):
    try:
        return ('ok', reader(data))
    except ma.AdapterError as exc:
        return ('error', str(exc))


def _same(a, b) -> None:
    """Exact agreement: same fields, same float bits (NaN never gets this far)."""
    assert a[0] == b[0], (a, b)
    if a[0] == 'error':
        assert a[1] == b[1]
        return
    x, y = a[1], b[1]
    assert type(x) is type(y)
    for name, value in vars(x).items():
        other = getattr(y, name)
        if isinstance(value, np.ndarray):
            assert other.dtype == value.dtype == np.float64 and other.shape == value.shape
            assert other.tobytes() == value.tobytes(), name
        elif isinstance(value, float):
            assert math.copysign(1, value) == math.copysign(1, other) and value == other, name
        else:
            assert value == other, name


@SETTINGS
@given(stamp, frame, frame, st.lists(mostly_finite, min_size=3, max_size=3),
       st.lists(mostly_finite, min_size=3, max_size=3),
       st.lists(any_float, min_size=4, max_size=4))
def test_odometry_agrees_with_rclpy_and_the_adapter(t, frame_id, child, p, v, other):
    msg = Odometry()
    _header(msg, t, frame_id)
    msg.child_frame_id = child if child != 'odom' else 'com'  # often the valid frame
    pos = msg.pose.pose.position
    pos.x, pos.y, pos.z = p
    lin = msg.twist.twist.linear
    lin.x, lin.y, lin.z = v
    # fields the adapter ignores may hold anything
    msg.pose.pose.orientation.x, msg.twist.twist.angular.y = other[0], other[1]
    msg.pose.covariance[7], msg.twist.covariance[35] = other[2], other[3]
    data, ref = _reference(msg, ma.odometry_to_com_state)
    _same(ref, _fast(cdr.com_state_from_cdr, data))


@SETTINGS
@given(stamp, frame, st.lists(mostly_finite, min_size=3, max_size=3))
def test_point_stamped_agrees(t, frame_id, p):
    msg = PointStamped()
    _header(msg, t, frame_id)
    msg.point.x, msg.point.y, msg.point.z = p
    data, ref = _reference(msg, ma.point_to_zmp)
    _same(ref, _fast(cdr.zmp_from_cdr, data))


@SETTINGS
@given(stamp, frame, st.lists(mostly_finite, min_size=6, max_size=6))
def test_wrench_stamped_agrees(t, frame_id, values):
    msg = WrenchStamped()
    _header(msg, t, frame_id)
    w = msg.wrench
    w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z = values
    data, ref = _reference(msg, ma.wrench_to_sample)
    _same(ref, _fast(cdr.wrench_from_cdr, data))


@st.composite
def joint_states(draw):
    names = draw(st.lists(st.one_of(st.sampled_from(['hip', 'knee', 'ankle']), text),
                          max_size=6))
    n = len(names)
    # mostly consistent lengths, sometimes not, so every refusal is exercised
    n_pos = draw(st.one_of(st.just(n), st.integers(0, 7)))
    n_vel = draw(st.one_of(st.just(n), st.just(0), st.integers(0, 7)))
    msg = JointState()
    _header(msg, draw(stamp), draw(frame))
    msg.name = names
    msg.position = draw(st.lists(mostly_finite, min_size=n_pos, max_size=n_pos))
    msg.velocity = draw(st.lists(mostly_finite, min_size=n_vel, max_size=n_vel))
    msg.effort = draw(st.lists(any_float, max_size=4))
    return msg


@SETTINGS
@given(joint_states())
def test_joint_state_agrees(msg):
    data, ref = _reference(msg, ma.joint_state_to_sample)
    _same(ref, _fast(cdr.joint_state_from_cdr, data))


MESSAGES = {
    'odometry': (lambda: ma.com_state_to_odometry(
        ma.odometry_to_com_state(_valid_odometry())), ma.odometry_to_com_state,
        cdr.com_state_from_cdr),
    'point': (lambda: _stamped(PointStamped()), ma.point_to_zmp, cdr.zmp_from_cdr),
    'wrench': (lambda: _stamped(WrenchStamped(), 'l_sole'), ma.wrench_to_sample,
               cdr.wrench_from_cdr),
    'joints': (lambda: _joints(), ma.joint_state_to_sample, cdr.joint_state_from_cdr),
}


def _valid_odometry():
    msg = Odometry()
    _header(msg, (12, 345), 'odom')
    msg.child_frame_id = 'com'
    msg.pose.pose.position.x, msg.twist.twist.linear.y = 0.1, -0.3
    return msg


def _stamped(msg, frame_id='odom'):
    _header(msg, (1_765_000_000, 5_000), frame_id)
    return msg


def _joints():
    msg = JointState()
    _header(msg, (3, 4), '')
    msg.name = ['a', 'bb', 'ccc']
    msg.position, msg.velocity, msg.effort = [0.1, 0.2, 0.3], [1.0, 2.0, 3.0], [5.0]
    return msg


@pytest.mark.parametrize('kind', sorted(MESSAGES))
@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_damaged_bytes_fall_back_or_agree_with_rclpy(kind, data):
    """
    Fall back to rclpy on damaged bytes, or agree with it.

    Cut or flipped bytes: the fast reader either says "use rclpy" (None) or gives what
    rclpy + the adapter give for those same bytes; it never raises anything else.
    """
    make, convert, reader = MESSAGES[kind]
    good = bytearray(serialize_message(make()))
    if data.draw(st.booleans()):
        bad = bytes(good[:data.draw(st.integers(0, len(good) - 1))])
    else:
        i = data.draw(st.integers(0, len(good) - 1))
        good[i] ^= data.draw(st.integers(1, 255))
        bad = bytes(good)
    got = _fast(reader, bad)
    if got == ('ok', None):
        return  # falls back: the replay then decodes with rclpy, exactly as before
    msg_type = type(make())
    try:
        ref = ('ok', convert(deserialize_message(bad, msg_type)))
    except ma.AdapterError as exc:
        ref = ('error', str(exc))
    _same(ref, got)


@pytest.mark.parametrize('kind', sorted(MESSAGES))
def test_big_endian_and_xcdr2_fall_back(kind):
    make, _, reader = MESSAGES[kind]
    data = bytearray(serialize_message(make()))
    assert reader(bytes(data)) is not None  # the common case is read here
    for head in (b'\x00\x00', b'\x00\x07', b'\x00\x0b'):  # CDR_BE, XCDR2 LE/BE PL
        data[:2] = head
        assert reader(bytes(data)) is None


def test_every_adapter_of_the_node_has_a_reader():
    from msg_adapters.planner_inputs import REQUIRED_INPUTS
    for _, convert in REQUIRED_INPUTS.values():
        assert cdr.cdr_reader_for(convert) is not None
    assert cdr.cdr_reader_for(ma.imu_to_sample) is None


def test_arrays_are_own_copies_not_views_of_the_bag_bytes():
    data = serialize_message(_joints())
    sample = cdr.joint_state_from_cdr(data)
    assert sample.positions.flags.writeable and sample.velocities.flags.writeable
    sample.positions[0] = 9.0  # the caller may keep and change them: the bytes stay
    assert cdr.joint_state_from_cdr(data).positions[0] == 0.1


@SETTINGS
@given(st.lists(mostly_finite, min_size=6, max_size=6), stamp,
       st.sampled_from([(3, 3, 1), (3, 2, 2), (2, 3, 2), (3, 1, 3)]))
def test_a_kept_layout_reads_new_values_and_counts_like_rclpy(values, t, counts):
    """
    Read new values through a kept layout exactly as rclpy + the adapter do.

    After a message of the same shape was read (its layout kept), another one with other
    stamps, values (NaN, inf) or, for joints, other sequence counts of the same total length
    still agrees exactly.
    """
    odom, point, wrench = _valid_odometry(), _stamped(PointStamped()), \
        _stamped(WrenchStamped(), 'l_sole')
    for msg in (odom, point, wrench, _joints()):
        assert MESSAGES_BY_TYPE[type(msg)][1](serialize_message(msg)) is not None
    _header(odom, t, 'odom')
    pos, lin = odom.pose.pose.position, odom.twist.twist.linear
    pos.x, pos.y, pos.z, lin.x, lin.y, lin.z = values
    _header(point, t, 'odom')
    point.point.x, point.point.y, point.point.z = values[:3]
    _header(wrench, t, 'l_sole')
    w = wrench.wrench
    w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z = values
    joints = _joints()
    _header(joints, t, '')
    joints.position, joints.velocity, joints.effort = (values[:counts[0]],
                                                       values[:counts[1]], [0.5] * counts[2])
    for msg in (odom, point, wrench, joints):
        convert, reader = MESSAGES_BY_TYPE[type(msg)]
        data, ref = _reference(msg, convert)
        _same(ref, _fast(reader, data))


MESSAGES_BY_TYPE = {
    Odometry: (ma.odometry_to_com_state, cdr.com_state_from_cdr),
    PointStamped: (ma.point_to_zmp, cdr.zmp_from_cdr),
    WrenchStamped: (ma.wrench_to_sample, cdr.wrench_from_cdr),
    JointState: (ma.joint_state_to_sample, cdr.joint_state_from_cdr),
}

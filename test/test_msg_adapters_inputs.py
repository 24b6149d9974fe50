# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""msg_adapters.inputs: measurement messages <-> our sample types (round trips, refusals)."""
import math

from footstep_planner.exceptions import InputError
from footstep_planner.timing.latency import stamp_key
from footstep_planner.types import (CommandEcho, ComState, ImuSample, JointStateSample,
                                    OutputProbe, WrenchSample, ZmpSample)
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
import msg_adapters as ma
from nav_msgs.msg import Odometry
import numpy as np
import pytest
from sensor_msgs.msg import Imu, JointState

finite = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)
vec3 = arrays(np.float64, 3, elements=finite)
stamp = st.floats(min_value=0.0, max_value=1e6, allow_nan=False)


@given(stamp, vec3, vec3)
def test_com_state_round_trip(t, p, v):
    msg = ma.com_state_to_odometry(ComState(t, p, v), frame_id='odom')
    assert msg.child_frame_id == 'com' and msg.header.frame_id == 'odom'
    back = ma.odometry_to_com_state(msg, frame_id='odom')
    np.testing.assert_array_equal(back.position, p)
    np.testing.assert_array_equal(back.velocity, v)
    assert back.stamp_s == pytest.approx(t, abs=1e-9)


def test_odometry_needs_the_com_child_frame_and_the_expected_frame():
    msg = Odometry()
    msg.child_frame_id = 'base_link'
    with pytest.raises(ma.AdapterError, match="child_frame_id is 'base_link'"):
        ma.odometry_to_com_state(msg)
    msg.child_frame_id = 'com'
    msg.header.frame_id = 'map'
    with pytest.raises(ma.AdapterError, match="expected 'odom'"):
        ma.odometry_to_com_state(msg, frame_id='odom')


@pytest.mark.parametrize('field', ['position', 'velocity'])
def test_odometry_with_nan_is_refused(field):
    msg = ma.com_state_to_odometry(ComState(0.0, np.zeros(3), np.zeros(3)))
    if field == 'position':
        msg.pose.pose.position.y = math.nan
    else:
        msg.twist.twist.linear.x = math.inf
    with pytest.raises(InputError):  # AdapterError is an InputError
        ma.odometry_to_com_state(msg)


@given(stamp, vec3)
def test_zmp_round_trip(t, p):
    back = ma.point_to_zmp(ma.zmp_to_point(ZmpSample(t, p), 'odom'))
    np.testing.assert_array_equal(back.position, p)


@given(stamp, vec3, vec3, st.sampled_from(['l_sole_fsensor', 'r_sole_fsensor']))
def test_wrench_round_trip(t, f, tau, frame):
    msg = ma.wrench_sample_to_msg(WrenchSample(t, frame, f, tau))
    back = ma.wrench_to_sample(msg)
    assert back.frame_id == frame
    np.testing.assert_array_equal(back.force, f)
    np.testing.assert_array_equal(back.torque, tau)


def test_reverse_direction_refuses_non_finite_and_wrong_shapes():
    with pytest.raises(ma.AdapterError, match='non-finite'):
        ma.zmp_to_point(ZmpSample(0.0, np.array([0.0, math.nan, 0.0])))
    with pytest.raises(ma.AdapterError, match='shape'):
        ma.wrench_sample_to_msg(WrenchSample(0.0, 'x', np.zeros(2), np.zeros(3)))


@given(st.lists(st.text(min_size=1, max_size=8), min_size=1, max_size=12, unique=True).flatmap(
    lambda names: st.tuples(st.just(tuple(names)),
                            arrays(np.float64, len(names), elements=finite),
                            arrays(np.float64, len(names), elements=finite))))
def test_joint_state_round_trip(case):
    names, q, dq = case
    back = ma.joint_state_to_sample(ma.joint_state_sample_to_msg(
        JointStateSample(1.0, names, q, dq)))
    assert back.names == names
    np.testing.assert_array_equal(back.positions, q)
    np.testing.assert_array_equal(back.velocities, dq)


def test_joint_state_inconsistencies_are_refused():
    msg = JointState(name=['a', 'b'], position=[0.0, 1.0], velocity=[0.0, 0.0])
    ma.joint_state_to_sample(msg)
    for bad, match in [(JointState(name=['a', 'a'], position=[0.0, 1.0], velocity=[0.0, 0.0]),
                        'duplicate'),
                       (JointState(name=['a', 'b'], position=[0.0], velocity=[0.0, 0.0]),
                        '1 positions'),
                       (JointState(name=['a', 'b'], position=[0.0, 1.0], velocity=[0.0]),
                        '1 velocities'),
                       (JointState(name=['a', 'b'], position=[0.0, math.nan], velocity=[0.0, 0.0]),
                        'non-finite')]:
        with pytest.raises(ma.AdapterError, match=match):
            ma.joint_state_to_sample(bad)


def test_joint_state_without_velocity_only_when_allowed():
    msg = JointState(name=['a'], position=[0.5])
    with pytest.raises(ma.AdapterError):
        ma.joint_state_to_sample(msg)
    np.testing.assert_array_equal(ma.joint_state_to_sample(msg, require_velocity=False)
                                  .velocities, [0.0])


@given(arrays(np.float64, 4, elements=st.floats(-1, 1)).filter(
    lambda q: np.linalg.norm(q) > 0.1), vec3, vec3)
def test_imu_round_trip(q, w, a):
    q = q / np.linalg.norm(q)
    back = ma.imu_to_sample(ma.imu_sample_to_msg(ImuSample(2.0, 'imu_link', q, w, a)))
    assert back.frame_id == 'imu_link'
    np.testing.assert_allclose(back.orientation_xyzw, q, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(back.angular_velocity, w)
    np.testing.assert_array_equal(back.linear_acceleration, a)


def test_imu_non_unit_quaternion_is_refused_unless_orientation_is_absent():
    msg = Imu()
    msg.orientation.w = 2.0
    with pytest.raises(ma.AdapterError, match='norm'):
        ma.imu_to_sample(msg)
    msg.orientation_covariance[0] = -1.0  # REP-145: no orientation estimate
    ma.imu_to_sample(msg)


# --- command echoes and output probes: sensor_msgs/TimeReference -------------------------

@pytest.mark.parametrize('source', ['joint_trajectory', 'output_probe'])
def test_echo_round_trip_keeps_what_it_echoes(source):
    back = ma.time_reference_to_echo(ma.echo_to_time_reference(
        CommandEcho(1.7e9 + 0.25, 1.7e9 + 0.2, source)))
    assert back.source == source
    assert back.stamp_s == pytest.approx(1.7e9 + 0.25, abs=1e-6)
    assert back.trajectory_stamp_s == pytest.approx(1.7e9 + 0.2, abs=1e-6)


def test_an_echo_of_something_else_is_refused():
    msg = ma.echo_to_time_reference(CommandEcho(2.0, 1.0))
    msg.source = 'ntp'
    with pytest.raises(ma.AdapterError, match="source 'ntp'"):
        ma.time_reference_to_echo(msg)
    with pytest.raises(ma.AdapterError, match='source'):
        ma.echo_to_time_reference(CommandEcho(2.0, 1.0, 'ntp'))


def test_probe_round_trip_and_its_stamp_is_its_identity():
    msg = ma.probe_to_time_reference(OutputProbe(1.7e9 + 0.123456789))
    assert msg.source == 'output_probe' and msg.header.stamp == msg.time_ref
    back = ma.time_reference_to_probe(msg).stamp_s
    assert back == pytest.approx(1.7e9 + 0.123456789, abs=1e-6)
    assert stamp_key(back) == stamp_key(1.7e9 + 0.123456789)   # how its echo is matched


def test_what_is_not_a_probe_is_refused():
    msg = ma.probe_to_time_reference(OutputProbe(5.0))
    msg.time_ref.nanosec = 7
    with pytest.raises(ma.AdapterError, match='same valid time'):
        ma.time_reference_to_probe(msg)
    echo = ma.echo_to_time_reference(CommandEcho(5.0, 5.0))
    with pytest.raises(ma.AdapterError, match="source 'joint_trajectory'"):
        ma.time_reference_to_probe(echo)
    with pytest.raises(ma.AdapterError, match='non-finite'):
        ma.probe_to_time_reference(OutputProbe(math.nan))

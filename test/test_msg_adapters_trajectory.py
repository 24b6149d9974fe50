# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""msg_adapters.trajectory: JointPlan -> JointTrajectory (JTC rules) and validation back."""
import math

from footstep_planner.types import JointPlan
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
import msg_adapters as ma
from msg_adapters.stamps import s_to_duration, s_to_time
import numpy as np
import pytest
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

NAMES = tuple(f'{s}_{j}' for s in ('l', 'r') for j in
              ('hip_y', 'hip_r', 'hip_p', 'knee', 'ankle_p', 'ankle_r'))
LIMITS = np.tile([-2.0, 2.0], (12, 1))
VMAX = np.full(12, 10.0)


def make_plan(n=60, t0=0.0, dt=0.005, seed=0):
    rng = np.random.default_rng(seed)
    return JointPlan(t0_s=t0, dt_s=dt, joint_names=NAMES, positions=rng.uniform(-1, 1, (n, 12)),
                     velocities=rng.uniform(-3, 3, (n, 12)), zmp_multilink=np.zeros((n, 2)),
                     zmp_error_m=0.0, ilc_iterations=0, converged=True, feasible=True)


def times_of(msg):
    return [p.time_from_start.sec + p.time_from_start.nanosec * 1e-9 for p in msg.points]


def assert_jtc_rules(msg, n_joints=12):
    assert len(msg.joint_names) == n_joints == len(set(msg.joint_names))
    t = times_of(msg)
    assert all(b > a for a, b in zip(t, t[1:]))
    for p in msg.points:
        assert len(p.positions) == n_joints and len(p.velocities) == n_joints
    assert list(msg.points[-1].velocities) == [0.0] * n_joints


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 50), st.integers(1, 10), st.sampled_from([0.001, 0.005]),
       st.floats(0.0, 1e5))
def test_window_round_trip_obeys_jtc_rules(start, length, dt, t0):
    plan = make_plan(n=61, t0=t0, dt=dt)
    stop = start + length
    for stamp in (0.0, t0 if t0 != 0.0 else 0.0):
        msg = ma.joint_plan_to_trajectory(plan, start, stop, stamp_s=stamp)
        assert_jtc_rules(msg)
        arrays_ = ma.trajectory_to_arrays(msg, NAMES, LIMITS, VMAX)
        np.testing.assert_array_equal(arrays_.positions, plan.positions[start:stop])
        expected_v = plan.velocities[start:stop].copy()
        expected_v[-1] = 0.0
        np.testing.assert_array_equal(arrays_.velocities, expected_v)
        offset = start if stamp == 0.0 else 0
        np.testing.assert_allclose(arrays_.times_s, (np.arange(start, stop) - offset) * dt,
                                   atol=1e-9)


def test_stamp_at_plan_start_counts_time_from_the_plan_start():
    plan = make_plan(t0=100.0)
    msg = ma.joint_plan_to_trajectory(plan, 20, 30, stamp_s=100.0)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (100, 0)
    np.testing.assert_allclose(times_of(msg), np.arange(20, 30) * 0.005, atol=1e-9)
    with pytest.raises(ma.AdapterError, match='before'):
        ma.joint_plan_to_trajectory(plan, 0, 10, stamp_s=100.5)


@pytest.mark.parametrize('bad', [
    {'positions_nan': True}, {'start': 5, 'stop': 5}, {'start': 0, 'stop': 61},
    {'dt': 0.0}, {'names': NAMES[:11]}, {'names': NAMES[:11] + NAMES[:1]}])
def test_bad_plans_are_refused(bad):
    plan = make_plan(n=60, dt=bad.get('dt', 0.005))
    if bad.get('positions_nan'):
        plan.positions[3, 4] = math.nan
    if 'names' in bad:
        plan.joint_names = bad['names']
    with pytest.raises(ma.AdapterError):
        ma.joint_plan_to_trajectory(plan, bad.get('start', 0), bad.get('stop', 10))


def test_builder_matches_fresh_messages_and_rotates_its_buffers():
    plan = make_plan()
    builder = ma.TrajectoryBuilder(max_points=40, n_buffers=2)
    first = builder.build(plan, 0, 40)
    second = builder.build(plan, 10, 30, stamp_s=0.0)
    assert first is not second
    assert first == ma.joint_plan_to_trajectory(plan, 0, 40)
    assert second == ma.joint_plan_to_trajectory(plan, 10, 30)
    third = builder.build(plan, 5, 45)
    assert third is first  # documented reuse after n_buffers calls
    assert third == ma.joint_plan_to_trajectory(plan, 5, 45)
    with pytest.raises(ma.AdapterError, match='max_points'):
        builder.build(plan, 0, 41)


def test_builder_rewrites_only_what_changed_and_stays_exact():
    # a pooled message keeps its names and point times; every mix of window lengths and
    # stamps must still come out as a fresh message would
    plan = make_plan(t0=2.0)
    builder = ma.TrajectoryBuilder(max_points=40, n_buffers=1)
    for start, stop, stamp in ((0, 40, 2.0), (0, 40, 2.0), (0, 20, 2.0), (0, 40, 2.0),
                               (10, 30, 0.0), (0, 40, 1.5), (3, 40, 2.0), (0, 40, 0.0),
                               (0, 40, 2.0)):
        msg = builder.build(plan, start, stop, stamp_s=stamp)
        assert msg == ma.joint_plan_to_trajectory(plan, start, stop, stamp_s=stamp)


def good_msg():
    return ma.joint_plan_to_trajectory(make_plan(), 0, 10)


@given(st.permutations(list(range(12))))
def test_validation_reorders_columns_into_the_expected_order(perm):
    msg = good_msg()
    ref = ma.trajectory_to_arrays(msg, NAMES)
    shuffled = JointTrajectory()
    shuffled.joint_names = [NAMES[i] for i in perm]
    for p in msg.points:
        q = JointTrajectoryPoint(positions=[p.positions[i] for i in perm],
                                 velocities=[p.velocities[i] for i in perm])
        q.time_from_start = p.time_from_start
        shuffled.points.append(q)
    out = ma.trajectory_to_arrays(shuffled, NAMES)
    np.testing.assert_array_equal(out.positions, ref.positions)
    np.testing.assert_array_equal(out.velocities, ref.velocities)
    np.testing.assert_array_equal(np.asarray(shuffled.joint_names)[out.order], NAMES)


def mutate(kind):
    msg = good_msg()
    pts = msg.points
    if kind == 'unknown':
        msg.joint_names[3] = 'tail'
    elif kind == 'duplicate':
        msg.joint_names[3] = msg.joint_names[4]
    elif kind == 'missing':
        msg.joint_names = msg.joint_names[:11]
        for p in pts:
            p.positions = p.positions[:11]
            p.velocities = p.velocities[:11]
    elif kind == 'empty_names':
        msg.joint_names = []
    elif kind == 'empty_points':
        msg.points = []
    elif kind == 'equal_times':
        pts[4].time_from_start = pts[3].time_from_start
    elif kind == 'decreasing_times':
        pts[4].time_from_start = s_to_duration(0.001)
    elif kind == 'negative_time':
        pts[0].time_from_start = s_to_duration(-0.001)
    elif kind == 'short_positions':
        pts[2].positions = pts[2].positions[:11]
    elif kind == 'short_velocities':
        pts[2].velocities = pts[2].velocities[:5]
    elif kind == 'effort':
        pts[2].effort = [0.0] * 12
    elif kind == 'nan_position':
        pts[2].positions[7] = math.nan
    elif kind == 'inf_velocity':
        pts[2].velocities[1] = -math.inf
    elif kind == 'nan_acceleration':
        pts[2].accelerations = [math.nan] * 12
    elif kind == 'position_limit':
        pts[5].positions[0] = 2.5
    elif kind == 'velocity_limit':
        pts[5].velocities[0] = -10.5
    elif kind == 'end_velocity':
        pts[-1].velocities[2] = 1e-3
    elif kind == 'stale':
        msg.header.stamp = s_to_time(50.0)  # ends at 50.045 s; now is 60 s
    return msg


@pytest.mark.parametrize('kind, reason', [
    ('unknown', "do not match the controller's joints"), ('duplicate', 'duplicate'),
    ('missing', 'missing'), ('empty_names', 'empty joint_names'),
    ('empty_points', 'empty trajectory'), ('equal_times', 'not strictly increasing'),
    ('decreasing_times', 'not strictly increasing'), ('negative_time', 'negative'),
    ('short_positions', 'positions'), ('short_velocities', 'velocities'), ('effort', 'effort'),
    ('nan_position', 'non-finite positions'), ('inf_velocity', 'non-finite velocities'),
    ('nan_acceleration', 'accelerations'), ('position_limit', 'outside'),
    ('velocity_limit', 'exceeds'), ('end_velocity', 'not zero'), ('stale', 'ends in the past')])
def test_each_jtc_rule_and_limit_is_enforced_with_its_reason(kind, reason):
    ma.trajectory_to_arrays(good_msg(), NAMES, LIMITS, VMAX, now_s=60.0)
    with pytest.raises(ma.AdapterError, match=reason):
        ma.trajectory_to_arrays(mutate(kind), NAMES, LIMITS, VMAX, now_s=60.0)


def test_position_only_trajectories_are_accepted_without_velocities():
    msg = good_msg()
    for p in msg.points:
        p.velocities = []
    out = ma.trajectory_to_arrays(msg, NAMES)
    assert out.velocities is None and out.positions.shape == (10, 12)


@given(arrays(np.float64, (3, 12), elements=st.floats(-1.9, 1.9)))
def test_limits_check_agrees_with_a_brute_force_reference(pos):
    lim = np.tile([-1.0, 1.0], (12, 1))
    msg = JointTrajectory(joint_names=list(NAMES))
    for k in range(3):
        p = JointTrajectoryPoint(positions=pos[k].tolist())
        p.time_from_start = s_to_duration(0.01 * (k + 1))
        msg.points.append(p)
    inside = all(-1.0 <= v <= 1.0 for row in pos for v in row)
    if inside:
        ma.trajectory_to_arrays(msg, NAMES, lim)
    else:
        with pytest.raises(ma.AdapterError, match='outside'):
            ma.trajectory_to_arrays(msg, NAMES, lim)


def test_pooled_messages_serialise_as_fresh_ones():
    # the pool skips rclpy's per-assignment checks (check_fields=False): what crosses the
    # wire must still read back as a fresh message (bytes differ only in CDR padding), and
    # the cached point times must not change
    from rclpy.serialization import deserialize_message, serialize_message
    from trajectory_msgs.msg import JointTrajectory
    plan = make_plan(t0=2.0)
    builder = ma.TrajectoryBuilder(max_points=40, n_buffers=2)
    for start, stop, stamp in ((0, 40, 2.0), (0, 40, 2.0), (5, 25, 2.0), (0, 40, 2.0)):
        msg = builder.build(plan, start, stop, stamp_s=stamp)
        wire = deserialize_message(serialize_message(msg), JointTrajectory)
        assert wire == ma.joint_plan_to_trajectory(plan, start, stop, stamp_s=stamp)
